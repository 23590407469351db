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
  upper_start.assign(count() + 1, 0);
  upper.clear();
  for (int cz = 0; cz < n[2]; ++cz)
    for (int cy = 0; cy < n[1]; ++cy)
      for (int cx = 0; cx < n[0]; ++cx) {
        const auto ax = axis_cells(cx, 1, 0), ay = axis_cells(cy, 1, 1), az = axis_cells(cz, 1, 2);
        for (int z : az)
          for (int y : ay)
            for (int x : ax) stencil.push_back(static_cast<std::uint32_t>(index(x, y, z)));
        const int c = index(cx, cy, cz);
        stencil_start[c + 1] = static_cast<std::uint32_t>(stencil.size());
        std::vector<std::uint32_t> up;
        for (std::uint32_t s = stencil_start[c]; s < stencil_start[c + 1]; ++s)
          if (stencil[s] >= static_cast<std::uint32_t>(c)) up.push_back(stencil[s]);
        std::sort(up.begin(), up.end());
        for (std::size_t k = 0; k < up.size();) {
          std::size_t e = k + 1;
          while (e < up.size() && up[e] == up[e - 1] + 1) ++e;
          upper.push_back(up[k]);
          upper.push_back(up[e - 1] + 1);
          k = e;
        }
        upper_start[c + 1] = static_cast<std::uint32_t>(upper.size() / 2);
      }
}

void CellGrid::bin(const Grains& g) {
  const std::size_t np = g.size();
  sorted = false;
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

void CellGrid::relabel_sorted() {
  std::vector<std::uint32_t> cells(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) cells[k] = cell_of[order[k]];
  cell_of.swap(cells);
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<std::uint32_t>(k);
  sorted = true;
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
