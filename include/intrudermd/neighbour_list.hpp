#pragma once
// Verlet lists built from link cells. A half list for grain-grain pairs (each pair once, j > i
// in storage order: Newton's third law in the force loop) and a separate list of the grains
// near the intruder, found through a stencil of its own so that the intruder's large range never
// inflates the grain cells. Rebuilt when the largest displacement since the last build could let
// an unlisted pair come within range. On a build that re-sorts the storage each cell's grains are
// one index range, and the half list is read off the cells at or above each grain's own
// (CellGrid::upper); otherwise it goes through the cells' order and the full stencil.
#include <cstdint>
#include <vector>

#include "intrudermd/aligned.hpp"
#include "intrudermd/checkpoint.hpp"
#include "intrudermd/cell_grid.hpp"
#include "intrudermd/parallel.hpp"
#include "intrudermd/system.hpp"

namespace imd {

struct NeighbourList {
  double skin = 0.3;
  int sort_every = 1;  // re-sort grain storage by cell every this many builds (0 = never)

  std::vector<std::uint32_t> offset;      // neighbours of i: list[offset[i] .. offset[i+1])
  std::vector<std::uint32_t> list;
  std::vector<std::uint32_t> owner;       // the row of each entry (i of pair k): lets the force
                                          // loop run over pairs flat, without a loop per row
  std::vector<std::uint32_t> intruder;    // grains within the intruder's range + skin
  // The force loop's split between threads: thread t of import_threads writes only its static
  // chunk of grains. A pair of its rows whose partner j lies in a later thread's chunk is
  // computed by both threads, each for its own grain: here are, for thread t, the pairs
  // (row j in t's chunk, partner i in an earlier chunk), flat in import_owner / import_list
  // [import_offset[t], import_offset[t + 1]), by source thread and then in list order. No
  // per-thread force copies, no clearing of other threads' ranges, no reduction.
  int import_threads = 0;
  std::vector<std::uint32_t> import_offset, import_owner, import_list;
  CellGrid cells{kNeighbourCellOrder};

  // Positions at the last build, for the displacement criterion.
  Array x0, y0, z0;
  Vec3 intruder_x0{};

  std::int64_t builds = 0;
  std::int64_t dangerous = 0;  // builds after a particle moved further than the whole skin
  std::int64_t sorts = 0;

  // Builds the lists; re-sorts the grain storage by cell when due, so indices may change.
  void build(System& sys, int threads);

  // The grains' largest squared displacement since the last build and the first grain (storage
  // index) whose displacement is not finite; drift() measures it on the way (integrator.hpp).
  struct Displacement {
    static constexpr std::size_t none = static_cast<std::size_t>(-1);
    double max2 = 0.0;
    std::size_t first_bad = none;
  };

  // True when some pair could have come within range since the last build. Throws
  // SimulationError if a position is not finite (grain or intruder). The first form measures the
  // displacements itself (a parallel pass); the second takes them from drift(). Either keeps
  // the largest for the next build's count of dangerous builds.
  bool needs_rebuild(const System& sys, int threads) const;
  bool needs_rebuild(const System& sys, const Displacement& d) const;

  std::size_t pair_count() const { return list.size(); }

  // The list as last built, for checkpoints (the cells are rebuilt at the next build).
  void save(ByteWriter& out) const;
  void load(ByteReader& in);

  std::vector<std::vector<std::uint32_t>> scratch;  // per-thread rows during a build
  std::vector<std::vector<std::uint32_t>> import_scratch;  // per-thread imports during a build

  // Sets owner for the given rows from offset (after a build's join, and after a load).
  void fill_owner(Range rows);

 private:
  // Largest squared grain displacement the last rebuild check saw (< 0: none since the build);
  // build() takes it as the displacement of the positions it is given, so a caller that moves
  // grains between a check and a build gets that check's value in the dangerous count.
  mutable double checked_max2_ = -1.0;
};

}  // namespace imd
