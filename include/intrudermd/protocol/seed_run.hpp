#pragma once
// One seed of a scene from its start to its result file (run_seed, protocol.hpp): the t = 0 state
// (prepared, read from --init, or the elastic phase resumed from its checkpoint) and the switch-on
// of friction, noise and force, or the production run resumed from its checkpoint; then the run in
// chunks of steps, each followed by its series row, trajectory frame and cloud sample where one
// falls, a checkpoint when due and the poll for a stop; at the end the final state, the velocity
// field around the intruder, the cloud and the result file.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "intrudermd/protocol/cloud_recorder.hpp"
#include "intrudermd/protocol/protocol.hpp"
#include "intrudermd/protocol/seed_checkpointing.hpp"
#include "intrudermd/io/seed_outputs.hpp"
#include "intrudermd/protocol/series_recorder.hpp"
#include "intrudermd/protocol/structure_recorder.hpp"
#include "intrudermd/engine/simulation.hpp"

namespace imd {

class SeedRun {
 public:
  SeedRun(const Scene& s, std::size_t index, const SeedOutput& out);
  SeedResult run();

 private:
  // The production run's own state beyond the Simulation, stored in its checkpoints as bytes.
  struct RunState {
    std::int64_t done = 0;                           // production steps taken
    double vs_sum = 0.0, T_sum = 0.0, a2_sum = 0.0;  // sums over the steady window's rows
    long n_steady = 0;
    Vec3 com0{}, start{};      // the grains' centre of mass and the intruder at t = 0 (unwrapped)
    double wall_before = 0.0;  // production wall seconds of earlier sessions
  };

  std::optional<SeedResult> finished_result() const;
  void start();
  std::uint32_t open_checkpoint(ByteReader& saved) const;
  PreparationSetup preparation_setup();
  System initial_state();
  System resume_elastic_phase(ByteReader& saved);
  void restore_run(ByteReader& saved);
  void switch_on(System sys);
  void record_time_zero();
  void advance_chunk();
  void record_row();
  void poll();
  void checkpoint();
  [[noreturn]] void stop_with_checkpoint();
  SeedResult finish();

  void started_at(double t) const;
  void note(const std::string& line) const;
  void warn(const std::string& line) const;
  std::string path(const std::string& suffix) const { return seed_path(out_.dir, index_, suffix); }

  const Scene& scene_;
  const std::size_t index_;
  const SeedOutput& out_;
  const bool booked_;             // the energy books are kept and checked
  const std::int64_t per_row_;    // steps between series rows
  const std::int64_t total_;      // production steps
  const std::int64_t per_frame_;  // steps between trajectory frames (0: none)
  SeedResult result_;
  SeedCheckpointing ck_;
  std::optional<Simulation> sim_;
  RunState state_;
  std::optional<SeriesRecorder> series_;
  std::optional<StructureRecorder> structure_;  // only when the scene's [structure] asks for it
  std::optional<SeedTrajectory> trajectory_;
  std::optional<CloudRecorder> cloud_;  // only when the scene samples the cloud (cloud.interval > 0)
  bool resumed_run_ = false;            // continues a production checkpoint (t = 0 is behind it)
  std::chrono::steady_clock::time_point wall_start_;  // this session's production run
};

}  // namespace imd
