// The step guard (docs/model.md, "The step guard"): fast head-on impacts, which
// at the fixed dt = 0.0005 leave with wrong speeds long before any core is crossed, must with the
// adaptive guard leave with the exact restitution, and with the checking guard either be right
// or stop with the guard's error: never a silent speed-up.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/noise/noise.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/base/rng.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

using namespace imd;

namespace {

struct Impact {
  bool threw = false;
  double out_speed = 0.0;  // relative speed after the impact
  double r_min = 1e9;      // closest approach (sampled every base step)
  std::int64_t substeps = 0;
};

// A head-on impact (test::head_on_pair) through a Simulation at dt = 0.0005.
Impact head_on(double k, double mu, double u, double phase, Guard guard) {
  const double dt = 0.0005;
  System s = test::head_on_pair(k, mu, u, phase, dt);
  StepParams p;
  p.dt = dt;
  p.xi = 0.0;
  p.threads = 1;
  p.guard = guard;
  Impact out;
  try {
    Simulation sim(std::move(s), p);
    const std::int64_t steps = test::head_on_steps(u, dt);
    for (std::int64_t n = 0; n < steps; ++n) {
      sim.advance(1);
      const System& y = sim.system();
      const double dx = (k > 0.0 ? y.intruder.x[0] : y.grains.x[1]) - y.grains.x[0];
      out.r_min = std::min(out.r_min, dx);
    }
    const System& y = sim.system();
    const double v1 = k > 0.0 ? y.intruder.v[0] : y.grains.vx[1];
    out.out_speed = v1 - y.grains.vx[0];
    out.substeps = sim.guard_stats().substeps;
  } catch (const SimulationError&) { out.threw = true; }
  return out;
}

// Closest approach from energy conservation, approach with (1 + mu) F_n: the potential energy
// at r_min is m_red u^2 / (2 (1 + mu)).
double r_min_exact(double k, double mu, double u) {
  const ContactLaw law = k > 0.0 ? ContactLaw{}.scaled(k) : ContactLaw{};
  const double m = k > 0.0 ? k * k * k : 1.0;
  const double m_red = m / (1.0 + m);
  const double q = std::sqrt(0.5 * m_red * u * u / ((1.0 + mu) * law.v0));
  return (law.shell + q * law.core) / (1.0 + q);
}

}  // namespace

class FastImpact : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(FastImpact, AdaptiveGuardKeepsTheExactRestitution) {
  const auto [k, u] = GetParam();
  const double mu = 0.1;
  const double e = std::sqrt((1.0 - mu) / (1.0 + mu));
  for (int m = 0; m < 8; ++m) {
    const double phase = m / 8.0;
    const Impact a = head_on(k, mu, u, phase, Guard::Adapt);
    ASSERT_FALSE(a.threw) << "k " << k << " u " << u;
    // The guard's aim: outgoing speed within 1% of e u.
    EXPECT_NEAR(a.out_speed / (e * u), 1.0, 0.01) << "k " << k << " u " << u << " phase " << phase;
    // Closest approach: sampled only at base steps (the impact lasts a few of them), so the
    // samples can only lie outside the true minimum; none may lie deeper than it by more than
    // the 1% energy error allows (the gap scales as the energy's inverse square root: 0.5%).
    const double core = k > 0.0 ? 0.5 * (1.0 + k) : 1.0;
    const double r = r_min_exact(k, mu, u);
    EXPECT_GT(a.r_min - core, 0.995 * (r - core)) << "k " << k << " u " << u;
    EXPECT_GT(a.substeps, 0);  // these impacts do need the guard at dt = 0.0005
  }
}

TEST_P(FastImpact, CheckingGuardIsRightOrStops) {
  const auto [k, u] = GetParam();
  const double mu = 0.1;
  const double e = std::sqrt((1.0 - mu) / (1.0 + mu));
  for (int m = 0; m < 8; ++m) {
    const Impact c = head_on(k, mu, u, m / 8.0, Guard::Check);
    if (!c.threw) { EXPECT_NEAR(c.out_speed / (e * u), 1.0, 0.01) << "silent error at u " << u; }
  }
}

INSTANTIATE_TEST_SUITE_P(Speeds, FastImpact,
                         ::testing::Combine(::testing::Values(0.0, 3.0, 5.0),
                                            ::testing::Values(30.0, 60.0, 100.0)));

TEST(StepGuard, CostsNothingWhereTheFixedStepIsSafe) {
  // A slow impact is not sub-stepped, and is bit-identical to the unguarded run.
  const Impact a = head_on(0.0, 0.1, 3.0, 0.3, Guard::Adapt);
  const Impact b = head_on(0.0, 0.1, 3.0, 0.3, Guard::None);
  EXPECT_EQ(a.substeps, 0);
  EXPECT_EQ(a.out_speed, b.out_speed);
  EXPECT_EQ(a.r_min, b.r_min);
}

TEST(StepGuard, UnguardedFixedStepIsWrongAtTheseSpeeds) {
  // Why the guard exists: without it some entry phases at u = 60 come out far off (or cross).
  int bad = 0;
  const double e = std::sqrt(0.9 / 1.1);
  for (int m = 0; m < 16; ++m) {
    const Impact n = head_on(0.0, 0.1, 60.0, m / 16.0, Guard::None);
    bad += n.threw || std::abs(n.out_speed / (e * 60.0) - 1.0) > 0.01;
  }
  EXPECT_GT(bad, 0);
}

TEST(StepGuard, NoiseKicksStayOnSchedule) {
  // Grains on a lattice 2.5 apart never touch; a fast pair collides along an empty lane, so the
  // guard sub-steps. The lattice grains' velocities must be exactly the sum of their kicks at
  // kick indices 1..20 (base steps 10, 20, ..., 200).
  System s = test::make_system({15.0, 10.0, 10.0}, 0.1);
  s.grains.resize(6 * 4 * 4 + 2);
  std::size_t i = 0;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c, ++i) {
        s.grains.x[i] = 1.25 + 2.5 * a, s.grains.y[i] = 1.25 + 2.5 * b, s.grains.z[i] = 1.25 + 2.5 * c;
      }
  const std::size_t fast = i;
  s.grains.x[fast] = 1.0, s.grains.vx[fast] = 80.0;
  s.grains.x[fast + 1] = 1.0 + 1.1 + 0.05;
  StepParams p;
  p.xi = 1.0;
  p.n_kick = 10;
  p.threads = 1;
  p.sort_every = 0;
  Simulation sim(std::move(s), p);
  sim.advance(200);
  EXPECT_GT(sim.guard_stats().substeps, 0);
  EXPECT_EQ(sim.step(), 200);
  const double amp = kick_amplitude(p.xi, p.n_kick * p.dt);
  const Grains& g = sim.system().grains;
  for (std::size_t j = 0; j < fast; ++j) {
    double v[3] = {0, 0, 0};
    for (std::uint64_t kick = 1; kick <= 20; ++kick) {
      const auto u = uniform_symmetric4(p.seed, g.id[j], RngPurpose::Kick, kick, 0);
      for (int c = 0; c < 3; ++c) v[c] += amp * u[c];
    }
    // Same additions in the same order; only a fused multiply-add may differ (1 ulp per kick).
    EXPECT_NEAR(g.vx[j], v[0], 1e-14);
    EXPECT_NEAR(g.vy[j], v[1], 1e-14);
    EXPECT_NEAR(g.vz[j], v[2], 1e-14);
  }
}

TEST(StepGuard, LargeForceDenseFluidRunsWithTheBooksClosed) {
  // Twice the paper's largest force at its densest phi (reduced box): no core crossing (it
  // would throw), and the energy books close to the first-order integrator error.
  System s = test::random_fluid(0.45, {16.0, 11.0, 11.0}, 0.1, 11, 3.0, 1.5);
  s.external_force = 5000.0;
  StepParams p;
  p.threads = 1;
  Simulation sim(std::move(s), p);
  sim.advance(2000);  // t = 1: the intruder crosses the box about once
  const EnergyBooks& b = sim.books();
  const double res = sim.books().residual(sim.total_energy());
  std::printf(
      "  F = 5000: work %.4g, dissipated %.4g, noise %.4g, residual %.3g, substeps %lld in %lld steps, max "
      "rate*dt %.1f\n",
      b.external_work, b.dissipated, b.noise_input, res, static_cast<long long>(sim.guard_stats().substeps),
      static_cast<long long>(sim.guard_stats().guarded_steps), sim.guard_stats().max_rate_dt);
  EXPECT_GT(sim.guard_stats().substeps, 0);
  EXPECT_LT(std::abs(res), 1e-2 * b.external_work);
}
