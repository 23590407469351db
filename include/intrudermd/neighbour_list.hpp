#pragma once
// Verlet lists built from link cells. A half list for grain-grain pairs (each pair once, j > i
// in storage order: Newton's third law in the force loop) and a separate list of the grains
// near the intruder, found through a stencil of its own so that the intruder's large range never
// inflates the grain cells. Rebuilt when the largest displacement since the last build could let
// an unlisted pair come within range.
#include <cstdint>
#include <vector>

#include "intrudermd/aligned.hpp"
#include "intrudermd/cell_grid.hpp"
#include "intrudermd/system.hpp"

namespace imd {

struct NeighbourList {
  double skin = 0.3;
  int sort_every = 1;  // re-sort grain storage by cell every this many builds (0 = never)

  std::vector<std::uint32_t> offset;      // neighbours of i: list[offset[i] .. offset[i+1])
  std::vector<std::uint32_t> list;
  std::vector<std::uint32_t> intruder;    // grains within the intruder's range + skin
  CellGrid cells;

  // Positions at the last build, for the displacement criterion.
  Array x0, y0, z0;
  Vec3 intruder_x0{};

  std::int64_t builds = 0;
  std::int64_t dangerous = 0;  // builds after a particle moved further than the whole skin
  std::int64_t sorts = 0;

  // Builds the lists; re-sorts the grain storage by cell when due, so indices may change.
  void build(System& sys, int threads);

  // True when some pair could have come within range since the last build. Also reports the
  // largest grain displacement, and throws SimulationError if a position is not finite.
  bool needs_rebuild(const System& sys, int threads) const;

  std::size_t pair_count() const { return list.size(); }
};

}  // namespace imd
