#pragma once
// Observables, computed only when asked for (at output steps, never inside the time step).
#include "intrudermd/base/particles.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

struct KineticEnergy {
  double translational = 0.0;  // grains + intruder
  double rotational = 0.0;
  double total() const { return translational + rotational; }
};

KineticEnergy kinetic_energy(const System& sys);

Vec3 total_momentum(const System& sys);
// Orbital (about the origin, from unwrapped positions) plus spin angular momentum.
Vec3 total_angular_momentum(const System& sys);
Vec3 grain_com_velocity(const System& sys);
// Centre of mass of the grains from unwrapped positions (continuous in time).
Vec3 grain_com_position(const System& sys);
// Intruder velocity in the grains' centre-of-mass frame.
Vec3 intruder_relative_velocity(const System& sys);

struct GrainTemperature {
  double translational = 0.0;  // m <|v - v_com|^2> / 3, grains only
  double rotational = 0.0;     // I <|w|^2> / 3
};
GrainTemperature grain_temperature(const System& sys);

// Sonine coefficient a2 = 3 <c^4> / (5 <c^2>^2) - 1 of the grains' COM-frame velocities.
double sonine_a2(const System& sys);

// Smallest core gap r - R1 over all pairs (brute force through cells); for start-up checks.
double min_core_gap(const System& sys);

}  // namespace imd
