#pragma once
// Velocity Verlet for positions, velocities and angular velocities. Forces are evaluated after
// the drift, while v and w still hold their half-step values, so the friction sees
// v + F dt/2m and w + tau dt/2I (as LAMMPS's fix nve/sphere does).
#include "intrudermd/neighbour_list.hpp"
#include "intrudermd/system.hpp"

namespace imd {

// v += f dt/2m (and w += tau dt/2I when Rotation) for grains and intruder. Returns the largest
// grain speed squared after the kick (the step guard bounds closing speeds with it).
template <bool Rotation>
double half_kick(System& sys, double dt, int threads);

// x += v dt, wrapped into the box with image counts. Returns the intruder's x-displacement
// (for the work done by the external force).
double drift(System& sys, double dt, int threads);

// The same drift, measuring on the way each grain's displacement since the list's last build
// (minimum image, as NeighbourList::needs_rebuild does): the largest, and the first grain whose
// displacement is not finite. Feed `moved` to NeighbourList::needs_rebuild(sys, moved).
double drift(System& sys, double dt, int threads, const NeighbourList& nl,
             NeighbourList::Displacement& moved);

}  // namespace imd
