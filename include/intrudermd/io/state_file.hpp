#pragma once
// Particle states in extended XYZ: the prepared t = 0 states, final states, the frames of a
// trajectory and --init files share this one format, which ASE and OVITO read as it is.
//
// Columns (docs/design/state_files.md has the reasons):
//   species:S:1  "Ar" for a grain, "I" for the intruder (element symbols: ASE refuses others)
//   pos:R:3      position, wrapped into [0, L)
//   velo:R:3     velocity (OVITO's Velocity)
//   omega:R:3    angular velocity (OVITO's Angular Velocity)
//   id:I:1       permanent identity: grains 0..N-1, the intruder N
//   radius:R:1   half the hard-core diameter (OVITO's Radius)
//   mass:R:1     mass (OVITO's Mass)
//   masses:R:1   the same mass under ASE's name (Atoms.get_masses)
//   momenta:R:3  mass times velocity, where ASE's Atoms.get_velocities() finds the velocity
//   map_shift:I:3  periodic images crossed (OVITO's Periodic Image)
// Numbers are written as the shortest text that reads back to the same double, so a state read
// back is bit-identical to the one written.
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "intrudermd/base/system.hpp"

namespace imd {

inline constexpr const char* kGrainSpecies = "Ar";
inline constexpr const char* kIntruderSpecies = "I";

// Extra header fields (key=value) on the comment line, e.g. Time, seed, the preparation key.
using StateInfo = std::map<std::string, std::string>;

// The shortest decimal text that reads back to exactly x (std::to_chars).
std::string exact_number(double x);

// Writes one frame (count line, comment line, one row a particle) to an open stream; throws
// IoError naming `path` when a write fails.
void write_frame(std::FILE* f, const std::string& path, const System& sys, const StateInfo& info);

// The text of a single-frame state file (what write_state writes).
std::string state_text(const System& sys, const StateInfo& info);

// Writes a single-frame state file atomically: a temporary file renamed into place.
void write_state(const std::string& path, const System& sys, const StateInfo& info);

// One frame as read from a file: the particles in file order, checked for the file's own
// consistency (columns, field counts, numbers, species, ids) but not yet against a scene.
struct StateRow {
  std::uint32_t id = 0;
  bool intruder = false;
  double x[3]{}, v[3]{}, w[3]{};
  std::int64_t image[3]{};
  double radius = 0.0, mass = 0.0, ase_mass = 0.0;  // 0: the column is absent
  std::size_t line = 0;                             // line number in the file, for messages
};
struct StateFrame {
  std::string path;                   // the file (without a frame suffix)
  std::size_t frame = 0, frames = 0;  // which frame of how many complete ones
  double lattice[9]{};
  StateInfo info;  // comment-line fields other than Lattice, Properties and pbc
  std::vector<StateRow> rows;
};

// Reads frame `spec` of a state file. `spec` is FILE, its last frame, or FILE@K, frame K counted
// from 0 (negative K from the end: FILE@-1 is the last); a FILE that exists under the whole name
// is always that file. Columns are found by the Properties header in any order; columns it does
// not know are skipped; a known column of the wrong type or width, a missing required column or
// a row whose field count differs from the header is refused with file, line and column.
StateFrame read_state_frame(const std::string& spec);

// Reads a state into `sys`, which the caller has made from the scene (box, laws, masses and the
// intruder if k > 0): the file must hold exactly `grain_count` grains plus the scene's intruder,
// ids 0..grain_count-1 once each (the intruder grain_count), finite numbers, positions inside
// the box, masses and radii of the scene's particles, the scene's box, no overlapping cores.
// Every refusal is an InputError naming the file (and line and column where there is one).
StateInfo read_state(const std::string& spec, System& sys, std::size_t grain_count);

}  // namespace imd
