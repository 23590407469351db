#pragma once
// Velocity Verlet for positions, velocities and angular velocities. Forces are evaluated after
// the drift, while v and w still hold their half-step values, so the friction sees
// v + F dt/2m and w + tau dt/2I (as LAMMPS's fix nve/sphere does).
#include "intrudermd/forces.hpp"
#include "intrudermd/neighbour_list.hpp"
#include "intrudermd/system.hpp"

namespace imd {

// v += f dt/2m for grains and intruder, the kick of a frictionless step (no torques). Returns
// the largest grain speed squared after the kick (the step guard bounds closing speeds with it).
double half_kick(System& sys, double dt, int threads);

// The half kick of a frictional step, booking on the way friction's exact share of the kinetic
// energy it changes. A kick u -> u + F h/2m changes m u^2/2 by F . (u + F h/4m) h/2; friction's
// part of it is F_f . (u + F h/4m) h/2, plus tau . (w + tau h/4I) h/2 for the spins (torques are
// friction only). The two half kicks that apply one force evaluation thus charge friction exactly
// what it did, whatever happens between them (a noise kick, a sub-step boundary), and the books'
// residual keeps only the conservative forces' integrator error (O(dt^2)). A book of the
// half-step power mu |F_n| |v_ij| would over-count wherever the slip chatters
// (docs/design/exact-energy-books.md).
struct BookedKick {
  double vmax2 = 0.0;          // as half_kick returns
  double friction_work = 0.0;  // work done by friction during this half kick (<= 0 in the mean)
};
BookedKick half_kick_booked(System& sys, const ForceBuffers& buf, double dt, int threads);

// The same kick without the books (a frictional scene run with integration.books = 0): the same
// velocities and spins, bit for bit, and the largest grain speed squared after it.
double half_kick_spins(System& sys, double dt, int threads);

// The intruder's half kick alone (the kicks above include it): its spin too with `spins` or
// `books`. With books (a booked frictional step) it adds friction's power
// F_f . (u + F h/4m) + tau . (w + tau h/4I) to `power`, component by component as
// half_kick_booked does.
void intruder_half_kick(System& sys, const ForceBuffers* books, bool spins, double dt, double& power);

// The closing half kick of one step and the opening one of the next, in one pass over the grains
// (not the intruder: the step guard reads its speed in between). Each grain gets the same two
// additions the two half kicks would give it, so the same bits; the pass saves one stream of the
// particle arrays. vmax2 is the largest grain speed squared between the two (what the closing
// kick returns); the powers are the grains' sums before the factor h/2 (half_kick_booked's
// friction_work = h/2 (grains + intruder)), zero without books. With books the spins are kicked
// too; without, only with `spins`.
struct JoinedKick {
  double vmax2 = 0.0;
  double power_close = 0.0, power_open = 0.0;
};
JoinedKick joined_kicks(System& sys, const ForceBuffers* books, bool spins, double h_close,
                        double h_open, int threads);
// Takes back the grains' opening kick of joined_kicks (to round-off), when the guard finds that
// the next step must be sub-stepped after all.
void unkick_grains(System& sys, bool spins, double h, int threads);
// The grains' opening kick and its taking back, in one pass: each velocity (and spin, with
// `spins`) ends with the bits joined_kicks then unkick_grains give it, (u + e) - e. A step the
// guard sub-steps starts from these velocities whether or not its opening kick was joined to the
// closing one before it, so that the trajectory does not depend on where the loop joins kicks.
void kick_and_take_back_grains(System& sys, bool spins, double h, int threads);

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

}  // namespace imd
