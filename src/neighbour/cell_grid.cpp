#include "intrudermd/neighbour/cell_grid.hpp"

#include <algorithm>
#include <cmath>

namespace imd {

namespace {

// Bits of c spread to every third place (c < 2^21).
std::uint64_t spread3(std::uint64_t c) {
  std::uint64_t r = 0;
  for (int b = 0; b < 21; ++b) r |= ((c >> b) & 1u) << (3 * b);
  return r;
}

// Cell numbers along the curve for an n[0] x n[1] x n[2] grid, by row position.
std::vector<std::uint32_t> number_cells(const std::array<int, 3>& n, CellOrder curve) {
  const std::size_t count = static_cast<std::size_t>(n[0]) * n[1] * n[2];
  std::vector<std::uint32_t> number(count);
  if (curve == CellOrder::Rows) {
    for (std::size_t c = 0; c < count; ++c) number[c] = static_cast<std::uint32_t>(c);
    return number;
  }
  // Morton codes of a grid that is not a power of two on each side leave gaps: rank them.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> code(count);
  for (int cz = 0; cz < n[2]; ++cz)
    for (int cy = 0; cy < n[1]; ++cy)
      for (int cx = 0; cx < n[0]; ++cx) {
        const auto row = static_cast<std::uint32_t>((cz * n[1] + cy) * n[0] + cx);
        code[row] = {spread3(cx) | spread3(cy) << 1 | spread3(cz) << 2, row};
      }
  std::sort(code.begin(), code.end());
  for (std::size_t k = 0; k < count; ++k) number[code[k].second] = static_cast<std::uint32_t>(k);
  return number;
}

// The image code (CellGrid::upper_image) along one axis of neighbour cell q of cell c, on an
// axis of n cells.
std::uint8_t image_code(int c, int q, int n) {
  if (n <= 2) return CellGrid::kEitherImage;  // q is both c + 1 and c - 1, or c itself both ways
  if (c == n - 1 && q == 0) return 1;
  if (c == 0 && q == n - 1) return 2;
  return 0;
}

}  // namespace

void CellGrid::resize(const Box& box, double min_size) {
  std::array<int, 3> want{};
  for (int a = 0; a < 3; ++a) want[a] = std::max(1, static_cast<int>(std::floor(box.L[a] / min_size)));
  const bool same = want == n && curve == numbered_ && !stencil_start.empty();
  for (int a = 0; a < 3; ++a) inv_size[a] = want[a] / box.L[a], length[a] = box.L[a];
  if (same) return;
  n = want;
  numbered_ = curve;
  number = number_cells(n, curve);
  start.assign(count() + 1, 0);
  stencil_start.assign(count() + 1, 0);
  stencil.clear();
  upper_start.assign(count() + 1, 0);
  upper.clear();
  upper_image.clear();
  // Cells in their own numbering, so that each one's stencil is one range of the table.
  std::vector<std::array<int, 3>> at(count());
  for (int cz = 0; cz < n[2]; ++cz)
    for (int cy = 0; cy < n[1]; ++cy)
      for (int cx = 0; cx < n[0]; ++cx) at[index(cx, cy, cz)] = {cx, cy, cz};
  for (int c = 0; c < count(); ++c) {
    const auto ax = axis_cells(at[c][0], 1, 0), ay = axis_cells(at[c][1], 1, 1),
               az = axis_cells(at[c][2], 1, 2);
    for (int z : az)
      for (int y : ay)
        for (int x : ax) stencil.push_back(static_cast<std::uint32_t>(index(x, y, z)));
    stencil_start[c + 1] = static_cast<std::uint32_t>(stencil.size());
    // The cells at or above c with their image codes, merged into runs of consecutive cells
    // with the same code.
    std::vector<std::pair<std::uint32_t, std::uint8_t>> up;
    for (std::uint32_t s = stencil_start[c]; s < stencil_start[c + 1]; ++s)
      if (stencil[s] >= static_cast<std::uint32_t>(c)) {
        std::uint8_t code = 0;
        for (int a = 0; a < 3; ++a)
          code |= static_cast<std::uint8_t>(image_code(at[c][a], at[stencil[s]][a], n[a]) << (2 * a));
        up.emplace_back(stencil[s], code);
      }
    std::sort(up.begin(), up.end());
    for (std::size_t k = 0; k < up.size();) {
      std::size_t e = k + 1;
      while (e < up.size() && up[e].first == up[e - 1].first + 1 && up[e].second == up[k].second) ++e;
      upper.push_back(up[k].first);
      upper.push_back(up[e - 1].first + 1);
      upper_image.push_back(up[k].second);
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
