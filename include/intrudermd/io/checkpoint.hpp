#pragma once
// Checkpoints: everything a run needs to continue bit-identically, in a versioned, checksummed
// binary file. Numbers are stored as their bytes (no decimal round trip). A file is written to a
// temporary name, fsync'ed and renamed over the old one, which is kept as `<path>.prev`: a
// checkpoint torn by a crash or a full disk is refused on reading and the previous one is used.
#include <cstdint>
#include <string>

#include "intrudermd/base/byte_io.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/base/stop_request.hpp"

namespace imd {

// The header a checkpoint file of `kind` starts with (magic, format version, kind, the payload's
// length and checksum); the payload follows it. For files written whole by other writers (a
// seed's result file) that read_checkpoint reads back.
std::string checkpoint_header(const std::string& kind, const std::string& payload);

// Writes `payload` as a checkpoint of `kind` (e.g. "seed") atomically; the file it replaces
// becomes `<path>.prev`.
void write_checkpoint(const std::string& path, const std::string& kind, const std::string& payload);

// Reads and verifies a checkpoint of `kind`. Throws CheckpointError naming the file and the fault.
ByteReader read_checkpoint(const std::string& path, const std::string& kind);

// The newest usable checkpoint of `path` (itself, else `<path>.prev`); `note` says what was
// refused. Returns false when neither exists; throws CheckpointError when both are unusable.
bool read_latest_checkpoint(const std::string& path, const std::string& kind, ByteReader& out,
                            std::string& note);

// Removes `path`, `<path>.prev` and temporaries of `path` that a killed writer left (after the
// run they belong to has finished; its task lock keeps other writers away).
void remove_checkpoint(const std::string& path);

}  // namespace imd
