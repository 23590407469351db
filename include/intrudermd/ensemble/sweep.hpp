#pragma once
// Sweeps: one scene, some keys varied over lists of values (their Cartesian product), every point
// run as an ensemble into its own directory. Points already complete are skipped, so a stopped
// sweep resumes where it was; the prepared t = 0 states are shared through the cache, so every
// force of a (phi, k, seed) reuses one preparation.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "intrudermd/ensemble/ensemble.hpp"
#include "intrudermd/io/scene.hpp"

namespace imd {

struct SweepPoint {
  std::vector<std::pair<std::string, std::string>> sets;  // key, value (TOML text)
  std::string label;                                      // directory name, e.g. drive.force=10
};

struct Sweep {
  std::string name;
  std::string source;                                      // sweep file
  std::string scene_file;                                  // resolved path of the scene
  std::vector<std::pair<std::string, std::string>> fixed;  // [set] overrides for every point
  std::vector<std::string> overrides;  // "section.key=value" from the command line, after [set]
  std::vector<SweepPoint> points;
};

// Reads a sweep file:
//   name = "fig3"            (optional; default: the file's stem)
//   scene = "paper_phi030_k3.toml"   (found by find_sweep_scene)
//   [set]   "run.duration" = 200.0   (overrides for every point)
//   [vary]  "drive.force" = [1.0, 10.0, 100.0]   (one or more keys; Cartesian product)
// `overrides` (the command line's --set) apply to every point after [set]; a varied key cannot
// be overridden. Every key is checked against the scene's key table when the file is read, so a
// typo fails before any run.
Sweep load_sweep(const std::string& path, const std::vector<std::string>& overrides = {});

// The scene file a sweep names: next to the sweep file, then in scenes/ beside the sweep file's
// directory (the layout of the repository's data/ and of the installed share/intrudermd/), then
// in the installed scenes (<program>/../share/intrudermd/scenes, the path from the installed
// program's directory fixed at configure time). The error lists every place tried.
std::string find_sweep_scene(const std::string& sweep_file, const std::string& scene);

// The scene of one point (scene file, then [set], then the point's values).
Scene point_scene(const Sweep& sw, const SweepPoint& p);

struct SweepOptions {
  std::string out;           // sweep directory (default runs/<name>)
  EnsembleOptions ensemble;  // threads, jobs, cache, checkpoint intervals of the seeds
  // Called with (task index, simulated time reached) as a task runs (progress lines).
  std::function<void(std::size_t, double)> progress;
};

// The sweep's output directory (opt.out, default runs/<name>).
std::string sweep_root(const Sweep& sw, const SweepOptions& opt);

// One task = one seed of one point. Tasks are numbered point-major (all seeds of point 0, then
// point 1, ...) in the order of the sweep file, so a job array index names the same (point, seed)
// on every machine that reads the same file.
struct SweepTask {
  std::size_t index = 0;  // task number, 0-based
  std::size_t point = 0;  // index into Sweep::points
  std::size_t seed = 0;   // seed index within the point's ensemble
};
std::vector<SweepTask> sweep_tasks(const Sweep& sw);

// A short hash of every point's resolved scene: an array script carries it, and a task refuses to
// run when the sweep file has changed under a submitted array (its numbering would have moved).
std::string sweep_fingerprint(const Sweep& sw);

// Done: the seed's result file reads back whole (or the point was merged). Corrupt: a result file
// that does not (torn, truncated, edited): never counted, moved aside and rerun. Failed: the last
// attempt stopped with an error, its reason in seed_NNN.failed. Partial: a checkpoint to resume.
// Every state but Done is pending (--pending, submit.sh).
enum class TaskState { Pending, Partial, Failed, Corrupt, Done };
const char* task_state_name(TaskState s);
TaskState task_state(const Sweep& sw, const SweepOptions& opt, const SweepTask& t);

// "sweep NAME, point LABEL, seed K (task I): ", the prefix of every error a task reports.
std::string task_context(const Sweep& sw, const SweepTask& t);

// Runs task `index` (one seed) into its point's directory, resuming from the seed's checkpoint
// when there is one; a task already done returns at once. The task holds an exclusive lock
// (seed_NNN.lock) while it runs: a second process on the same task fails at once with IoError.
// A failure leaves seed_NNN.failed with its reason and is rethrown, its class kept, with the
// task named. Returns 0, or kExitInterrupted when a
// stop signal made it checkpoint and stop.
int run_sweep_task(const Sweep& sw, const SweepOptions& opt, std::size_t index);

// For every point whose seeds are all done, writes the ensemble outputs (ensemble.csv, seeds.csv,
// summary.json, run.json) from the per-seed result files, then sweep.csv; returns the number of
// complete points. The one code path that turns seeds into ensembles, locally and on Slurm.
std::size_t merge_sweep(const Sweep& sw, const SweepOptions& opt, const std::string& command_line);

// Runs every task not done yet, `opt.ensemble.jobs` at a time, then merges; returns the number of
// points with a seed run now, or throws on the first failure. Stops (after checkpoints) on
// SIGTERM/SIGINT and returns -1 then.
int run_sweep(const Sweep& sw, const SweepOptions& opt, const std::string& command_line);

}  // namespace imd
