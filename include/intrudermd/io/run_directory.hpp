#pragma once
// Run directories: how the program recognises the ones it made, what `run --force` may replace,
// and the names that may become a directory under runs/. A run never deletes what it did not
// create: --force replaces a directory only when it carries the program's marker (or, written
// before the marker existed, a scene.toml with its run.json), and never one that holds the working
// directory, the scene, the cache or the --init file, nor $HOME or /.
#include <string>
#include <vector>

namespace imd {

// The file every run directory gets when the program creates it.
inline constexpr const char* kRunMarker = ".intrudermd-run";
// The file a process writing a run directory holds its lock on (task_lock.hpp).
inline constexpr const char* kRunLock = ".intrudermd-lock";

// A scene or sweep name that may become runs/<name>: not empty, no '/', no "..", printable
// characters other than quotes and backslashes. Throws InputError naming `where` (file: key).
void check_run_name(const std::string& name, const std::string& where);

// The default output of a scene's run, runs/<name>, after checking the name.
std::string default_run_directory(const std::string& name, const std::string& where);

// Writes the marker into `dir` (checked).
void mark_run_directory(const std::string& dir);

// True when `dir` carries the marker, or a scene.toml and a run.json (a run of an older version).
bool is_run_directory(const std::string& dir);

// Throws InputError unless `run --force` may replace `out`: an existing directory (not a symlink,
// not a regular file) that is a run directory and contains none of `kept` (the scene file, the
// cache, the --init file: paths that may not exist yet), nor the working directory, $HOME or /.
void check_replaceable(const std::string& out, const std::vector<std::string>& kept);

// A directory name next to `out` for building its replacement: <out>.new.<host>.<pid>.
std::string staging_directory(const std::string& out);

// Puts `staged` in the place of `out` (which is removed): the old run is renamed aside, the new one
// renamed into place, then the old one deleted. Each step checked (IoError); on a failed second
// rename the old run is put back.
void replace_directory(const std::string& out, const std::string& staged);

}  // namespace imd
