#pragma once
// An ensemble: N seeds of one scene, J at a time with T OpenMP threads each, with progress on
// stderr and the outputs of docs/model.md's "What is measured" written to one directory.
#include <string>
#include <vector>

#include "intrudermd/ensemble/resources.hpp"
#include "intrudermd/protocol/protocol.hpp"
#include "intrudermd/io/scene.hpp"

namespace imd {

struct EnsembleOptions {
  std::string out;     // output directory (must not exist unless force)
  std::string cache;   // preparation cache directory ("" = none)
  std::string init;    // start every seed from this state file
  int threads = 0;     // per seed (0 = choose)
  int jobs = 0;        // seeds at a time (0 = choose)
  bool force = false;  // overwrite an existing output directory
  bool quiet = false;
  // Checkpoints per seed (SeedOutput): simulated-time and wall-time intervals (0: never); a stop
  // request always checkpoints. resume: continue an existing output directory (same scene).
  double checkpoint_every = 0.0;
  double checkpoint_wall = 600.0;
  bool resume = false;
  // More threads x jobs than cores are refused unless asked for (resources.hpp).
  bool oversubscribe = false;
  // Progress lines: seconds between two when stderr is not a terminal (a log, a Slurm task).
  double progress_every = 30.0;
};

struct EnsembleSummary {
  double vs = 0.0, vs_se = 0.0;    // V_s: mean and standard error over seeds (NaN: one seed)
  double T_s = 0.0, T_s_se = 0.0;  // steady grain temperature, likewise
  double a2 = 0.0;
  std::size_t seeds = 0;
  double wall = 0.0;
  double ns_per_particle_step = 0.0;
};

// Chooses threads and jobs for `seeds` runs of `particles` on `cores` cores when not given.
// The line `run` prints: "V_s = ... +- ... (standard error over N seeds), T_s = ..., a2 = ...",
// the errors "n/a" for one seed.
std::string result_line(const EnsembleSummary& r);

// Threads and jobs for `seeds` seeds of `particles` on `cores` cores, where the user gave neither
// (<= 0): as many seeds side by side as there are cores and seeds, the cores left over as threads
// of seeds large enough to keep them busy (grains_per_thread), then fewer seeds at a time where
// memory asks (`seed_bytes` each against `memory_bytes`, 0 when unknown); the thread count never
// depends on the memory. Returns what decided the threads when they were chosen ("" otherwise).
// `elastic`: the seeds have neither friction nor noise, a step of less work a particle.
std::string choose_parallelism(std::size_t particles, std::size_t seeds, int cores, double seed_bytes,
                               double memory_bytes, BarrierWait wait, bool elastic, int& threads, int& jobs);

// The fewest particles a thread of one seed needs to be worth having, for threads that wait at
// the step's barriers as `wait` says, in a step with friction or noise or (`elastic`) neither.
std::size_t grains_per_thread(BarrierWait wait, bool elastic);

// Runs the seeds into opt.out and writes the ensemble outputs. Throws Interrupted (after every
// running seed wrote its checkpoint, the directory marked INTERRUPTED) on a stop request.
EnsembleSummary run_ensemble(const Scene& s, EnsembleOptions opt, const std::string& command_line);

// The ensemble outputs (ensemble.csv, seeds.csv, summary.json, run.json) from the seeds' results,
// in seed order: the same code whether the seeds ran here or were merged from result files.
EnsembleSummary write_ensemble_outputs(const Scene& s, const std::string& dir,
                                       const std::vector<SeedResult>& runs, int threads, int jobs,
                                       double wall, const std::string& command_line);

}  // namespace imd
