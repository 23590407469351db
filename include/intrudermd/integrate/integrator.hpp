#pragma once
// Velocity Verlet for positions, velocities and angular velocities. Forces are evaluated after
// the drift, while v and w still hold their half-step values, so the friction sees
// v + F dt/2m and w + tau dt/2I (as LAMMPS's fix nve/sphere does).
#include <vector>

#include "intrudermd/forces/forces.hpp"
#include "intrudermd/forces/kernel_dispatch.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/base/parallel.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

// The kicks take the step's kernel (kernel_dispatch.hpp): the spins are kicked with friction, and
// friction's work is booked with friction and books; `guarded` plays no part in a kick.

// v += f dt/2m for grains and intruder (w += tau dt/2I with friction), booking on the way
// friction's exact share of the kinetic energy it changes (with friction and books). A kick
// u -> u + F h/2m changes m u^2/2 by F . (u + F h/4m) h/2; friction's part of it is
// F_f . (u + F h/4m) h/2, plus tau . (w + tau h/4I) h/2 for the spins (torques are friction only).
// The two half kicks that apply one force evaluation thus charge friction exactly what it did,
// whatever happens between them (a noise kick, a sub-step boundary), and the books' residual
// keeps only the conservative forces' integrator error (O(dt^2)). A book of the half-step power
// mu |F_n| |v_ij| would over-count wherever the slip chatters (docs/design/exact-energy-books.md).
// Booking changes no velocity or spin bit.
//
// The guard's ledger (guard_ledger.hpp) rides on the kicks, given its array: an opening kick
// (LedgerPart::Open) leaves each grain's f . v_half in it, with v_half the velocity the kick
// leaves; a closing kick (Close) reads it and returns the largest |work| h/2 (f0 . v_half +
// f . v_half) of a grain over the (sub)step it closes, with v_half the velocity it starts from;
// a joined pair of kicks does both (CloseOpen). No velocity bit changes.
enum class LedgerPart { None, Open, Close, CloseOpen };
struct BookedKick {
  double vmax2 = 0.0;          // the largest grain speed squared after the kick (the step guard
                               // bounds closing speeds with it)
  double friction_work = 0.0;  // work done by friction during this half kick (<= 0 in the mean;
                               // 0 unless booked)
  double work_most = 0.0;      // a closing kick's largest |work| of a grain (0 without the ledger)
};
BookedKick half_kick(System& sys, const ForceBuffers& buf, Kernel k, double dt, int threads,
                     LedgerPart part = LedgerPart::None, double* ledger = nullptr);

// The intruder's half kick alone (half_kick includes it). Booked, it adds friction's power
// F_f . (u + F h/4m) + tau . (w + tau h/4I) to `power`, component by component as half_kick does.
void intruder_half_kick(System& sys, const ForceBuffers& buf, Kernel k, double dt, double& power);

// The closing half kick of one step and the opening one of the next, in one pass over the grains
// (not the intruder: the step guard reads its speed in between). Each grain gets the same two
// additions the two half kicks would give it, so the same bits; the pass saves one stream of the
// particle arrays. vmax2 is the largest grain speed squared between the two (what the closing
// kick returns); the powers are the grains' sums before the factor h/2 (half_kick's
// friction_work = h/2 (grains + intruder)), zero unless booked.
struct JoinedKick {
  double vmax2 = 0.0;
  double power_close = 0.0, power_open = 0.0;
  double work_most = 0.0;  // the closing kick's largest |work| of a grain (0 without the ledger)
};
JoinedKick joined_kicks(System& sys, const ForceBuffers& buf, Kernel k, double h_close, double h_open,
                        int threads);
// Takes back the grains' opening kick of joined_kicks (to round-off), when the guard finds that
// the next step must be sub-stepped after all.
void unkick_grains(System& sys, Kernel k, double h, int threads);
// The grains' opening kick and its taking back, in one pass: each velocity (and spin, with
// friction) ends with the bits joined_kicks then unkick_grains give it, (u + e) - e. A step the
// guard sub-steps starts from these velocities whether or not its opening kick was joined to the
// closing one before it, so that the trajectory does not depend on where the loop joins kicks.
void kick_and_take_back_grains(System& sys, Kernel k, double h, int threads);

// x += v dt. The grains are not wrapped here: NeighbourList::build wraps them (and counts their
// images), and until then the list's plain rows take raw separations, so a grain may stand up to
// the skin's half outside the box. The intruder is wrapped. Returns the intruder's
// x-displacement (for the work done by the external force).
double drift(System& sys, double dt, int threads);

// The same drift, measuring on the way each grain's displacement since the list's last build:
// the largest, and the first grain whose displacement is not finite. Feed `moved` to
// NeighbourList::needs_rebuild(sys, moved).
double drift(System& sys, double dt, int threads, const NeighbourList& nl,
             NeighbourList::Displacement& moved);

// One thread's share of the passes above, grains `r` only, for a caller that runs several passes
// in one parallel region (Simulation::close_and_open): the same arithmetic, grain by grain, as the
// whole passes split by static_chunk, so the same bits. The caller combines the threads' results
// in thread order (combined_kicks, combined_moves).
JoinedKick joined_kicks_chunk(Grains& g, const ForceBuffers& buf, Kernel k, double h_close, double h_open,
                              Range r, LedgerPart part = LedgerPart::None, double* ledger = nullptr);
// A half kick of grains `r` (half_kick's grains): its power in power_close, its largest speed.
JoinedKick half_kick_chunk(Grains& g, const ForceBuffers& buf, Kernel k, double h, Range r,
                           LedgerPart part = LedgerPart::None, double* ledger = nullptr);
void unkick_chunk(Grains& g, Kernel k, double h, Range r);
// The measured drift of grains `r` (nl's build positions must be these grains').
NeighbourList::Displacement drift_chunk(Grains& g, double dt, const NeighbourList& nl, Range r);
// The intruder's drift (the whole drifts include it); returns its x-displacement.
double drift_intruder(System& sys, double dt);
// One thread's results of those passes, a cache line of its own (threads write theirs side by
// side); and the first `threads` of them combined in thread order, as the whole passes combine.
struct alignas(64) PassPart {
  JoinedKick kick;
  NeighbourList::Displacement moved;
};
JoinedKick combined_kicks(const std::vector<PassPart>& parts, int threads);
NeighbourList::Displacement combined_moves(const std::vector<PassPart>& parts, int threads);
// The intruder's velocity after intruder_half_kick(dt), without kicking it: the same bits.
Vec3 intruder_velocity_after_half_kick(const Intruder& in, double dt);

}  // namespace imd
