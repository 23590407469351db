#pragma once
// The files of one seed besides its time series (series_recorder.hpp): the trajectory frames,
// the final state (or the state a failing run reached), the velocity field around the intruder
// and the result file. Every file goes through the checked writers (output_file.hpp); the frames
// are appended and flushed one by one, the others written whole and atomically.
#include <cstdint>
#include <optional>
#include <string>

#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/io/seed_result.hpp"
#include "intrudermd/base/system.hpp"
#include "intrudermd/io/trajectory.hpp"

namespace imd {

// seed_NNN_traj.xyz: a frame every `every` production steps from step 0 (output.snapshot_interval
// in steps; 0: no trajectory, and the calls below do nothing).
class SeedTrajectory {
 public:
  SeedTrajectory() = default;
  // A new trajectory at `path` (an existing file is replaced).
  static SeedTrajectory create(const std::string& path, std::int64_t every, std::uint32_t seed);
  // The trajectory of a run resumed at production step `step`: the frames after it are cut
  // (Trajectory::resume); `note` says how many.
  static SeedTrajectory resume(const std::string& path, std::int64_t every, std::uint32_t seed,
                               std::int64_t step, std::string& note);
  // Steps from `step` to the next frame; `otherwise` when there is no trajectory.
  std::int64_t steps_to_frame(std::int64_t step, std::int64_t otherwise) const;
  // Appends the frame of `step` when a frame falls on it.
  void record(const System& sys, double t, std::int64_t step);
  void close();

 private:
  std::optional<Trajectory> file_;
  std::int64_t every_ = 0;
  std::uint32_t seed_ = 0;
};

// seed_NNN_final.xyz: the state at the end of the run, with its time and seed.
void write_final_state(const std::string& path, const System& sys, double t, std::uint32_t seed);

// seed_NNN_failed.xyz: what a failing run reached, for diagnosis. Never throws: a failure to
// write it (the disk that made the run fail may be full) must not hide the first failure.
void write_failed_state(const std::string& path, const System& sys, double t) noexcept;

// seed_NNN_field.csv: the grains within `radius` of the intruder (minimum image), their positions
// relative to it, their velocities relative to the grains' centre of mass (which moves at
// `com_velocity` in the lab frame), and whether each is aligned with +x (within 36 degrees, the
// paper's Fig. 1).
void write_field_file(const std::string& path, const System& sys, double radius, const Vec3& com_velocity);

// The report on a seed's t = 0 state in a checkpoint or result payload (numbers as their bytes).
void save_report(ByteWriter& w, const PreparationReport& r);
void load_report(ByteReader& in, PreparationReport& r);

// The per-seed result file: versioned and checksummed like a checkpoint, numbers bit-exact.
void write_seed_result(const std::string& path, const SeedResult& r);
SeedResult read_seed_result(const std::string& path);

}  // namespace imd
