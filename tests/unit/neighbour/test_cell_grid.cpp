// The cell grid: periodic cells for positions just outside the box, and both cell numberings'
// stencils and upper runs.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <vector>

#include "intrudermd/base/box.hpp"
#include "intrudermd/neighbour/cell_grid.hpp"

namespace {

using imd::Box;

// Grains stand up to half the skin outside the box between list builds (drift() does not wrap):
// their cells are the periodic ones, so the observables that bin them find their neighbours.
TEST(CellGrid, PositionsJustOutsideTheBoxFallInThePeriodicCell) {
  Box box;
  box.L = {10.0, 7.0, 9.0};
  imd::CellGrid cg;
  cg.resize(box, 1.4);
  for (int a = 0; a < 3; ++a) {
    const int n = cg.n[a];
    ASSERT_GE(n, 3);
    EXPECT_EQ(cg.coordinate(-0.1, a), n - 1) << "axis " << a;
    EXPECT_EQ(cg.coordinate(box.L[a] + 0.1, a), 0) << "axis " << a;
    EXPECT_EQ(cg.coordinate(std::nextafter(box.L[a], 0.0), a), n - 1) << "axis " << a;
    EXPECT_EQ(cg.coordinate(0.0, a), 0) << "axis " << a;
    EXPECT_EQ(cg.coordinate(0.5 * box.L[a], a), static_cast<int>(0.5 * n)) << "axis " << a;
  }
}

// Either numbering of the cells is a permutation whose stencils hold the 27 cells around each
// cell (fewer where the grid is under three wide), and whose upper runs hold exactly the stencil
// cells at or above it, each once.
TEST(CellGrid, NumberingsGiveTheSameStencils) {
  for (const std::array<double, 3> L :
       {std::array<double, 3>{22.4, 9.8, 12.6}, std::array<double, 3>{9.0, 4.2, 4.2},
        std::array<double, 3>{9.0, 2.8, 1.5}}) {  // 3, 2 and 1 cells across
    imd::Box box;
    box.L = L;
    std::map<std::array<int, 3>, std::set<std::array<int, 3>>> stencil_of[2];
    for (const imd::CellOrder curve : {imd::CellOrder::Rows, imd::CellOrder::Morton}) {
      const int o = curve == imd::CellOrder::Morton;
      imd::CellGrid cg(curve);
      cg.resize(box, 1.4);
      const int count = cg.count();
      std::vector<std::array<int, 3>> at(count, {-1, -1, -1});
      for (int z = 0; z < cg.n[2]; ++z)
        for (int y = 0; y < cg.n[1]; ++y)
          for (int x = 0; x < cg.n[0]; ++x) {
            const int c = cg.index(x, y, z);
            ASSERT_GE(c, 0);
            ASSERT_LT(c, count);
            EXPECT_EQ(at[c][0], -1) << "cell number " << c << " given twice";
            at[c] = {x, y, z};
          }
      for (int c = 0; c < count; ++c) {
        std::set<std::array<int, 3>> cells;
        std::set<std::uint32_t> listed, above;
        for (std::uint32_t s = cg.stencil_start[c]; s < cg.stencil_start[c + 1]; ++s) {
          cells.insert(at[cg.stencil[s]]);
          EXPECT_TRUE(listed.insert(cg.stencil[s]).second) << "a cell twice in a stencil";
          if (cg.stencil[s] >= static_cast<std::uint32_t>(c)) above.insert(cg.stencil[s]);
        }
        std::set<std::array<int, 3>> want;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const std::array<int, 3> d{dx, dy, dz};
              std::array<int, 3> q{};
              for (int a = 0; a < 3; ++a) q[a] = ((at[c][a] + d[a]) % cg.n[a] + cg.n[a]) % cg.n[a];
              want.insert(q);
            }
        EXPECT_EQ(cells, want) << "cell " << c;
        std::multiset<std::uint32_t> runs;
        for (std::uint32_t u = cg.upper_start[c]; u < cg.upper_start[c + 1]; ++u)
          for (std::uint32_t k = cg.upper[2 * u]; k < cg.upper[2 * u + 1]; ++k) {
            runs.insert(k);
            // Every cell of a run is across the same faces from c (the build takes the run's
            // image instead of each pair's minimum image).
            int code = 0;
            for (int a = 0; a < 3; ++a) {
              const int here = at[c][a], there = at[k][a], m = cg.n[a];
              const int axis =
                  m <= 2 ? 3 : (here == m - 1 && there == 0 ? 1 : (here == 0 && there == m - 1 ? 2 : 0));
              code |= axis << (2 * a);
            }
            EXPECT_EQ(cg.upper_image[u], code) << "cell " << c << ", run cell " << k;
          }
        EXPECT_EQ(runs, std::multiset<std::uint32_t>(above.begin(), above.end())) << "cell " << c;
        stencil_of[o][at[c]] = cells;
      }
    }
    EXPECT_EQ(stencil_of[0], stencil_of[1]);
  }
}

}  // namespace
