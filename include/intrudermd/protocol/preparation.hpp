#pragma once
// The paper's preparation protocol, step by step (docs/model.md, "The protocol of a run").
#include <cstdint>
#include <functional>

#include "intrudermd/base/system.hpp"

namespace imd {

// Random positions for n grains (and the intruder, if present) with no pair closer than
// `min_distance` times its core distance: uniform random points, then an overlap-removal
// relaxation (harmonic repulsion up to that distance, minimised by capped steepest descent).
// Where that distance is beyond reach (phi near random close packing of it), the distance steps
// down towards the core. The result is amorphous. Returns the distance factor reached (every
// pair ends at least core + 0.9 (factor - 1) core apart); throws InputError if even 1.005 fails.
// `stop`, when given, is asked between relaxation sweeps (a large placement takes seconds); when
// it says yes, Interrupted is thrown and the grains are left half placed.
double place_random(System& sys, std::size_t n, std::uint32_t seed, double min_distance = 1.05,
                    const std::function<bool()>& stop = {});

// Every grain gets the same speed in a random direction, total grain momentum exactly zero
// (directions come in opposite pairs, plus a 120-degree triple when n is odd). Intruder at rest.
void assign_equal_speeds(System& sys, double speed, std::uint32_t seed);

// Maxwellian angular velocities at temperature T (component variance T / I), for grains and the
// intruder.
void assign_maxwell_spins(System& sys, double temperature, std::uint32_t seed);

}  // namespace imd
