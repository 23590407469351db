// The guard's ledger (guard_ledger.hpp, EnergyBooks::guarded_turnover) against its definition:
// twice the largest |work| of one particle over a step, the work of a grain being its mean force
// dotted with its drift, h/2 (f0 + f) . v_half with v_half = v0 + f0 h/2m, each grain found by its
// id (the ledger keeps its terms in storage order and follows re-sorts of the grains; a look by
// id cannot be confused by one), and the intruder's (f0 + f)/2 . min_image(x - x0). The turnover is
// a largest value (no sum, so no summation order) and each grain's terms are the kicks'
// arithmetic in their order, so the two agree bit for bit; the work from positions, x - x0 in
// place of h v_half, agrees to the drift's rounding. This file is compiled without FMA
// contraction, as the engine is (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "intrudermd/engine/guard_ledger.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/observables/observables.hpp"
#include "support.hpp"

namespace {

using imd::System;

// Positions, velocities and forces by id; the intruder's position and force.
struct LookById {
  std::vector<std::array<double, 9>> grain;
  std::array<double, 6> intruder{};
};

LookById look(const System& s) {
  const imd::Grains& g = s.grains;
  LookById q;
  q.grain.resize(g.size());
  for (std::size_t i = 0; i < g.size(); ++i)
    q.grain[g.id[i]] = {g.x[i], g.y[i], g.z[i], g.vx[i], g.vy[i], g.vz[i], g.fx[i], g.fy[i], g.fz[i]};
  const imd::Intruder& in = s.intruder;
  q.intruder = {in.x[0], in.x[1], in.x[2], in.f[0], in.f[1], in.f[2]};
  return q;
}

double intruder_work(const System& s, const LookById& q, const LookById& now) {
  double w = 0.0;
  for (int c = 0; c < 3; ++c)
    w +=
        0.5 * (q.intruder[3 + c] + now.intruder[3 + c]) * s.box.min_image(now.intruder[c] - q.intruder[c], c);
  return std::abs(w);
}

// The definition over one plain step h from q: grains by their drift's velocity.
double turnover_by_id(const System& s, const LookById& q, double h) {
  const LookById now = look(s);
  const double a = 0.5 * h / s.grains.mass;  // the opening kick's factor, as kick_chunk computes it
  double most = 0.0;
  for (std::size_t k = 0; k < now.grain.size(); ++k) {
    const std::array<double, 9>& o = q.grain[k];
    const std::array<double, 9>& f = now.grain[k];
    const double ux = o[3] + a * o[6], uy = o[4] + a * o[7], uz = o[5] + a * o[8];
    const double opening = o[6] * ux + o[7] * uy + o[8] * uz;
    const double closing = f[6] * ux + f[7] * uy + f[8] * uz;
    most = std::max(most, 0.5 * h * std::abs(opening + closing));
  }
  if (s.intruder.present) most = std::max(most, intruder_work(s, q, now));
  return 2.0 * most;
}

// The same turnover with each grain's displacement from its positions, min_image(x - x0).
double turnover_from_positions(const System& s, const LookById& q) {
  const LookById now = look(s);
  double most = 0.0;
  for (std::size_t k = 0; k < now.grain.size(); ++k) {
    double w = 0.0;
    for (int c = 0; c < 3; ++c)
      w += 0.5 * (q.grain[k][6 + c] + now.grain[k][6 + c]) *
           s.box.min_image(now.grain[k][c] - q.grain[k][c], c);
    most = std::max(most, std::abs(w));
  }
  if (s.intruder.present) most = std::max(most, intruder_work(s, q, now));
  return 2.0 * most;
}

TEST(GuardLedger, OpeningTermsFollowAReSortOfTheGrains) {
  // The mechanism the run uses: a neighbour build that re-sorts the grains carries the ledger.
  System s = imd::test::random_fluid(0.3, {10.0, 8.0, 8.0}, 0.1, 5, 3.0, 1.0);
  s.grains.permute(imd::test::random_permutation(s.grains.size(), 3));  // storage not by cell
  imd::GuardLedger ledger;
  imd::size_ledger(s, ledger);
  ASSERT_TRUE(ledger.sized_for(s.grains));
  for (std::size_t i = 0; i < s.grains.size(); ++i) ledger.opening[i] = 0.5 + s.grains.id[i];
  const std::vector<std::uint32_t> before = s.grains.id;
  imd::NeighbourList nl;
  nl.sort_every = 1;
  nl.build(s, 1, &ledger.opening);
  ASSERT_EQ(nl.sorts, 1);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < s.grains.size(); ++i) {
    EXPECT_EQ(ledger.opening[i], 0.5 + s.grains.id[i]) << "grain " << i;
    moved += s.grains.id[i] != before[i];
  }
  EXPECT_GT(moved, s.grains.size() / 2) << "the sort must move most grains";
}

// The intruder's share: its work since its snapshot, the snapshot then at now.
TEST(GuardLedger, IntrudersWorkSinceItsSnapshot) {
  System s = imd::test::random_fluid(0.1, {10.0, 8.0, 8.0}, 0.1, 5, 3.0, 1.0);
  ASSERT_TRUE(s.intruder.present);
  s.intruder.x = {9.99, 4.0, 4.0};
  s.intruder.f = {2.0, -1.0, 0.0};
  imd::GuardLedger ledger;
  imd::snapshot_intruder(s, ledger);
  s.intruder.x = {0.01, 4.5, 4.0};  // across the face at x = L: displacement +0.02 in x
  s.intruder.f = {4.0, 1.0, 3.0};
  const double expected = 2.0 * std::abs(0.5 * (2.0 + 4.0) * 0.02 + 0.5 * (-1.0 + 1.0) * 0.5);
  EXPECT_NEAR(imd::turnover_of(0.0, s, ledger), expected, 1e-12);
  EXPECT_EQ(imd::turnover_of(0.0, s, ledger), 0.0) << "the snapshot is at now";
  EXPECT_EQ(imd::turnover_of(0.25, s, ledger), 0.5) << "the grains' largest, doubled";
}

// A whole run: the ledger the Simulation books equals the definition's, step by step, for a
// scene whose steps go in and out of the ledger and whose neighbour builds re-sort the grains
// inside ledger steps; in one advance() call (the ledger in the joined kicks) and in one call
// per step (the opening term in the opening kick, the closing one in the closing kick).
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
    double expected = 0.0, from_positions = 0.0;
    int ledger_steps = 0, resorted_ledger_steps = 0;
    for (int s = 0; s < kSteps; ++s) {
      const double rate_dt = pieces.guard_rate() * p.dt;
      ASSERT_LE(rate_dt, 1.0) << "the scene must not sub-step (its weights are the plain steps')";
      const bool ledger = rate_dt >= imd::kBooksLedgerRate;
      const LookById q = look(pieces.system());
      const std::int64_t sorts = pieces.neighbours().sorts;
      pieces.advance(1);
      if (!ledger) continue;
      expected += rate_dt * rate_dt * turnover_by_id(pieces.system(), q, p.dt);
      from_positions += rate_dt * rate_dt * turnover_from_positions(pieces.system(), q);
      ++ledger_steps;
      resorted_ledger_steps += pieces.neighbours().sorts != sorts;
    }
    whole.advance(kSteps);
    ASSERT_GT(ledger_steps, 20);
    ASSERT_LT(ledger_steps, kSteps - 20) << "the scene must step in and out of the ledger";
    ASSERT_GT(resorted_ledger_steps, 0) << "a neighbour build must re-sort the grains inside a ledger step";
    EXPECT_EQ(pieces.books().guarded_turnover, expected);
    EXPECT_EQ(whole.books().guarded_turnover, expected);
    // x - x0 against h v_half: the drift rounds x0 + h v_half to the box's coordinates (|x| < 14,
    // to a relative 1e-16 of them), so the two differ in the last digits of the work (1.1e-14 of
    // it here); a wrong term (a missing force, the wrong velocity) by O(1).
    EXPECT_NEAR(expected, from_positions, 1e-12 * from_positions);
  }
}

}  // namespace
