#pragma once
// Particle states in extended XYZ (named columns; OVITO and ASE read it): snapshots, the prepared
// t = 0 states, final states and --init files share this one format. Numbers are written with 17
// significant digits, so a state read back is bit-identical to the one written.
#include <map>
#include <string>

#include "intrudermd/system.hpp"

namespace imd {

// Extra header fields (key=value) written on the comment line, e.g. Time, phi, the scene key.
using StateInfo = std::map<std::string, std::string>;

// Writes atomically: a temporary file renamed into place, so a reader never sees half a state.
void write_state(const std::string& path, const System& sys, const StateInfo& info);

// Reads positions, velocities, spins and images into `sys` (box, laws and masses come from the
// scene). Checks the columns, the box and that no pair overlaps its core; errors name the file.
StateInfo read_state(const std::string& path, System& sys);

}  // namespace imd
