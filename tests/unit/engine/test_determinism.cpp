// Reproducibility of whole trajectories through imd::Simulation: bit-identical reruns for a
// fixed thread count, round-off agreement across thread counts and storage orders, and noise
// kicks that are a function of (seed, id, kick index) alone.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "intrudermd/noise/noise.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/protocol/preparation.hpp"
#include "intrudermd/base/rng.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

namespace {

using imd::Simulation;
using imd::StepParams;
using imd::System;

constexpr double kUnit = 0.5 * std::numeric_limits<double>::epsilon();

// The brief's scene: frictional, heated, an intruder (k = 3) pulled by F = 20.
System frictional_scene(std::uint32_t seed) {
  System s = imd::test::random_fluid(0.30, {12.0, 8.0, 8.0}, 0.1, seed, 3.0, 1.0);
  imd::assign_maxwell_spins(s, 1.0, seed);
  s.external_force = 20.0;
  return s;
}

StepParams scene_params(int threads, int sort_every = 1) {
  StepParams p;
  p.dt = 0.0005;
  p.n_kick = 20;  // a kick every 20 steps, so a few thousand steps see ~100 kicks
  p.xi = 1.0;
  p.skin = 0.3;
  p.sort_every = sort_every;
  p.seed = 77;
  p.threads = threads;
  return p;
}

using imd::test::random_permutation;

// The state by particle id: for each grain x, y, z, vx, vy, vz, wx, wy, wz and image counts.
struct Snapshot {
  std::vector<std::array<double, 9>> grain;
  std::vector<std::array<std::int64_t, 3>> image;
  std::array<double, 9> intruder{};
  std::array<std::int64_t, 3> intruder_image{};
  imd::EnergyBooks books;
  std::int64_t step = 0;
};

Snapshot snapshot(const Simulation& sim) {
  const System& s = sim.system();
  const imd::Grains& g = s.grains;
  Snapshot out;
  out.grain.resize(g.size());
  out.image.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    out.grain[g.id[i]] = {g.x[i], g.y[i], g.z[i], g.vx[i], g.vy[i], g.vz[i], g.wx[i], g.wy[i], g.wz[i]};
    out.image[g.id[i]] = {g.ix[i], g.iy[i], g.iz[i]};
  }
  const imd::Intruder& in = s.intruder;
  out.intruder = {in.x[0], in.x[1], in.x[2], in.v[0], in.v[1], in.v[2], in.w[0], in.w[1], in.w[2]};
  out.intruder_image = in.image;
  out.books = sim.books();
  out.step = sim.step();
  return out;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Number of differing bit patterns (0 = bit-identical trajectories). The books are sums over
// particles in storage order, so they are compared only where that order is the same.
std::size_t bit_differences(const Snapshot& a, const Snapshot& b, bool with_books = true) {
  std::size_t n = 0;
  if (a.grain.size() != b.grain.size() || a.step != b.step) return std::numeric_limits<std::size_t>::max();
  for (std::size_t i = 0; i < a.grain.size(); ++i) {
    for (int c = 0; c < 9; ++c) n += !same_bits(a.grain[i][c], b.grain[i][c]);
    n += a.image[i] != b.image[i];
  }
  for (int c = 0; c < 9; ++c) n += !same_bits(a.intruder[c], b.intruder[c]);
  n += a.intruder_image != b.intruder_image;
  if (with_books)
    n += !same_bits(a.books.initial, b.books.initial) +
         !same_bits(a.books.external_work, b.books.external_work) +
         !same_bits(a.books.noise_input, b.books.noise_input) +
         !same_bits(a.books.dissipated, b.books.dissipated) +
         !same_bits(a.books.guarded_turnover, b.books.guarded_turnover);
  return n;
}

// Largest difference of two states, each kind made relative to its natural scale: positions to
// the grain diameter (periodic, via the unwrapped images), velocities and spins to their rms.
double max_relative_difference(const Snapshot& a, const Snapshot& b, const imd::Box& box) {
  double v2 = 0, w2 = 0;
  for (const auto& s : a.grain) {
    v2 += s[3] * s[3] + s[4] * s[4] + s[5] * s[5];
    w2 += s[6] * s[6] + s[7] * s[7] + s[8] * s[8];
  }
  const double vrms = std::sqrt(v2 / (3.0 * a.grain.size())), wrms = std::sqrt(w2 / (3.0 * a.grain.size()));
  double worst = 0.0;
  auto compare = [&](const std::array<double, 9>& p, const std::array<double, 9>& q,
                     const std::array<std::int64_t, 3>& ip, const std::array<std::int64_t, 3>& iq) {
    for (int c = 0; c < 3; ++c) {
      const double up = p[c] + static_cast<double>(ip[c]) * box.L[c];
      const double uq = q[c] + static_cast<double>(iq[c]) * box.L[c];
      worst = std::max(worst, std::abs(up - uq));
      worst = std::max(worst, std::abs(p[3 + c] - q[3 + c]) / vrms);
      worst = std::max(worst, std::abs(p[6 + c] - q[6 + c]) / wrms);
    }
  };
  for (std::size_t i = 0; i < a.grain.size(); ++i) compare(a.grain[i], b.grain[i], a.image[i], b.image[i]);
  compare(a.intruder, b.intruder, a.intruder_image, b.intruder_image);
  return worst;
}

// ---------------------------------------------------------------------------------------------

// Same seed, same thread count: the trajectory is a deterministic function of its inputs,
// whether advanced in one call or in pieces.
void expect_bit_identical_reruns(int threads) {
  const System start = frictional_scene(5);
  Simulation a(start, scene_params(threads));
  Simulation b(start, scene_params(threads));
  const std::int64_t steps = 3000;
  a.advance(steps);
  for (const std::int64_t piece : {1, 19, 480, 1500, 1000}) b.advance(piece);
  ASSERT_EQ(a.step(), steps);
  ASSERT_EQ(b.step(), steps);
  // The scene exercised what it should: kicks, friction, work by F, rebuilds with re-sorting.
  EXPECT_GT(a.books().noise_input, 0.0);
  EXPECT_GT(a.books().dissipated, 0.0);
  EXPECT_GT(a.books().external_work, 0.0);
  EXPECT_GT(a.neighbours().sorts, 2);
  EXPECT_EQ(bit_differences(snapshot(a), snapshot(b)), 0u) << threads << " thread(s)";
}

TEST(Determinism, BitIdenticalRerunsOneThread) { expect_bit_identical_reruns(1); }
TEST(Determinism, BitIdenticalRerunsTwoThreads) { expect_bit_identical_reruns(2); }

// Inside one advance() call the closing half kick of a step and the opening one of the next are
// one pass (Simulation::close_and_open); stepping one step per call never joins them. Both give
// the same bits, books included, with and without friction. (The kicks' power sums are added in
// lanes of our own, grain_kicks: the vectoriser's reductions split the joined and the separate kick
// differently, and D then differs in its last bits for seeds 10 and 11, while seed 9 agrees by
// chance; hence three seeds.)
TEST(Determinism, JoinedHalfKicksGiveTheBitsOfSeparateOnes) {
  for (const std::uint32_t seed : {9u, 10u, 11u}) {
    for (const double mu : {0.1, 0.0}) {
      SCOPED_TRACE(::testing::Message() << (mu > 0 ? "friction" : "frictionless") << ", seed " << seed);
      System start = imd::test::random_fluid(0.30, {12.0, 8.0, 8.0}, mu, seed, 3.0, 1.0);
      if (mu > 0) imd::assign_maxwell_spins(start, 1.0, seed);
      start.external_force = 20.0;
      Simulation joined(start, scene_params(2));
      Simulation apart(start, scene_params(2));
      joined.advance(600);
      for (int s = 0; s < 600; ++s) apart.advance(1);
      EXPECT_EQ(bit_differences(snapshot(joined), snapshot(apart)), 0u);
      if (mu > 0) { EXPECT_GT(joined.books().dissipated, 0.0); }
    }
  }
}

// The trajectory is a function of the state at a step boundary alone: advance(300) and 300 calls
// of advance(1) give the same bits, books included, whether or not the guard sub-steps (a step
// it takes up starts from the grains' opening kick taken back, joined to the closing kick before
// it or not), with the books on and off, on 1 and 2 threads.
struct PiecesCase {
  bool substeps;
  bool books;
  int threads;
};

class AdvanceInPieces : public ::testing::TestWithParam<PiecesCase> {};

TEST_P(AdvanceInPieces, GivesTheBitsOfOneCall) {
  const PiecesCase c = GetParam();
  // Dense and pulled hard: the guard switches between plain and sub-stepped steps; or the
  // brief's scene, where it never sub-steps.
  System start =
      c.substeps ? imd::test::random_fluid(0.45, {16.0, 11.0, 11.0}, 0.1, 11, 3.0, 1.5) : frictional_scene(7);
  start.external_force = c.substeps ? 5000.0 : 20.0;
  StepParams p = scene_params(c.threads);
  p.books = c.books;
  Simulation whole(start, p);
  Simulation pieces(start, p);
  whole.advance(300);
  for (int s = 0; s < 300; ++s) pieces.advance(1);
  if (c.substeps) {
    ASSERT_GT(whole.guard_stats().guarded_steps, 20)
        << "the scene must switch between plain and sub-stepped steps";
    ASSERT_LT(whole.guard_stats().guarded_steps, 280);
  } else {
    ASSERT_EQ(whole.guard_stats().guarded_steps, 0);
  }
  EXPECT_EQ(whole.guard_stats().guarded_steps, pieces.guard_stats().guarded_steps);
  EXPECT_EQ(whole.guard_stats().substeps, pieces.guard_stats().substeps);
  EXPECT_EQ(bit_differences(snapshot(whole), snapshot(pieces)), 0u);
  EXPECT_GT(whole.books().noise_input, 0.0);
  if (c.books) {  // and the books close, to the run check's bound (integration.books_tolerance)
    const imd::EnergyBooks& b = whole.books();
    EXPECT_GT(b.dissipated, 0.0);
    EXPECT_GT(b.guarded_turnover, 0.0);  // ledger steps, whose snapshot and turnover join the passes
    const double scale = std::abs(b.initial) + std::abs(b.external_work) + b.noise_input + b.dissipated;
    EXPECT_LT(std::abs(b.residual(whole.total_energy())), 2e-3 * scale);
  }
}

INSTANTIATE_TEST_SUITE_P(Determinism, AdvanceInPieces,
                         ::testing::Values(PiecesCase{true, true, 1}, PiecesCase{true, true, 2},
                                           PiecesCase{true, false, 1}, PiecesCase{true, false, 2},
                                           PiecesCase{false, true, 1}, PiecesCase{false, true, 2},
                                           PiecesCase{false, false, 1}, PiecesCase{false, false, 2}),
                         [](const auto& info) {
                           const PiecesCase& c = info.param;
                           return std::string(c.substeps ? "SubSteps" : "NoSubSteps") +
                                  (c.books ? "BooksOn" : "BooksOff") + std::to_string(c.threads) + "Threads";
                         });

// The guard's ledger (books on): every opening kick leaves each grain's opening term, and a step
// whose rate x dt reaches kBooksLedgerRate books its turnover in its closing kick. Inside one
// advance() call both are in the joined kicks (Simulation::close_and_open); advance(1) never joins. A
// dilute scene, where contacts come and go, takes steps in and out of the ledger, and the books'
// ledger must have the same bits either way.
TEST(Determinism, LedgerStepsJoinedOrApartGiveTheSameBits) {
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(::testing::Message() << threads << " thread(s)");
    System start = imd::test::random_fluid(0.10, {14.0, 10.0, 10.0}, 0.1, 3, 3.0, 1.0);
    imd::assign_maxwell_spins(start, 1.0, 3);
    start.external_force = 20.0;
    Simulation whole(start, scene_params(threads));
    Simulation pieces(start, scene_params(threads));
    int entries = 0;  // plain steps out of the ledger followed by one in it
    bool before = false;
    for (int s = 0; s < 400; ++s) {
      const bool in = pieces.guard_rate() * pieces.params().dt >= imd::kBooksLedgerRate;
      entries += in && !before && s > 0;
      before = in;
      pieces.advance(1);
    }
    whole.advance(400);
    ASSERT_GT(entries, 3) << "the scene must step into the ledger between plain steps";
    EXPECT_GT(whole.books().guarded_turnover, 0.0);
    EXPECT_EQ(bit_differences(snapshot(whole), snapshot(pieces)), 0u);
  }
}

// 1 versus 2 threads: the force sums associate differently, so the trajectories differ by
// round-off that the chaotic dynamics then amplifies exponentially (printed below: ~1e-16 after
// one step, a few 1e-15 after 50, then an e-fold every ~200 steps until it saturates near
// t = 4). The bar 1e-10 at 50 steps is ~1e4 above that and ~1e9 below a wrong force or kick.
TEST(Determinism, OneVersusTwoThreadsAgreeToRoundOffEarly) {
  const System start = frictional_scene(5);
  Simulation one(start, scene_params(1));
  Simulation two(start, scene_params(2));
  const std::vector<std::int64_t> checkpoints = {1, 10, 20, 50, 100, 200, 500, 1000, 2000, 4000, 8000};
  std::vector<double> diff;
  std::int64_t done = 0;
  for (const std::int64_t c : checkpoints) {
    one.advance(c - done);
    two.advance(c - done);
    done = c;
    const Snapshot s1 = snapshot(one), s2 = snapshot(two);
    diff.push_back(max_relative_difference(s1, s2, start.box));
    if (c == 50) {
      // The books are sums over the same trajectory: they too agree to round-off.
      auto rel = [](double x, double y) { return std::abs(x - y) / std::max(std::abs(x), 1e-300); };
      EXPECT_LT(rel(s1.books.initial, s2.books.initial), 1e-10);
      EXPECT_LT(rel(s1.books.external_work, s2.books.external_work), 1e-10);
      EXPECT_LT(rel(s1.books.noise_input, s2.books.noise_input), 1e-10);
      EXPECT_LT(rel(s1.books.dissipated, s2.books.dissipated), 1e-10);
    }
    std::printf("  1 vs 2 threads, step %5lld (t = %.4f): max relative difference %.3e\n",
                static_cast<long long>(c), c * 0.0005, diff.back());
  }
  EXPECT_LT(diff[3], 1e-10) << "after 50 steps";
  // Growth rate between the first checkpoint beyond 50 steps and the last one still below 1e-3
  // (past that the difference saturates at the size of the attractor).
  std::size_t last = 3;
  for (std::size_t k = 4; k < diff.size(); ++k)
    if (diff[k] < 1e-3 && diff[k] > 0) last = k;
  if (last > 3 && diff[3] > 0) {
    const double lambda = std::log(diff[last] / diff[3]) / ((checkpoints[last] - checkpoints[3]) * 0.0005);
    std::printf("  growth rate lambda = %.1f per unit time (e-folding every %.0f steps)\n", lambda,
                1.0 / (lambda * 0.0005));
    RecordProperty("lyapunov_like_rate", std::to_string(lambda));
  }
}

// Storage order: permuting the grains before the run (kept as is with sort_every = 0, or
// re-sorted by cell with sort_every = 1) gives the same physics to round-off.
TEST(Determinism, ShuffledStorageGivesTheSamePhysicsEarly) {
  const System start = frictional_scene(9);
  System shuffled = start;
  shuffled.grains.permute(random_permutation(start.grains.size(), 0xabcdef));
  ASSERT_NE(shuffled.grains.id[0], start.grains.id[0]);
  Simulation ref(start, scene_params(2, 1));
  Simulation keep(shuffled, scene_params(2, 0));
  Simulation sorted(shuffled, scene_params(2, 1));
  for (const std::int64_t c : {10, 40, 10}) {  // steps 10, 50, 60: kicks at 20, 40, 60
    ref.advance(c);
    keep.advance(c);
    sorted.advance(c);
    const Snapshot r = snapshot(ref);
    const double dk = max_relative_difference(r, snapshot(keep), start.box);
    const double ds = max_relative_difference(r, snapshot(sorted), start.box);
    std::printf("  shuffled storage, step %lld: difference %.3e (sort_every 0), %.3e (sort_every 1)\n",
                static_cast<long long>(ref.step()), dk, ds);
    // A kick keyed by storage index would put the difference at the kick size, ~0.1 of vrms.
    EXPECT_LT(dk, 1e-10) << "step " << ref.step();
    EXPECT_LT(ds, 1e-10) << "step " << ref.step();
  }
  EXPECT_EQ(keep.neighbours().sorts, 0);
  EXPECT_GT(sorted.neighbours().sorts, 0);
}

// Without contacts the dynamics is exactly "drift + kicks", so the grain velocities are the
// kicks' running sums, bit for bit, whatever the storage order, sorting or thread count; this
// checks that the Simulation keys kick n (at step n n_kick) by (seed, id, n) with amplitude
// sqrt(12 xi^2 n_kick dt), and never kicks the intruder.
TEST(Determinism, KicksInsideTheSimulationAreAFunctionOfSeedIdAndKickIndex) {
  System base = imd::test::make_system({12.0, 8.0, 8.0}, 0.1, 3.0);
  // A lattice of spacing 2 (gaps of 0.9 against the shell's 1.1) with the intruder in a hole: the
  // grains' displacements over t = 0.1 stay below 0.1, so no pair ever comes within range.
  const imd::Vec3 pin{6.0, 4.0, 4.0};
  std::vector<imd::Vec3> sites;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) {
        const imd::Vec3 p{2.0 * i + 1.0, 2.0 * j + 1.0, 2.0 * k + 1.0};
        const double d = std::hypot(p[0] - pin[0], p[1] - pin[1], p[2] - pin[2]);
        if (d > 2.8) sites.push_back(p);
      }
  base.grains.resize(sites.size());
  for (std::size_t i = 0; i < sites.size(); ++i) {
    base.grains.x[i] = sites[i][0];
    base.grains.y[i] = sites[i][1];
    base.grains.z[i] = sites[i][2];
  }
  base.intruder.x = pin;
  base.intruder.id = static_cast<std::uint32_t>(sites.size());
  base.external_force = 20.0;
  System shuffled = base;
  shuffled.grains.permute(random_permutation(base.grains.size(), 42));

  const std::int64_t steps = 200;
  const StepParams p = scene_params(1, 1);
  std::vector<Snapshot> runs;
  for (const auto& [sys, threads, sort] : {std::tuple{&base, 1, 1}, std::tuple{&base, 2, 0},
                                           std::tuple{&shuffled, 1, 0}, std::tuple{&shuffled, 2, 1}}) {
    Simulation sim(*sys, scene_params(threads, sort));
    sim.advance(steps);
    EXPECT_EQ(sim.last_tally().contacts, 0u);
    runs.push_back(snapshot(sim));
  }
  for (std::size_t r = 1; r < runs.size(); ++r) {
    EXPECT_EQ(bit_differences(runs[0], runs[r], false), 0u) << "run " << r;
    // Books: the same terms summed in another order, each sum exact to ~N u of its size.
    EXPECT_NEAR(runs[r].books.noise_input, runs[0].books.noise_input, 1e-12 * runs[0].books.noise_input);
    EXPECT_NEAR(runs[r].books.external_work, runs[0].books.external_work,
                1e-12 * runs[0].books.external_work);
  }

  // The velocities are the kicks' running sums (the zero forces add exactly +0 in the
  // half-kicks). Not compared bit for bit: the compiler may fuse v + A a into one FMA in one
  // translation unit and not in another (it does: -march=native, contraction on), so the two
  // evaluations of one kick differ by <= u (2|v'| + |d|) and the errors add up over the kicks;
  // a kick keyed or scaled wrongly is off by O(A) = 0.35.
  const double A = imd::kick_amplitude(p.xi, p.n_kick * p.dt);
  std::size_t wrong = 0;
  for (std::uint32_t id = 0; id < runs[0].grain.size(); ++id) {
    std::array<double, 6> v{}, tol{};
    for (std::uint64_t kick = 1; kick <= static_cast<std::uint64_t>(steps / p.n_kick); ++kick) {
      const auto a = imd::uniform_symmetric4(p.seed, id, imd::RngPurpose::Kick, kick, 0);
      const auto b = imd::uniform_symmetric4(p.seed, id, imd::RngPurpose::Kick, kick, 1);
      const std::array<double, 6> d = {A * a[0], A * a[1], A * a[2], A * a[3], A * b[0], A * b[1]};
      for (int c = 0; c < 6; ++c) {
        v[c] += d[c];
        tol[c] += 2.0 * kUnit * (std::abs(v[c]) + 2.0 * std::abs(d[c]));
      }
    }
    for (int c = 0; c < 6; ++c) wrong += !(std::abs(v[c] - runs[0].grain[id][3 + c]) <= tol[c]);
  }
  EXPECT_EQ(wrong, 0u);
  // The intruder only feels F: v = F t / m after 2 * steps half-kicks of F dt / 2m, summed with
  // at most 2 steps roundings of u v each; no spin.
  const double v_exact = base.external_force * steps * p.dt / base.intruder.mass;
  EXPECT_NEAR(runs[0].intruder[3], v_exact, 2 * steps * kUnit * v_exact);
  for (int c : {4, 5, 6, 7, 8}) EXPECT_EQ(runs[0].intruder[c], 0.0);
}

}  // namespace

// integration.books = 0 (StepParams::books): the force loop skips the per-particle frictional
// forces and the kicks their power sums. Only the books read those, so the trajectory must be
// the same bits, through joined kicks, noise kicks and list rebuilds, on 1 and 2 threads, and
// the books' dissipation stays zero.
TEST(BooksOff, SameTrajectoryBitsWithoutTheBooks) {
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " thread(s)");
    const System start = frictional_scene(5);
    StepParams off = scene_params(threads);
    off.books = false;
    Simulation booked(start, scene_params(threads));
    Simulation unbooked(start, off);
    EXPECT_TRUE(booked.features().books);
    EXPECT_FALSE(unbooked.features().books);
    booked.advance(3000);
    unbooked.advance(3000);
    EXPECT_GT(booked.books().dissipated, 0.0);
    EXPECT_EQ(unbooked.books().dissipated, 0.0);
    EXPECT_GT(booked.neighbours().builds, 2);
    EXPECT_EQ(bit_differences(snapshot(booked), snapshot(unbooked), false), 0u);
  }
}

// The same through the guard's sub-steps (close_step and open_step without books, and the
// opening kick taken back); and without friction, where the kernels are the booked ones either
// way, the switch still takes the guard's ledger away (its pass ran nearly every step of an
// elastic phase) and leaves the trajectory's bits alone.
TEST(BooksOff, SameTrajectoryBitsThroughSubSteps) {
  StepParams on;
  on.threads = 1;
  StepParams off = on;
  off.books = false;
  for (const double mu : {0.1, 0.0}) {
    SCOPED_TRACE("mu = " + std::to_string(mu));
    System start = imd::test::random_fluid(0.45, {16.0, 11.0, 11.0}, mu, 11, 3.0, 1.5);
    start.external_force = 5000.0;
    Simulation booked(start, on);
    Simulation unbooked(start, off);
    EXPECT_TRUE(booked.features().books);
    EXPECT_FALSE(unbooked.features().books);
    booked.advance(300);
    unbooked.advance(300);
    ASSERT_GT(booked.guard_stats().guarded_steps, 20);
    EXPECT_EQ(booked.guard_stats().guarded_steps, unbooked.guard_stats().guarded_steps);
    EXPECT_GT(booked.books().guarded_turnover, 0.0);
    EXPECT_EQ(unbooked.books().guarded_turnover, 0.0);
    EXPECT_EQ(bit_differences(snapshot(booked), snapshot(unbooked), false), 0u);
  }
}

// More threads than this machine's two cores: three and four threads split the rows, the seam
// ranges and the reduction differently (the neighbour build once raced here), yet agree with one
// thread to round-off after 50 steps, and rerun bit-identically.
TEST(Determinism, ThreeAndFourThreadsAgreeWithOneToRoundOff) {
  const System start = frictional_scene(5);
  Simulation one(start, scene_params(1));
  one.advance(50);
  for (const int threads : {3, 4}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    Simulation many(start, scene_params(threads));
    Simulation again(start, scene_params(threads));
    many.advance(50);
    again.advance(50);
    EXPECT_GE(many.neighbours().builds, 1);  // built at this thread count
    EXPECT_LT(max_relative_difference(snapshot(one), snapshot(many), start.box), 1e-10);
    EXPECT_EQ(bit_differences(snapshot(many), snapshot(again)), 0u);
  }
}
