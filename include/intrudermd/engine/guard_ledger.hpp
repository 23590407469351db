#pragma once
// The guard's ledger (EnergyBooks::guarded_turnover, docs/design/books.md). The energy a contact
// turns over in a (sub)step h is the work its force does on one particle: the mean of the forces
// at the step's two ends dotted with its displacement, which velocity Verlet makes h v_half (the
// drift's velocity). So each grain's work is split between its two kicks,
//   w = h/2 (f0 . v_half + f1 . v_half),
// the first term left by the opening kick (which makes v_half from f0), the second read by the
// closing kick before it changes v_half (kicks.cpp): no pass of its own and one array beside the
// particle arrays, in their storage order (a neighbour build's re-sort carries it along:
// NeighbourList::build's `along`). The turnover is a largest value, not a sum: any split
// of the grains between threads gives the same bits. The intruder's work is taken from its
// positions and forces (a snapshot of six numbers at its drift).
#include <array>

#include "intrudermd/base/aligned.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

struct GuardLedger {
  Array opening;                     // f0 . v_half of every grain, storage order (opening kick)
  std::array<double, 6> intruder{};  // the intruder's position, then its force, at its drift
  bool sized_for(const Grains& g) const { return opening.size() == g.size(); }
};

// Sizes the ledger for the grains (its values are set by the next opening kick).
void size_ledger(const System& sys, GuardLedger& ledger);
// The intruder's position and force now (before its drift).
void snapshot_intruder(const System& sys, GuardLedger& ledger);
// The energy the fastest contact turned over in the (sub)step just closed: twice the larger of
// the grains' largest |work| (from the closing kick: JoinedKick::work_most) and the intruder's
// |(f0 + f)/2 . min_image(x - x0)| since its snapshot, which is then set to now.
double turnover_of(double grains_most, const System& sys, GuardLedger& ledger);

}  // namespace imd
