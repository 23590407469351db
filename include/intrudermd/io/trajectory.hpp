#pragma once
// A seed's trajectory: one multi-frame extended-XYZ file (seed_NNN_traj.xyz), one frame every
// output.snapshot_interval from t = 0, each frame a complete state file (state_file.hpp) that
// ASE, OVITO and MDAnalysis open as a frame and --init FILE@K reads.
#include <cstdint>
#include <cstdio>
#include <string>

#include "intrudermd/io/state_file.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

class Trajectory {
 public:
  Trajectory() = default;
  Trajectory(const Trajectory&) = delete;
  Trajectory& operator=(const Trajectory&) = delete;
  Trajectory(Trajectory&& o) noexcept : f_(o.f_), path_(std::move(o.path_)) { o.f_ = nullptr; }
  ~Trajectory();

  // A new, empty trajectory at `path` (an existing file is replaced).
  static Trajectory create(const std::string& path);

  // Continues the trajectory of a run resumed from its checkpoint at production step `step`:
  // keeps the frames written up to that step, cuts the frames after it (they are redone), and
  // checks that `expected` frames remain; CheckpointError when the file does not fit.
  // Returns in `note` what was cut.
  static Trajectory resume(const std::string& path, std::int64_t step, std::size_t expected,
                           std::string& note);

  // Appends one frame (the header carries Time, step and `info`) and flushes it to the file.
  void write(const System& sys, double time, std::int64_t step, const StateInfo& info);

  // Closes the file; IoError when the last writes fail.
  void close();

  const std::string& path() const { return path_; }

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
};

}  // namespace imd
