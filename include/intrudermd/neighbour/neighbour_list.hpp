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

#include "intrudermd/base/aligned.hpp"
#include "intrudermd/base/byte_io.hpp"
#include "intrudermd/neighbour/cell_grid.hpp"
#include "intrudermd/base/parallel.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

struct NeighbourList {
  double skin = 0.3;
  int sort_every = 1;  // re-sort grain storage by cell every this many builds (0 = never)

  // Each grain's partners come in two rows. Grains are wrapped into the box only at a build
  // (drift() leaves them where they move), so until the next build a pair's raw separation
  // x_i - x_j stays what it was at the build, up to the moves. The plain row holds the partners
  // whose raw separation is the minimum image, and the force loop takes it as it is; the
  // crossing row holds the partners across a periodic face (a few per cent of the pairs), which
  // need the minimum image. The list is all plain rows, then all crossing rows:
  //   plain:    list[offset[i] .. offset[i+1]),              offset[0] = 0
  //   crossing: list[cross_offset[i] .. cross_offset[i+1]),  cross_offset[0] = offset[n],
  //                                                          cross_offset[n] = list.size()
  // for_each_partner() walks both.
  std::vector<std::uint32_t> offset;
  std::vector<std::uint32_t> cross_offset;
  std::vector<std::uint32_t> list;
  std::vector<std::uint32_t> owner;     // the row of each entry (i of pair k): lets the force
                                        // loop run over pairs flat, without a loop per row
  std::vector<std::uint32_t> intruder;  // grains within the intruder's range + skin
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

  // Wraps the grains into the box (their image counts follow) and builds the lists; re-sorts
  // the grain storage by cell when due, so indices may change, and `along` (a per-grain array
  // in storage order, Grains::permute) with it.
  void build(System& sys, int threads, Array* along = nullptr);

  // The grains' largest squared displacement since the last build and the first grain (storage
  // index) whose displacement is not finite; drift() measures it on the way (integrator.hpp).
  struct Displacement {
    static constexpr std::size_t none = static_cast<std::size_t>(-1);
    double max2 = 0.0;
    std::size_t first_bad = none;
    double step2 = 0.0;  // drift() only: its largest squared step (v dt)^2, for PrunedList
  };

  // True when some pair could have come within range since the last build. Throws
  // SimulationError if a position is not finite (grain or intruder). The first form measures the
  // displacements itself (a parallel pass); the second takes them from drift(). Either keeps
  // the largest for the next build's count of dangerous builds.
  bool needs_rebuild(const System& sys, int threads) const;
  // The grains' displacements since the last build, measured by a parallel pass (what drift()
  // measures on its way); for these grains only when x0 holds them.
  Displacement displacement(const System& sys, int threads) const;
  bool needs_rebuild(const System& sys, const Displacement& d) const;

  std::size_t pair_count() const { return list.size(); }

  // f(j, k) for each partner j > i of grain i (entry k of the list), plain row then crossing row.
  template <class F>
  void for_each_partner(std::size_t i, F&& f) const {
    for (std::uint32_t k = offset[i]; k < offset[i + 1]; ++k) f(list[k], k);
    for (std::uint32_t k = cross_offset[i]; k < cross_offset[i + 1]; ++k) f(list[k], k);
  }

  // The list as last built, for checkpoints (the cells are rebuilt at the next build).
  void save(ByteWriter& out) const;
  void load(ByteReader& in);

  std::vector<std::vector<std::uint32_t>> scratch;         // per-thread plain rows during a build
  std::vector<std::vector<std::uint32_t>> cross_scratch;   // per-thread crossing rows
  std::vector<std::vector<std::uint32_t>> import_scratch;  // per-thread imports during a build

  // Sets owner for the given grains' rows, plain and crossing (after a build's join, and after a
  // load).
  void fill_owner(Range rows);

 private:
  // Largest squared grain displacement the last rebuild check saw (< 0: none since the build);
  // build() takes it as the displacement of the positions it is given, so a caller that moves
  // grains between a check and a build gets that check's value in the dangerous count.
  mutable double checked_max2_ = -1.0;
};

}  // namespace imd
