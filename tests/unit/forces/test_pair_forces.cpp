// The force loop against the O(N^2) reference (support/pair_reference.hpp): forces, torques,
// dissipation and potential from imd::NeighbourList + imd::compute_forces equal a direct sum over
// all pairs for dense random scenes with the intruder, with pairs built to straddle every
// periodic face, edge and the corner; with and without friction, 1 to 3 threads, re-sorted
// storage and not; a list split for other threads; core overlaps.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include "intrudermd/forces/forces.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/base/parallel.hpp"
#include "support/pair_reference.hpp"

namespace {

using imd::Box;
using imd::ContactLaw;
using imd::NeighbourList;
using imd::System;
using imd::Vec3;
using namespace imd::test;

// The heart of it: list-based forces equal the direct sum for every thread count and storage
// order, with and without friction.
TEST_P(NeighbourForces, MatchBruteForceSum) {
  const Scene sc = GetParam();
  Built b = make_scene(sc, 4242u + static_cast<std::uint32_t>(sc.phi * 100 + sc.k));
  ASSERT_GT(imd::min_core_gap(b.sys), 0.0) << "scene has a core overlap";

  // The scene must exercise what it claims: built pairs in contact across their faces, or the
  // intruder's contacts straddling all three axes.
  const System& s0 = b.sys;
  for (std::size_t p = 0; p < b.pairs.size(); ++p) {
    const auto [i, j] = b.pairs[p];
    const Vec3 xi = grain_x(s0, i), xj = grain_x(s0, j);
    const double r = norm(separation(s0.box, xi, xj));
    ASSERT_GT(r, s0.grain_law.core);
    ASSERT_LT(r, s0.grain_law.shell) << "built pair " << p << " not in contact";
    for (int a = 0; a < 3; ++a)
      ASSERT_EQ(std::abs(xi[a] - xj[a]) > 0.5 * s0.box.L[a], b.straddles[p][a])
          << "built pair " << p << " axis " << a;
  }
  if (sc.intruder_at_corner) {
    std::array<int, 3> across{};
    for (std::size_t j = 0; j < s0.grains.size(); ++j) {
      const Vec3 xj = grain_x(s0, j);
      if (norm(separation(s0.box, s0.intruder.x, xj)) >= s0.intruder_law.shell) continue;
      for (int a = 0; a < 3; ++a) across[a] += std::abs(s0.intruder.x[a] - xj[a]) > 0.5 * s0.box.L[a];
    }
    for (int a = 0; a < 3; ++a) ASSERT_GT(across[a], 0) << "no intruder contact across axis " << a;
  }

  for (const bool friction : {false, true}) {
    System base = b.sys;
    set_mu(base, friction ? 0.1 : 0.0);
    const Reference ref = brute_force(base);
    ASSERT_EQ(ref.overlaps, 0);
    // Placement at 1.05 gives ~0.5 contacts per grain at phi = 0.3, ~1.5 at 0.45.
    ASSERT_GT(ref.contacts, base.grains.size() / 4) << "scene is not dense";
    for (const int threads : {1, 2, 3})
      for (const int sort_every : {0, 1}) {
        SCOPED_TRACE(::testing::Message()
                     << "friction " << friction << ", threads " << threads << ", sort_every " << sort_every);
        System s = base;
        poison_forces(s, friction);
        NeighbourList nl;
        nl.skin = kSkin;
        nl.sort_every = sort_every;
        nl.build(s, threads);
        std::size_t moved = 0;
        for (std::size_t i = 0; i < s.grains.size(); ++i) moved += s.grains.id[i] != i;
        if (sort_every == 1)
          ASSERT_GT(moved, s.grains.size() / 2) << "re-sort did not permute: id test is vacuous";
        else
          ASSERT_EQ(moved, 0u);
        if (threads > 1) {
          // Each thread's imports are exactly the pairs of other threads' rows with a partner in
          // its chunk, as (own partner, foreign row grain), by source thread then list order.
          ASSERT_EQ(nl.import_threads, threads);
          const std::size_t n = s.grains.size();
          std::size_t crossing = 0;
          for (int u = 0; u < threads; ++u) {
            const imd::Range c = imd::static_chunk(n, u, threads);
            std::vector<std::pair<std::uint32_t, std::uint32_t>> expect;
            for (std::size_t k = 0; k < nl.list.size(); ++k)
              if (nl.list[k] >= c.begin && nl.list[k] < c.end && nl.owner[k] < c.begin)
                expect.emplace_back(nl.list[k], nl.owner[k]);
            std::vector<std::pair<std::uint32_t, std::uint32_t>> got;
            for (std::size_t q = nl.import_offset[u]; q < nl.import_offset[u + 1]; ++q)
              got.emplace_back(nl.import_owner[q], nl.import_list[q]);
            EXPECT_EQ(got, expect) << "thread " << u;
            crossing += got.size();
          }
          ASSERT_GT(crossing, 0u) << "no pair crosses the threads' chunks: the imports are untested";
        }
        imd::ForceBuffers buf;
        const imd::ForceTally tally = imd::compute_forces(s, nl, buf, threads, imd::kernel_for(s));
        expect_forces_match(s, ref, tally, friction);
        EXPECT_NEAR(imd::potential_energy(s, nl, threads), ref.potential,
                    component_tolerance(static_cast<int>(ref.contacts), ref.potential, ref.sigma_potential));
      }
  }
}

// A list split for one thread count, used at another: the force loop runs it on one thread
// (the imports belong to the split), which gives exactly the one-thread forces.
TEST(NeighbourForcesThreads, AListSplitForOtherThreadsRunsOnOne) {
  System base = imd::test::random_fluid(0.30, {16.0, 12.0, 12.0}, 0.1, 21, 3.0, 1.0);
  NeighbourList nl;
  nl.skin = kSkin;
  nl.build(base, 2);
  ASSERT_EQ(nl.import_threads, 2);
  System one = base, other = base;
  imd::ForceBuffers b1, b3;
  const imd::ForceTally t1 = imd::compute_forces(one, nl, b1, 1, imd::kernel_for(one));
  const imd::ForceTally t3 = imd::compute_forces(other, nl, b3, 3, imd::kernel_for(other));
  EXPECT_EQ(one.grains.fx, other.grains.fx);
  EXPECT_EQ(one.grains.ty, other.grains.ty);
  EXPECT_EQ(one.intruder.f, other.intruder.f);
  EXPECT_EQ(t1.contacts, t3.contacts);
  EXPECT_GT(t1.contacts, 0u);
}

// Core overlaps in the force loop: they are reported (the closest pair, its distance), add no
// force, torque, dissipation or contact, and do not feed the step guard's rates. Three pairs in
// a small box, one across a face: A-B overlapping (0.93), A-C in contact (1.05), D-E
// overlapping deeper (0.9) across the x face, friction and spins on.
TEST(ForceLoop, CoreOverlapsAreReportedAndAddNothing) {
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(::testing::Message() << threads << " thread(s)");
    System s = imd::test::make_system({9.0, 9.0, 9.0}, 0.2);
    s.grains.resize(5);
    const Vec3 at[5] = {
        {4.0, 4.0, 4.0}, {4.93, 4.0, 4.0}, {4.0, 5.05, 4.0}, {0.3, 7.0, 7.0}, {8.4, 7.0, 7.0}};
    for (std::size_t i = 0; i < 5; ++i) {
      s.grains.x[i] = at[i][0], s.grains.y[i] = at[i][1], s.grains.z[i] = at[i][2];
      s.grains.vx[i] = 0.1 * i, s.grains.vy[i] = -0.2, s.grains.vz[i] = 0.3;
      s.grains.wx[i] = 0.5, s.grains.wy[i] = 0.1 * i, s.grains.wz[i] = -0.4;
      s.grains.id[i] = static_cast<std::uint32_t>(i);
    }
    NeighbourList nl;
    nl.skin = kSkin;
    nl.sort_every = 0;  // keep the storage order: A..E are 0..4
    nl.build(s, threads);
    imd::ForceBuffers buf;
    const imd::ForceTally tally = imd::compute_forces(s, nl, buf, threads, imd::kernel_for(s, true));
    ASSERT_TRUE(tally.overlap.found);
    EXPECT_EQ(std::min(tally.overlap.i, tally.overlap.j), 3u);  // the deeper pair, D-E
    EXPECT_EQ(std::max(tally.overlap.i, tally.overlap.j), 4u);
    EXPECT_NEAR(tally.overlap.r, 0.9, 1e-12);
    EXPECT_EQ(tally.contacts, 1u);
    // A-C alone, from the contact law.
    const imd::PairContribution p = imd::pair_contribution<true, true>(
        s.grain_law, 0.0, -1.05, 0.0, 1.05 * 1.05, s.grains.vx[0] - s.grains.vx[2], 0.0, 0.0,
        s.grains.wx[0] + s.grains.wx[2], s.grains.wy[0] + s.grains.wy[2], s.grains.wz[0] + s.grains.wz[2]);
    EXPECT_NEAR(s.grains.fy[0], p.fy, 1e-12 * std::abs(p.fy));
    EXPECT_NEAR(s.grains.fy[2], -p.fy, 1e-12 * std::abs(p.fy));
    EXPECT_NEAR(tally.dissipation, -p.power, 1e-12 * std::abs(p.power));
    EXPECT_NEAR(tally.closing, p.closing, 1e-12 * std::abs(p.closing) + 1e-300);
    EXPECT_NEAR(tally.omega2, p.stiffness / (0.5 * s.grains.mass), 1e-12 * p.stiffness);
    for (const std::size_t i : {1u, 3u, 4u}) {
      EXPECT_EQ(s.grains.fx[i], 0.0) << "grain " << i;
      EXPECT_EQ(s.grains.fy[i], 0.0) << "grain " << i;
      EXPECT_EQ(s.grains.fz[i], 0.0) << "grain " << i;
      EXPECT_EQ(s.grains.tx[i], 0.0) << "grain " << i;
      EXPECT_EQ(s.grains.tz[i], 0.0) << "grain " << i;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, NeighbourForces, ::testing::ValuesIn(test_scenes()), scene_name);

}  // namespace
