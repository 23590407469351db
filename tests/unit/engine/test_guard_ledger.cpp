// The guard's ledger (guard_ledger.hpp, EnergyBooks::guarded_turnover) against its definition:
// twice the largest |sum over x, y, z of (f0 + f)/2 min_image(x - x0)| of one particle between
// two looks, each particle found by its id. The ledger keeps its snapshot in storage order and
// follows re-sorts of the grains; the definition below keys it by id, as a look that cannot be
// confused by a re-sort. The turnover is a largest value (no sum, so no summation order) and each
// particle's work is the same arithmetic in the same order, so the two must agree bit for bit.
// This file is compiled without FMA contraction, as the engine is (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "intrudermd/engine/guard_ledger.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "intrudermd/observables/observables.hpp"
#include "support.hpp"

namespace {

using imd::System;

// Positions and forces by id (the intruder's last).
struct LookById {
  std::vector<std::array<double, 6>> grain;
  std::array<double, 6> intruder{};
};

LookById look(const System& s) {
  const imd::Grains& g = s.grains;
  LookById q;
  q.grain.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i)
    q.grain[g.id[i]] = {g.x[i], g.y[i], g.z[i], g.fx[i], g.fy[i], g.fz[i]};
  const imd::Intruder& in = s.intruder;
  q.intruder = {in.x[0], in.x[1], in.x[2], in.f[0], in.f[1], in.f[2]};
  return q;
}

double work(const imd::Box& box, const std::array<double, 6>& q, const std::array<double, 6>& now) {
  double w = 0.0;
  for (int c = 0; c < 3; ++c) w += 0.5 * (q[3 + c] + now[3 + c]) * box.min_image(now[c] - q[c], c);
  return std::abs(w);
}

// The definition: twice the largest |work| since q, over grains and intruder.
double turnover_by_id(const System& s, const LookById& q) {
  const LookById now = look(s);
  double most = 0.0;
  for (std::size_t k = 0; k < now.grain.size(); ++k)
    most = std::max(most, work(s.box, q.grain[k], now.grain[k]));
  if (s.intruder.present) most = std::max(most, work(s.box, q.intruder, now.intruder));
  return 2.0 * most;
}

// Moves every grain and changes its force, some across a periodic face and back into the box
// (as a neighbour build wraps them), and the intruder too.
void move_and_push(System& s, std::uint64_t seed) {
  imd::Grains& g = s.grains;
  const std::vector<std::uint32_t> r = imd::test::random_permutation(g.size(), seed);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double u = static_cast<double>(r[i]) / static_cast<double>(g.size()) - 0.5;  // in [-0.5, 0.5)
    g.x[i] += 0.01 * u, g.y[i] -= 0.02 * u, g.z[i] += 0.005;
    g.fx[i] = 30.0 * u, g.fy[i] = 3.0 - u, g.fz[i] = -7.0 * u * u;
    if (i % 17 == 0) {  // across the face at x = 0, then wrapped back into the box
      g.x[i] += s.box.L[0] - 0.01;
      g.ix[i] += s.box.wrap(g.x[i], 0);
    }
  }
  s.intruder.x[0] += 0.003;
  s.intruder.f = {-2.0, 1.0, 0.5};
}

TEST(GuardLedger, StorageOrderSnapshotFollowsAReSortAndMatchesTheDefinition) {
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(::testing::Message() << threads << " thread(s)");
    System s = imd::test::random_fluid(0.3, {10.0, 8.0, 8.0}, 0.1, 5, 3.0, 1.0);
    move_and_push(s, 1);  // forces that are not all zero
    imd::KineticSnapshot snap;
    imd::take_snapshot(s, snap, threads);
    const LookById q = look(s);
    move_and_push(s, 2);
    // A re-sort between the two looks, as a neighbour build inside a ledger step makes.
    imd::hold_order(s, snap);
    s.grains.permute(imd::test::random_permutation(s.grains.size(), 3));
    imd::follow_order(s, snap);
    const double expected = turnover_by_id(s, q);
    ASSERT_GT(expected, 0.0);
    EXPECT_EQ(imd::turnover_since(s, snap, threads), expected);
    // The snapshot is now at now: nothing has moved since.
    EXPECT_EQ(imd::turnover_since(s, snap, threads), 0.0);
  }
}

// A whole run: the ledger the Simulation books equals the definition's, step by step, for a
// scene whose steps go in and out of the ledger and whose neighbour builds re-sort the grains
// inside ledger steps; in one advance() call (the ledger joined to the kick-and-drift region) and
// in one call per step.
TEST(GuardLedger, RunBooksTheDefinitionsTurnover) {
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(::testing::Message() << threads << " thread(s)");
    System start = imd::test::random_fluid(0.10, {14.0, 10.0, 10.0}, 0.1, 3, 3.0, 1.0);
    imd::assign_maxwell_spins(start, 1.0, 3);
    start.external_force = 20.0;
    imd::StepParams p;
    p.n_kick = 20;
    p.seed = 77;
    p.threads = threads;
    imd::Simulation pieces(start, p);
    imd::Simulation whole(start, p);
    constexpr int kSteps = 1500;
    double expected = 0.0;
    int ledger_steps = 0, resorted_ledger_steps = 0;
    for (int s = 0; s < kSteps; ++s) {
      const double rate_dt = pieces.guard_rate() * p.dt;
      ASSERT_LE(rate_dt, 1.0) << "the scene must not sub-step (its weights are the plain steps')";
      const bool ledger = rate_dt >= imd::kBooksLedgerRate;
      const LookById q = look(pieces.system());
      const std::int64_t sorts = pieces.neighbours().sorts;
      pieces.advance(1);
      if (!ledger) continue;
      expected += rate_dt * rate_dt * turnover_by_id(pieces.system(), q);
      ++ledger_steps;
      resorted_ledger_steps += pieces.neighbours().sorts != sorts;
    }
    whole.advance(kSteps);
    ASSERT_GT(ledger_steps, 20);
    ASSERT_LT(ledger_steps, kSteps - 20) << "the scene must step in and out of the ledger";
    ASSERT_GT(resorted_ledger_steps, 0) << "a neighbour build must re-sort the grains inside a ledger step";
    EXPECT_EQ(pieces.books().guarded_turnover, expected);
    EXPECT_EQ(whole.books().guarded_turnover, expected);
  }
}

}  // namespace
