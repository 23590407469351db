// The Verlet list as built: the half list holds exactly the pairs within range, each once, in the
// rows the force loop expects; the intruder's list exactly its grains; the cells sized by the
// grain range alone; for both cell numberings, 1 and 2 threads, re-sorted storage and not.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

#include "intrudermd/neighbour/cell_grid.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "support/periodic_scenes.hpp"

namespace {

using imd::Box;
using imd::ContactLaw;
using imd::NeighbourList;
using imd::System;
using imd::Vec3;
using namespace imd::test;

// The half list holds exactly the pairs within R2 + skin, each once; the intruder list exactly
// the grains within its range + skin; the cells are sized by the grain range alone.
TEST_P(NeighbourForces, ListsHoldExactlyThePairsInRange) {
  const Scene sc = GetParam();
  Built b = make_scene(sc, 777u);
  for (const imd::CellOrder curve : {imd::CellOrder::Rows, imd::CellOrder::Morton})
    for (const int threads : {1, 2})
      for (const int sort_every : {0, 1}) {
        SCOPED_TRACE(::testing::Message() << "threads " << threads << ", sort_every " << sort_every
                                          << ", Morton " << (curve == imd::CellOrder::Morton));
        System s = b.sys;
        NeighbourList nl;
        nl.cells.curve = curve;
        nl.skin = kSkin;
        nl.sort_every = sort_every;
        nl.build(s, threads);
        const PairSet want = brute_pairs(s, s.grain_law.shell + kSkin);
        EXPECT_EQ(listed_pairs(s, nl), want);
        const std::set<std::uint32_t> want_in = brute_intruder(s, s.intruder_law.shell + kSkin);
        ASSERT_GT(want_in.size(), 10u);
        EXPECT_EQ(listed_intruder(s, nl), want_in);
        for (const auto& [i, j] : b.pairs) EXPECT_TRUE(want.count({i, j})) << i << "-" << j;
        // Cells from the grain-grain range 1.1 + skin, never from the intruder's (3.6 for k = 5,
        // which would give floor(8 / 3.6) = 2 cells instead of 5).
        for (int a = 0; a < 3; ++a)
          EXPECT_EQ(nl.cells.n[a], std::max(1, static_cast<int>(std::floor(sc.L[a] / (1.1 + kSkin)))))
              << "axis " << a;
      }
}

INSTANTIATE_TEST_SUITE_P(Scenes, NeighbourForces, ::testing::ValuesIn(test_scenes()), scene_name);

}  // namespace
