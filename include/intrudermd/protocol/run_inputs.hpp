#pragma once
// A run's inputs beyond its scene, read and checked once, before anything is created: the --init
// state file and the prepared-state cache directory. A bad input stops the run with a one-line
// error naming the file while no output exists yet.
#include <string>

#include "intrudermd/io/scene.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

// The state in `path` (FILE or FILE@K) as a system of scene `s`, read once for every seed. Its
// particle count must be the scene's (its grains plus the intruder when k > 0): outputs report the
// scene's N and phi, so a state of another size is refused rather than run under the wrong label.
System read_initial_state(const Scene& s, const std::string& path);

// The cache directory `dir` ("" = no cache) must be a directory the program can write, or one it
// can create; a regular file or an unwritable place is refused (InputError naming --cache).
void check_cache_directory(const std::string& dir);

}  // namespace imd
