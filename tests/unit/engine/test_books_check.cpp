// The run-time energy books check (books_check.hpp): it passes on honest runs with room to spare,
// it trips with the step, time and every book named when energy enters outside the equations of
// motion or when the fixed step mis-integrates impacts, and a run's summary carries the residual.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "intrudermd/engine/books_check.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/noise/noise.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/protocol/protocol.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

using namespace imd;

namespace {

constexpr double kC = 2e-3;  // the scene key's default

// A driven frictional fluid with noise: every book non-zero. The kick interval n_kick x dt is
// 0.1 whatever dt (so every dt gets the same kicks at the same times).
Simulation driven(double dt, Guard guard, double speed = 1.2, std::uint32_t seed = 4u, double xi = 1.0) {
  System s = test::random_fluid(0.3, {14.0, 10.0, 10.0}, 0.1, seed, 3.0, speed);
  s.external_force = 50.0;
  assign_maxwell_spins(s, grain_temperature(s).translational, seed);
  StepParams p;
  p.dt = dt;
  p.guard = guard;
  p.xi = xi;
  p.n_kick = static_cast<int>(std::lround(0.1 / dt));
  p.threads = 1;
  p.seed = seed;
  return Simulation(std::move(s), p);
}

// A head-on grain pair at speed u (test::head_on_pair, mu = 0.1), the books checked after every
// step; returns the worst |residual| / tolerance and, through `message`, the first failure's error.
struct PairRun {
  double worst = 0.0;        // max over steps of |residual| / tolerance
  double restitution = 0.0;  // outgoing relative speed / (e u)
  std::string message;       // enforce_books's error at the first failing step ("" if none)
};
PairRun checked_pair(double u, double phase, double dt, Guard guard) {
  StepParams p;
  p.dt = dt;
  p.xi = 0.0;
  p.threads = 1;
  p.guard = guard;
  Simulation sim(test::head_on_pair(0.0, 0.1, u, phase, dt), p);
  PairRun r;
  for (std::int64_t n = 0; n < test::head_on_steps(u, dt); ++n) {
    sim.advance(1);
    const BooksCheck b = check_books(sim, sim.total_energy(), kC);
    r.worst = std::max(r.worst, std::abs(b.residual) / b.tolerance);
    if (!b.ok() && r.message.empty()) {
      try {
        enforce_books(sim, b, "pair");
      } catch (const SimulationError& e) { r.message = e.what(); }
    }
  }
  const Grains& g = sim.system().grains;
  r.restitution = (g.vx[1] - g.vx[0]) / (std::sqrt(0.9 / 1.1) * u);
  return r;
}

bool says(const std::string& m, const std::string& what) { return m.find(what) != std::string::npos; }

}  // namespace

// Honest runs sit below the bound. Measured ratio |residual| / (S (dt/0.0005)^2) here: 3.5e-4
// (a start at equal speeds; scenes after the protocol's elastic phase: ~1e-4, worst 5.9e-4,
// data/stability/README.md); the default c = 2e-3 leaves 6x. A book that missed the intruder's pairs, the spins or the kicks would be off by O(1e-2..1)
// of S and fail the second bound.
TEST(BooksCheck, HonestRunPassesWithMargin) {
  Simulation sim = driven(0.0005, Guard::Adapt);
  BooksRecord rec;
  for (int k = 0; k < 10; ++k) {
    sim.advance(400);
    const BooksCheck b = check_books(sim, sim.total_energy(), kC);
    EXPECT_NO_THROW(enforce_books(sim, b, "test"));
    rec.add(b);
  }
  EXPECT_GT(sim.books().noise_input, 0.0);
  EXPECT_GT(sim.books().dissipated, 0.0);
  EXPECT_GT(sim.books().external_work, 0.0);
  EXPECT_GT(rec.max_abs_residual, 0.0);  // a real measurement, not an identity
  EXPECT_LT(rec.max_ratio, 0.25 * kC);
  std::printf("  honest run: max |residual| %.3g, S %.4g, ratio %.3g\n", rec.max_abs_residual,
              rec.final_scale, rec.max_ratio);
}

// Energy put in behind the integrator's back (every grain 1% faster: ~2% of the kinetic energy)
// trips the check at the next look, with the numbers in the message.
TEST(BooksCheck, TripsWhenEnergyEntersOutsideTheEquations) {
  Simulation sim = driven(0.0005, Guard::Adapt);
  sim.advance(400);
  ASSERT_TRUE(check_books(sim, sim.total_energy(), kC).ok());
  Grains& g = sim.system().grains;
  for (std::size_t i = 0; i < g.size(); ++i) g.vx[i] *= 1.01, g.vy[i] *= 1.01, g.vz[i] *= 1.01;
  sim.advance(10);
  const BooksCheck b = check_books(sim, sim.total_energy(), kC);
  EXPECT_FALSE(b.ok());
  try {
    enforce_books(sim, b, "seed 7");
    ADD_FAILURE() << "no error";
  } catch (const SimulationError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("seed 7"), std::string::npos) << m;
    EXPECT_NE(m.find("step 410"), std::string::npos) << m;
    EXPECT_NE(m.find("Q_noise ="), std::string::npos) << m;
    EXPECT_NE(m.find("D ="), std::string::npos) << m;
  }
  // c = 0 switches the check off.
  EXPECT_TRUE(check_books(sim, sim.total_energy(), 0.0).ok());
}

// Broken dynamics: noise kicks applied by hand (a heat source outside the books, as a thermostat
// bolted on without its book would be) trip the check within one kick's energy.
TEST(BooksCheck, TripsOnAnUnbookedHeatSource) {
  Simulation sim = driven(0.0005, Guard::Adapt);
  sim.advance(400);
  ASSERT_TRUE(check_books(sim, sim.total_energy(), kC).ok());
  bool tripped = false;
  for (std::uint64_t kick = 1000; kick < 1010 && !tripped; ++kick) {
    apply_kick(sim.system().grains, 99u, kick, kick_amplitude(1.0, 0.1), 1);
    sim.advance(200);
    tripped = !check_books(sim, sim.total_energy(), kC).ok();
  }
  EXPECT_TRUE(tripped);
}

// The books see the fixed step's impact errors but are not the impact detector (the guard is):
// a hot fluid (speeds 6) at a fixed dt = 0.002 without the guard has a books ratio ~50x the
// guarded run's (measured 5.3e-4 against 9.8e-6), yet, being O(dt^2) like honest Verlet error,
// below c. Hotter (speed 6.5+) the unguarded run crosses a core and stops with that error.
TEST(BooksCheck, SeesTheUnguardedStepsImpactErrors) {
  auto worst = [](Guard guard) {
    Simulation sim = driven(0.002, guard, 6.0);
    double ratio = 0.0;
    for (int k = 0; k < 20; ++k) {
      sim.advance(50);
      ratio = std::max(ratio, check_books(sim, sim.total_energy(), kC).ratio);
    }
    return ratio;
  };
  const double unguarded = worst(Guard::None), guarded = worst(Guard::Adapt);
  std::printf("  hot fluid at dt = 0.002: books ratio %.3g unguarded, %.3g guarded\n", unguarded, guarded);
  EXPECT_GT(unguarded, 10.0 * guarded);
  EXPECT_LT(guarded, 0.05 * kC);
}

// Through the protocol: every seed reports its residual, and a bound set absurdly tight stops the
// run with the books' error (the plumbing from the check to the run; without the guard, whose
// share of the bound does not depend on c).
TEST(BooksCheck, RunSeedReportsAndEnforces) {
  Scene s = parse_scene(R"(
[box]
lengths = [12.0, 8.0, 8.0]
[grains]
phi = 0.3
[drive]
force = 20.0
n_kick = 200
[preparation]
duration = 0.5
[run]
duration = 1.0
steady_start = 0.5
[output]
series_interval = 0.1
field_radius = 0
[seeds]
count = 1
)",
                        "books");
  const std::filesystem::path dir = test::scratch_dir("books");
  SeedOutput out;
  out.dir = dir.string();
  const SeedResult r = run_seed(s, 0, out);
  EXPECT_GT(r.books.max_abs_residual, 0.0);
  EXPECT_GT(r.books.final_scale, 0.0);
  EXPECT_LT(r.books.max_ratio, s.books_tolerance);
  s.books_tolerance = 1e-12;
  s.guard = 0;
  try {
    run_seed(s, 0, out);
    ADD_FAILURE() << "no error";
  } catch (const SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("energy books do not close"), std::string::npos) << e.what();
  }
}

// A correct fast impact is not rejected: the speed-30 pair, which the guard integrates to within
// 1% of the exact restitution, finishes with the books checked at every step and every entry
// phase. Its residual (up to 3.8 of S = 490 mid-impact, 0.8% of S) is the guard's error, which
// does not scale with dt; the dt^2 term alone allows 0.2% of S. Worst |residual| / bound measured
// here: 0.38.
TEST(BooksCheck, GuardedFastImpactPasses) {
  for (int m = 0; m < 8; ++m) {
    const PairRun r = checked_pair(30.0, m / 8.0, 0.0005, Guard::Adapt);
    EXPECT_TRUE(r.message.empty()) << r.message;
    EXPECT_LT(r.worst, 0.6) << "phase " << m / 8.0;
    EXPECT_NEAR(r.restitution, 1.0, 0.01);
  }
  // A smaller dt changes nothing: the guard's share does not shrink with dt.
  EXPECT_TRUE(checked_pair(30.0, 0.25, 0.0001, Guard::Adapt).message.empty());
}

// The check still fires where the answer is wrong: the same impact without the guard leaves with
// up to 15% wrong speed and a residual 4-8% of S; the check trips (|residual| / bound 20-40)
// and its advice is the guard.
TEST(BooksCheck, UnguardedFastImpactTripsAndAdvisesTheGuard) {
  int tripped = 0;
  for (int m = 0; m < 8; ++m) {
    const PairRun r = checked_pair(30.0, m / 8.0, 0.0005, Guard::None);
    if (r.message.empty()) continue;
    ++tripped;
    EXPECT_GT(r.worst, 5.0);
    EXPECT_TRUE(says(r.message, "set integration.guard = 2")) << r.message;
  }
  EXPECT_EQ(tripped, 8);
}

// Under guard 2 the advice never names the guard as the fix (it is on), and a smaller dt is
// advised together with scaling drive.n_kick, which keeps the kicks' interval and so the physics.
TEST(BooksCheck, AdviceFitsTheSettings) {
  Simulation sim = driven(0.0005, Guard::Adapt);
  sim.advance(400);
  Grains& g = sim.system().grains;
  for (std::size_t i = 0; i < g.size(); ++i) g.vx[i] *= 1.01, g.vy[i] *= 1.01, g.vz[i] *= 1.01;
  sim.advance(10);
  const BooksCheck b = check_books(sim, sim.total_energy(), kC);
  ASSERT_FALSE(b.ok());
  std::string m;
  try {
    enforce_books(sim, b, "seed 1");
  } catch (const SimulationError& e) { m = e.what(); }
  EXPECT_FALSE(says(m, "guard = 2")) << m;
  EXPECT_TRUE(says(m, "already resolves fast impacts")) << m;
  EXPECT_TRUE(says(m, "smaller integration.dt with drive.n_kick scaled up by the same factor")) << m;
  // Without noise there is no n_kick to scale.
  const PairRun r = checked_pair(30.0, 0.25, 0.0005, Guard::None);
  ASSERT_FALSE(r.message.empty());
  EXPECT_FALSE(says(r.message, "n_kick")) << r.message;
  EXPECT_TRUE(says(r.message, "a smaller integration.dt")) << r.message;
}

// Strong noise (xi = 100: T ~ 1200, kicks of 30 per component) at a fixed kick interval
// n_kick x dt = 0.1: 80-90% of the base steps are sub-stepped, and the residual does not fall as
// dt^2: measured |residual| / S = 3.5e-4, 2.0e-4, 2.0e-4 at dt = 0.0005, 0.00025, 0.000125 (the
// sub-step is set by the guard, not by dt). The dt^2 term alone would stop the run at the
// smallest dt (|residual| / (S (dt / 0.0005)^2) = 3.3e-3 > c); the guard's share carries it.
TEST(BooksCheck, StrongNoiseResidualIsTheGuardsAndPasses) {
  std::vector<double> relative;
  for (double dt : {0.0005, 0.00025, 0.000125}) {
    Simulation sim = driven(dt, Guard::Adapt, 1.2, 4u, 100.0);
    const std::int64_t chunk = std::llround(0.1 / dt);
    for (int k = 0; k < 5; ++k) {
      sim.advance(chunk);
      const BooksCheck b = check_books(sim, sim.total_energy(), kC);
      EXPECT_TRUE(b.ok()) << "dt " << dt << " t " << sim.time() << ": |residual| " << b.residual << " bound "
                          << b.tolerance;
      if (k == 4) relative.push_back(std::abs(b.residual) / b.scale);
    }
    EXPECT_GT(sim.guard_stats().guarded_steps, sim.step() / 2);
    std::printf("  xi 100, dt %g: |residual| / S %.3g\n", dt, relative.back());
  }
  // Not second order: a quarter of the step leaves more than a quarter of the residual (dt^2
  // would leave a sixteenth).
  EXPECT_GT(relative[2], 0.25 * relative[0]);
}
