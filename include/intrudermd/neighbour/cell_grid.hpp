#pragma once
// Link cells over the periodic box: each cell at least `min_size` wide, so that all pairs within
// that range sit in the 27 cells around a particle. The grain-grain range alone sets the size;
// the intruder walks a wider stencil of its own (NeighbourList::build).
#include <array>
#include <cstdint>
#include <vector>

#include "intrudermd/base/box.hpp"
#include "intrudermd/base/particles.hpp"

namespace imd {

// How the cells are numbered, and so the storage order a sort leaves: rows (x fastest, then y,
// then z) or the Morton (Z-order) curve, meant to keep the 27 cells of a stencil closer in memory.
enum class CellOrder { Rows, Morton };
// The order of the neighbour list's cells. Morton against rows (whole steps, A/B in
// one run): 0.97-1.03x at N = 12007 and 55960, equal at 3e5 and 8% slower at 1e6
// (bench/RESULTS.md), so rows are used.
inline constexpr CellOrder kNeighbourCellOrder = CellOrder::Rows;

struct CellGrid {
  CellGrid() = default;
  explicit CellGrid(CellOrder c) : curve(c) {}

  CellOrder curve = CellOrder::Rows;
  std::array<int, 3> n{1, 1, 1};            // cells along each axis
  std::array<double, 3> inv_size{1, 1, 1};  // inverse cell edges
  std::array<double, 3> length{1, 1, 1};    // the box's edges
  std::vector<std::uint32_t> start;         // particles of cell c: order[start[c] .. start[c+1])
  std::vector<std::uint32_t> order;         // particle indices grouped by cell
  std::vector<std::uint32_t> cell_of;       // cell of each particle
  bool sorted = false;  // order is the identity (storage grouped by cell): set by relabel_sorted()
  // The distinct cells within one cell of cell c (itself included): stencil[stencil_start[c] ..].
  std::vector<std::uint32_t> stencil_start, stencil;
  // The same cells restricted to those >= c, merged into runs of consecutive cell indices
  // [first, last): cell c's runs are upper[upper_start[c] ..], two words each. With storage
  // sorted by cell a run is one contiguous range of particles, and every pair of neighbouring
  // cells is met once, from its lower cell (the half list's j > i for free).
  std::vector<std::uint32_t> upper_start, upper;
  // Each run's periodic image, one code a run: two bits an axis (bits 2a, 2a + 1), 0 = the cells
  // are not across a face from c, 1 = across the upper face (the run's particles' images are at
  // x_j + L: the separation is (x_i - L) - x_j), 2 = across the lower face ((x_i + L) - x_j), 3 =
  // either (an axis of 1 or 2 cells: the minimum image decides pair by pair). The cells of a run
  // share their code (runs split where it changes).
  std::vector<std::uint8_t> upper_image;
  static constexpr std::uint8_t kEitherImage = 3;
  std::vector<std::uint32_t> number;  // cell numbers by (cz, cy, cx) row position

  // Sets the grid for a box and minimum cell edge (and the stencil table); cheap if unchanged.
  void resize(const Box& box, double min_size);
  int count() const { return n[0] * n[1] * n[2]; }
  // The number of the cell at (cx, cy, cz) on the curve.
  int index(int cx, int cy, int cz) const { return static_cast<int>(number[(cz * n[1] + cy) * n[0] + cx]); }
  // The cell along axis a of a position within one box length of [0, L) (grains stand up to
  // half the skin outside the box between list builds), periodically.
  int coordinate(double x, int a) const {
    if (x < 0.0)
      x += length[a];
    else if (x >= length[a])
      x -= length[a];
    const int c = static_cast<int>(x * inv_size[a]);
    return c >= n[a] ? n[a] - 1 : (c < 0 ? 0 : c);
  }
  // Counting sort of the grains into cells (stable: equal cells keep their storage order).
  void bin(const Grains& g);
  // After the grains were permuted by `order` (Grains::permute): storage is now grouped by cell,
  // so order becomes the identity and cell_of follows the permutation (what bin() would give).
  void relabel_sorted();

  // Distinct cell offsets along axis a within `reach` cells, wrapped periodically: a box only a
  // few cells wide must not visit the same cell twice.
  std::vector<int> axis_cells(int centre, int reach, int a) const;

 private:
  CellOrder numbered_ = CellOrder::Rows;  // the curve `number` and the stencils were made for
};

}  // namespace imd
