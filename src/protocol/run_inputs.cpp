#include "intrudermd/protocol/run_inputs.hpp"

#include <unistd.h>

#include <filesystem>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/state_file.hpp"

namespace fs = std::filesystem;

namespace imd {

System read_initial_state(const Scene& s, const std::string& path) {
  // The reader checks the count, box, ids, species, numbers and bounds against the scene.
  System sys = make_system(s);
  read_state(path, sys, s.grain_count());
  return sys;
}

void check_cache_directory(const std::string& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  fs::path p(dir);
  if (fs::exists(p, ec)) {
    if (!fs::is_directory(p, ec))
      throw InputError(dir + ": --cache must be a directory (this is a file); or --cache none");
    if (::access(p.c_str(), W_OK | X_OK) != 0)
      throw InputError(dir + ": --cache directory is not writable; choose another or --cache none");
    return;
  }
  // Not there yet: the nearest existing ancestor must be a writable directory.
  fs::path up = fs::absolute(p, ec).parent_path();
  while (!up.empty() && !fs::exists(up, ec) && up != up.root_path()) up = up.parent_path();
  if (!fs::is_directory(up, ec))
    throw InputError(dir + ": --cache cannot be created (" + up.string() +
                     " is not a directory); or --cache none");
  if (::access(up.c_str(), W_OK | X_OK) != 0)
    throw InputError(dir + ": --cache cannot be created (" + up.string() +
                     " is not writable); or --cache none");
}

}  // namespace imd
