#include "intrudermd/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace imd {

void CellGrid::resize(const Box& box, double min_size) {
  std::array<int, 3> want{};
  for (int a = 0; a < 3; ++a) want[a] = std::max(1, static_cast<int>(std::floor(box.L[a] / min_size)));
  const bool same = want == n && !stencil_start.empty();
  for (int a = 0; a < 3; ++a) inv_size[a] = want[a] / box.L[a];
  if (same) return;
  n = want;
  start.assign(count() + 1, 0);
  stencil_start.assign(count() + 1, 0);
  stencil.clear();
  for (int cz = 0; cz < n[2]; ++cz)
    for (int cy = 0; cy < n[1]; ++cy)
      for (int cx = 0; cx < n[0]; ++cx) {
        const auto ax = axis_cells(cx, 1, 0), ay = axis_cells(cy, 1, 1), az = axis_cells(cz, 1, 2);
        for (int z : az)
          for (int y : ay)
            for (int x : ax) stencil.push_back(static_cast<std::uint32_t>(index(x, y, z)));
        stencil_start[index(cx, cy, cz) + 1] = static_cast<std::uint32_t>(stencil.size());
      }
}

void CellGrid::bin(const Grains& g) {
  const std::size_t np = g.size();
  cell_of.resize(np);
  order.resize(np);
  std::fill(start.begin(), start.end(), 0u);
  for (std::size_t i = 0; i < np; ++i) {
    const int c = index(coordinate(g.x[i], 0), coordinate(g.y[i], 1), coordinate(g.z[i], 2));
    cell_of[i] = static_cast<std::uint32_t>(c);
    ++start[c + 1];
  }
  for (int c = 0; c < count(); ++c) start[c + 1] += start[c];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
  for (std::size_t i = 0; i < np; ++i) order[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

std::vector<int> CellGrid::axis_cells(int centre, int reach, int a) const {
  std::vector<int> cells;
  for (int d = -reach; d <= reach; ++d) {
    const int c = ((centre + d) % n[a] + n[a]) % n[a];
    if (std::find(cells.begin(), cells.end(), c) == cells.end()) cells.push_back(c);
  }
  return cells;
}

}  // namespace imd
