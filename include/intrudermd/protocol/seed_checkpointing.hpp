#pragma once
// Checkpoints of one seed: when they are due (simulated and wall time), stop requests, and the
// file. The payload starts with the phase and the run's fingerprint; the caller adds its state.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "intrudermd/io/checkpoint.hpp"

namespace imd {

struct SeedCheckpointing {
  std::string path;
  std::string fingerprint;  // scene, seed index and threads: a checkpoint of another run is refused
  std::int64_t every_steps = 0;
  double every_wall = 0.0;
  std::int64_t stop_prep = -1, stop_run = -1;
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
  std::int64_t last_step = 0;
  std::size_t index = 0;

  enum Phase : std::uint32_t { Prep = 1, Run = 2 };

  // Steps to advance before the next poll from `step` of `phase`, at most `limit`: about
  // kPollSeconds of wall time at the rate the chunks before ran, so that a stop request waits
  // that long (or one step, when a step takes longer) whatever a step costs. Every step boundary
  // is a checkpoint boundary, so the chunks' lengths do not change the trajectory.
  std::int64_t until_poll(Phase phase, std::int64_t step, std::int64_t limit);
  // A stop is asked for (a signal, or the tests' step count of this phase); notes how long after
  // the signal it was seen.
  bool stop_now(Phase phase, std::int64_t step);
  // A checkpoint is due at `step` (every_steps since the last one, or every_wall seconds).
  bool due(std::int64_t step) const;
  // A payload that starts with the phase and the fingerprint.
  ByteWriter begin(Phase phase) const;
  void write(const ByteWriter& w, std::int64_t step);
  // Throws Interrupted saying at what time the seed stopped, how long after the signal it saw the
  // stop and took to write its checkpoint (what a batch system's grace period must cover), and
  // where the checkpoint is.
  [[noreturn]] void interrupted(double t) const;

  static constexpr double kPollSeconds =
      0.1;  // a stop waits this long; a chunk boundary costs one pass over the grains
  static constexpr std::int64_t kMaxChunk = std::int64_t{1} << 20;
  std::int64_t pace = 1;         // steps per chunk; the first chunk measures the rate
  std::int64_t chunk_steps = 0;  // the chunk being run (0: none yet)
  double noticed_after = -1.0;   // seconds from the stop signal to the poll that saw it (-1: none)
  double write_seconds = 0.0;    // the last checkpoint's write, fsync included
  std::chrono::steady_clock::time_point chunk_start;
};

// The thread count the newest readable checkpoint at `path` (a seed's .ckpt, or its .prev) was
// written with; 0 when there is none or it cannot be read (the seed's own resume then says why).
// The thread count is part of a checkpoint's identity, so a resume that chooses its threads
// takes them from here rather than from the machine or the environment it resumes in.
int checkpoint_threads(const std::string& path);
// The thread count of the first of `paths` whose checkpoint gives one (0: none does): what a run
// or sweep resumes on when --threads is not given.
int first_checkpoint_threads(const std::vector<std::string>& paths);

}  // namespace imd
