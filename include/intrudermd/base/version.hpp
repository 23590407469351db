#pragma once

namespace imd {
// `git describe --always --dirty` of the source tree at the last build (not at configure time:
// the run records must name the code that ran).
const char* git_version();
}  // namespace imd
