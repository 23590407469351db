#pragma once
// The prepared-state cache: one extended-XYZ file per preparation key (prep-<hash>.xyz), its header
// carrying the key and a checksum of the whole file, so that an entry edited by hand, truncated or
// torn is recognised on reading (and then recomputed) instead of silently changing a result.
#include <string>

#include "intrudermd/io/state_file.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

// The entry of `key` in `cache_dir` ("" when there is no cache).
std::string cache_entry_path(const std::string& cache_dir, const std::string& key);

// Writes `sys` with `info` (which holds prep_key) and the checksum, atomically.
void write_cache_entry(const std::string& path, const System& sys, StateInfo info);

// Reads the entry into `sys` and `info` when it is intact and holds `key`. Returns false, with the
// reason in `why`, when it is not (no checksum, checksum mismatch, unreadable, another key).
bool read_cache_entry(const std::string& path, const std::string& key, std::size_t grain_count, System& sys,
                      StateInfo& info, std::string& why);

}  // namespace imd
