// The full-list reference (tests/support/full_list.hpp) against the O(N^2) sum, at one and two
// threads, and its list against the half list it mirrors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <utility>

#include "intrudermd/forces/forces.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "support/full_list.hpp"
#include "support/pair_reference.hpp"

namespace {

using imd::Box;
using imd::ContactLaw;
using imd::NeighbourList;
using imd::System;
using imd::Vec3;
using namespace imd::test;

// The full-list alternative: every half pair in both rows; forces equal to the direct sum; the
// same force bits at one and two threads (nothing is reduced); the tally as the half list's.
TEST_P(NeighbourForces, FullListMatchesBruteForceAtAnyThreadCount) {
  const Scene sc = GetParam();
  Built b = make_scene(sc, 5151u + static_cast<std::uint32_t>(sc.phi * 100 + sc.k));
  for (const bool friction : {false, true}) {
    SCOPED_TRACE(friction ? "friction" : "no friction");
    System base = b.sys;
    set_mu(base, friction ? 0.1 : 0.0);
    const Reference ref = brute_force(base);
    ASSERT_EQ(ref.overlaps, 0);
    NeighbourList nl;
    nl.skin = kSkin;
    nl.build(base, 1);
    const imd::FullList full = imd::mirror(nl, base.grains.size());
    ASSERT_EQ(full.list.size(), 2 * nl.pair_count());
    std::set<std::pair<std::uint32_t, std::uint32_t>> half_pairs, full_pairs;
    for (std::size_t i = 0; i < base.grains.size(); ++i) {
      nl.for_each_partner(
          i, [&](std::uint32_t j, std::uint32_t) { half_pairs.emplace(static_cast<std::uint32_t>(i), j); });
      for (std::uint32_t k = full.offset[i]; k < full.offset[i + 1]; ++k) {
        EXPECT_EQ(full.owner[k], i);
        full_pairs.emplace(static_cast<std::uint32_t>(i), full.list[k]);
      }
    }
    for (const auto& [i, j] : half_pairs) {
      EXPECT_TRUE(full_pairs.count({i, j})) << i << "-" << j;
      EXPECT_TRUE(full_pairs.count({j, i})) << j << "-" << i;
    }
    EXPECT_EQ(full_pairs.size(), 2 * half_pairs.size());

    imd::ForceBuffers half_buf;
    System h = base;
    const imd::ForceTally half_tally = imd::compute_forces(h, nl, half_buf, 1, imd::kernel_for(h));
    System one = base, two = base;
    poison_forces(one, friction);
    poison_forces(two, friction);
    imd::ForceBuffers buf1, buf2;
    const imd::ForceTally t1 = imd::compute_forces_full(one, nl, full, buf1, 1, imd::kernel_for(one));
    const imd::ForceTally t2 = imd::compute_forces_full(two, nl, full, buf2, 2, imd::kernel_for(two));
    expect_forces_match(one, ref, t1, friction);
    EXPECT_EQ(t1.contacts, half_tally.contacts);
    EXPECT_NEAR(t1.dissipation, half_tally.dissipation, 1e-12 * (1.0 + std::abs(half_tally.dissipation)));
    EXPECT_EQ(one.grains.fx, two.grains.fx);
    EXPECT_EQ(one.grains.fy, two.grains.fy);
    EXPECT_EQ(one.grains.fz, two.grains.fz);
    if (friction) {
      EXPECT_EQ(one.grains.tx, two.grains.tx);
      EXPECT_EQ(buf1.ffx, buf2.ffx);
    }
    // The dissipation is a diagnostic summed per thread: equal to round-off only.
    EXPECT_NEAR(t1.dissipation, t2.dissipation, 1e-12 * (1.0 + std::abs(t1.dissipation)));
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, NeighbourForces, ::testing::ValuesIn(test_scenes()), scene_name);

}  // namespace
