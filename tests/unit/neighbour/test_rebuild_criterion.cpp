// The Verlet list's rebuild criterion: moves it allows keep every pair in range listed (forces
// from the stale list still equal the O(N^2) sum), moves beyond it ask for a rebuild, across
// periodic faces too, and a position that is not finite throws.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>
#include <set>
#include <string>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/forces/forces.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/observables/observables.hpp"
#include "support/pair_reference.hpp"

namespace {

using imd::Box;
using imd::ContactLaw;
using imd::NeighbourList;
using imd::System;
using imd::Vec3;
using namespace imd::test;

Vec3 random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> n01;
  Vec3 d{n01(rng), n01(rng), n01(rng)};
  const double m = norm(d);
  return {d[0] / m, d[1] / m, d[2] / m};
}

// As drift() moves a grain: not wrapped (the next build wraps it), so a stale list's plain rows
// still hold the minimum-image pairs.
void displace_grain(System& s, std::size_t i, const Vec3& d) {
  s.grains.x[i] += d[0];
  s.grains.y[i] += d[1];
  s.grains.z[i] += d[2];
}

void displace_intruder(System& s, const Vec3& d) {
  for (int a = 0; a < 3; ++a) {
    s.intruder.x[a] += d[a];
    s.box.wrap(s.intruder.x[a], a);
  }
}

class RebuildCriterion : public ::testing::TestWithParam<int> {};  // thread count

// Moves keep every core gap above this, as a fluid at T ~ 1 does (head-on at relative speed 2
// turns at g ~ 0.06): a pair squeezed to g -> 0 would make its force ill-conditioned (dF/dr ~
// 1/g^4) and the round-off bound too wide to be a test.
constexpr double kClearance = 0.03;

// Everything moves as far as the criterion allows (every grain just under skin/2, the intruder
// just under skin - skin/2): no rebuild is asked for, and the old lists still hold every pair
// now in range, so forces from them are still exact.
TEST_P(RebuildCriterion, SmallMovesKeepListsComplete) {
  const int threads = GetParam();
  for (const Scene& sc : {Scene{{8, 8, 8}, 0.30, 5, true}, Scene{{12, 7, 9}, 0.30, 3, false},
                          Scene{{8, 8, 8}, 0.45, 5, false}}) {
    SCOPED_TRACE(sc.name());
    Built b = make_scene(sc, 99u);
    System s = b.sys;
    NeighbourList nl;
    nl.skin = kSkin;
    nl.build(s, threads);
    EXPECT_FALSE(nl.needs_rebuild(s, threads));
    std::mt19937_64 rng(5);
    // The intruder first, as far as it can go (up to skin - skin/2, so that with the grains'
    // skin/2 the criterion is at its edge) without touching a core.
    double intruder_move = 0.0;
    for (const double m : {0.499 * kSkin, 0.35 * kSkin, 0.25 * kSkin, 0.15 * kSkin})
      for (int attempt = 0; attempt < 50 && intruder_move == 0.0; ++attempt) {
        const Vec3 d = random_direction(rng);
        System trial = s;
        displace_intruder(trial, {m * d[0], m * d[1], m * d[2]});
        if (imd::min_core_gap(trial) > kClearance) {
          s = trial;
          intruder_move = m;
        }
      }
    ASSERT_GT(intruder_move, 0.0);
    if (std::getenv("IMD_TEST_VERBOSE")) std::printf("intruder moved %.3f skin\n", intruder_move / kSkin);
    // Every grain moves by just under skin/2 in a random direction that keeps it off every core
    // (an overlapping pair is skipped by the force loop, so it would test nothing).
    std::size_t moved = 0;
    for (std::size_t i = 0; i < s.grains.size(); ++i)
      for (int attempt = 0; attempt < 20; ++attempt) {
        const Vec3 d = random_direction(rng);
        const double m = 0.999 * 0.5 * kSkin;
        Vec3 x = grain_x(s, i);
        for (int a = 0; a < 3; ++a) x[a] += m * d[a];
        bool clear = norm(separation(s.box, x, s.intruder.x)) > s.intruder_law.core + kClearance;
        for (std::size_t j = 0; j < s.grains.size() && clear; ++j)
          clear = j == i || norm(separation(s.box, x, grain_x(s, j))) > s.grain_law.core + kClearance;
        if (!clear) continue;
        displace_grain(s, i, {m * d[0], m * d[1], m * d[2]});
        ++moved;
        break;
      }
    if (std::getenv("IMD_TEST_VERBOSE")) std::printf("grains moved %zu of %zu\n", moved, s.grains.size());
    // Measured: ~95% at phi = 0.3 and ~60% at 0.45 (cages); the test needs many, not all.
    ASSERT_GT(moved, s.grains.size() / 2);
    EXPECT_FALSE(nl.needs_rebuild(s, threads));
    std::size_t outside = 0;  // grains the moves took out of the box: the raw separations' case
    for (std::size_t i = 0; i < s.grains.size(); ++i)
      for (int a = 0; a < 3; ++a) {
        const double xa = a == 0 ? s.grains.x[i] : (a == 1 ? s.grains.y[i] : s.grains.z[i]);
        outside += xa < 0.0 || xa >= s.box.L[a];
      }
    EXPECT_GT(outside, 0u);

    // Pairs in contact now (not merely in the list's range) must all be listed.
    const PairSet listed = listed_pairs(s, nl);
    const PairSet contact = brute_pairs(s, s.grain_law.shell);
    std::size_t missing = 0;
    for (const auto& p : contact) missing += listed.count(p) == 0;
    EXPECT_EQ(missing, 0u);
    const std::set<std::uint32_t> in_list = listed_intruder(s, nl);
    std::size_t missing_in = 0;
    for (const std::uint32_t j : brute_intruder(s, s.intruder_law.shell)) missing_in += in_list.count(j) == 0;
    EXPECT_EQ(missing_in, 0u);

    for (const bool friction : {false, true}) {
      System sf = s;
      set_mu(sf, friction ? 0.1 : 0.0);
      const Reference ref = brute_force(sf);
      ASSERT_EQ(ref.overlaps, 0);
      imd::ForceBuffers buf;
      const imd::ForceTally tally = imd::compute_forces(sf, nl, buf, threads, imd::kernel_for(sf));
      SCOPED_TRACE(friction ? "stale list, friction" : "stale list, no friction");
      expect_forces_match(sf, ref, tally, friction);
    }
  }
}

TEST_P(RebuildCriterion, LargeMovesAskForRebuild) {
  const int threads = GetParam();
  Built b = make_scene(Scene{{8, 8, 8}, 0.30, 3, false}, 11u);
  NeighbourList nl;
  nl.skin = kSkin;
  nl.build(b.sys, threads);
  const std::size_t n = b.sys.grains.size();
  std::mt19937_64 rng(8);
  // One grain anywhere in storage (last, first, middle: each thread's chunk) just over skin/2.
  for (const std::size_t i : {n - 1, std::size_t{0}, n / 2}) {
    System s = b.sys;
    const Vec3 u = random_direction(rng);
    const double m = 1.01 * 0.5 * kSkin;
    displace_grain(s, i, {m * u[0], m * u[1], m * u[2]});
    EXPECT_TRUE(nl.needs_rebuild(s, threads)) << "grain " << i;
  }
  // Across a periodic face: a wrapped move is a small move, not a box length.
  {
    System s = b.sys;
    s.grains.x[0] = 0.01;
    NeighbourList nl2;
    nl2.skin = kSkin;
    nl2.sort_every = 0;
    nl2.build(s, threads);
    displace_grain(s, 0, {-0.02, 0.0, 0.0});  // to L - 0.01
    EXPECT_FALSE(nl2.needs_rebuild(s, threads));
    displace_grain(s, 0, {-0.16, 0.0, 0.0});  // 0.18 > skin/2 from the build position
    EXPECT_TRUE(nl2.needs_rebuild(s, threads));
  }
  // The intruder alone: allowed up to the whole skin (its partners have not moved).
  {
    System s = b.sys;
    const Vec3 u = random_direction(rng);
    displace_intruder(s, {0.99 * kSkin * u[0], 0.99 * kSkin * u[1], 0.99 * kSkin * u[2]});
    EXPECT_FALSE(nl.needs_rebuild(s, threads));
    const std::set<std::uint32_t> in_list = listed_intruder(s, nl);
    for (const std::uint32_t j : brute_intruder(s, s.intruder_law.shell))
      EXPECT_TRUE(in_list.count(j)) << "grain " << j << " lost by a 0.99 skin intruder move";
    displace_intruder(s, {0.02 * kSkin * u[0], 0.02 * kSkin * u[1], 0.02 * kSkin * u[2]});
    EXPECT_TRUE(nl.needs_rebuild(s, threads));
  }
  // Intruder and a grain together: their sum counts.
  {
    System s = b.sys;
    displace_grain(s, 3, {0.4 * kSkin, 0.0, 0.0});
    displace_intruder(s, {0.0, 0.61 * kSkin, 0.0});
    EXPECT_TRUE(nl.needs_rebuild(s, threads));
  }
}

TEST_P(RebuildCriterion, NonFinitePositionThrows) {
  const int threads = GetParam();
  Built b = make_scene(Scene{{8, 8, 8}, 0.30, 3, false}, 12u);
  NeighbourList nl;
  nl.skin = kSkin;
  nl.build(b.sys, threads);
  const std::size_t n = b.sys.grains.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const std::size_t i : {std::size_t{0}, n / 2, n - 1}) {
    System s = b.sys;
    s.grains.x[i] = nan;
    EXPECT_THROW(nl.needs_rebuild(s, threads), imd::SimulationError) << "NaN x, grain " << i;
    s = b.sys;
    s.grains.z[i] = inf;
    EXPECT_THROW(nl.needs_rebuild(s, threads), imd::SimulationError) << "inf z, grain " << i;
  }
  // A NaN among grains that moved too far must still be reported, not masked by the rebuild.
  {
    System s = b.sys;
    displace_grain(s, 0, {0.9 * kSkin, 0.0, 0.0});
    s.grains.y[n - 1] = nan;
    EXPECT_THROW(nl.needs_rebuild(s, threads), imd::SimulationError);
  }
  {
    System s = b.sys;
    s.intruder.x[1] = nan;
    EXPECT_THROW(nl.needs_rebuild(s, threads), imd::SimulationError) << "NaN intruder";
    displace_grain(s, 0, {0.9 * kSkin, 0.0, 0.0});
    EXPECT_THROW(nl.needs_rebuild(s, threads), imd::SimulationError)
        << "NaN intruder hidden behind a grain that asks for a rebuild";
  }
}

INSTANTIATE_TEST_SUITE_P(Threads, RebuildCriterion, ::testing::Values(1, 2),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return "threads" + std::to_string(info.param);
                         });

}  // namespace
