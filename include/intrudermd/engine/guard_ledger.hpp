#pragma once
// The guard's ledger (EnergyBooks::guarded_turnover, docs/design/books.md). The energy a contact
// turns over in a step is the work its force does, measured from positions and forces only (the
// same bits whether a run is split into several advance() calls or restored from a checkpoint):
// a snapshot of every particle's position and force at the last look, and at the next look the
// largest |mean force x displacement| of one particle since it.
//
// The snapshot is kept in the grains' storage order, as structure-of-arrays, so that a look is
// one streaming, vectorised pass beside the particle arrays (a snapshot keyed by id is a
// scattered read and write per grain). A neighbour build that re-sorts the storage inside a
// ledger step is followed (hold_order before the build, follow_order after it). The turnover is
// a largest value, not a sum: any split of the grains between threads gives the same bits.
#include <array>
#include <cstdint>
#include <vector>

#include "intrudermd/base/aligned.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

struct KineticSnapshot {
  Array x, y, z, fx, fy, fz;           // the grains at the last look, in storage order
  std::array<double, 6> intruder{};    // its position, then its force
  std::vector<std::uint32_t> held_id;  // the grains' ids when hold_order was called
  std::vector<std::uint32_t> where;    // follow_order's scratch: storage index by id
  Array scratch;                       // follow_order's scratch: one array reordered
  bool sized_for(const Grains& g) const { return x.size() == g.size(); }
};

// Sizes the snapshot for the grains (its values are set by the next look).
void size_snapshot(const System& sys, KineticSnapshot& snap);
// Grains [begin, end) (storage order) and the intruder, at now.
void snapshot_grains(const System& sys, KineticSnapshot& snap, std::size_t begin, std::size_t end);
void snapshot_intruder(const System& sys, KineticSnapshot& snap);
// The whole snapshot at now, on `threads` threads.
void take_snapshot(const System& sys, KineticSnapshot& snap, int threads);

// The largest |mean force x displacement| of grains [begin, end) since snap, snap updated to now
// on the way: per grain sum over c of (f0_c + f_c)/2 * min_image(x_c - x0_c), in c order.
double grains_work_since(const System& sys, KineticSnapshot& snap, std::size_t begin, std::size_t end);
// 2 max(grains' largest, the intruder's), from the threads' grains_work_since in thread order;
// the intruder's part of snap updated to now.
double turnover_of(const std::vector<double>& grains_most, int threads, const System& sys,
                   KineticSnapshot& snap);
// The energy the fastest contact turned over since snap (twice the largest |work| of one
// particle), on `threads` threads; snap then holds now.
double turnover_since(const System& sys, KineticSnapshot& snap, int threads);

// Around a neighbour build that may re-sort the grains' storage: hold_order records their ids,
// follow_order moves the snapshot's entries to where those grains stand after it (nothing when
// the order did not change).
void hold_order(const System& sys, KineticSnapshot& snap);
void follow_order(const System& sys, KineticSnapshot& snap);

}  // namespace imd
