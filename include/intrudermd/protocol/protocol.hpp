#pragma once
// The paper's protocol for one seed of a scene: the prepared t = 0 state (placed at random,
// equal speeds, elastic evolution from t = -duration to 0), then the production run with
// Maxwellian spins, friction, noise and force switched on.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "intrudermd/io/scene.hpp"
#include "intrudermd/io/seed_result.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

// Seed of run `index` of an ensemble: a Philox hash of (base, index), so runs never share noise.
std::uint32_t derive_seed(std::uint64_t base, std::size_t index);

// The step parameters of a seed's elastic phase (no noise) or of its production run.
StepParams step_params(const Scene& s, std::uint32_t seed, int threads, bool production);

// The report's measurements of a t = 0 state: temperature, a2, the KS distance, bond order, phi.
void fill_report(PreparationReport& r, const System& sys);

// Every parameter the prepared state depends on, canonically printed. Threads are part of it:
// the elastic phase sums forces in a thread-count dependent order.
std::string preparation_key(const Scene& s, std::uint32_t seed, int threads);

// The t = 0 state of (scene, seed): read from `cache_dir` when a state with the same key exists,
// otherwise computed and stored there (cache_dir empty: no cache).
// `progress`, if given, is called with the simulated time (negative during the elastic phase).
System prepare(const Scene& s, std::uint32_t seed, int threads, const std::string& cache_dir,
               PreparationReport& report, const std::function<void(double)>& progress = {});

class ByteReader;
struct SeedCheckpointing;  // run_seed's checkpoints and stops (seed_checkpointing.hpp)

// What the elastic phase of a seed needs besides the scene. run_seed passes its checkpoints (the
// phase then checkpoints when one is due and stops when asked); prepare() passes none.
struct PreparationSetup {
  std::uint32_t seed = 0;
  int threads = 1;
  std::string cache_dir;
  std::function<void(double)> progress;
  SeedCheckpointing* checkpoints = nullptr;
  // A damaged cache entry set aside (to stderr when not given).
  std::function<void(const std::string&)> warn;
};

// The t = 0 state as prepare() makes it, with the setup's checkpoints.
System prepare_seed(const Scene& s, const PreparationSetup& p, PreparationReport& report);

// The elastic phase continued from its checkpoint (`saved`, read past the phase and the
// fingerprint) to t = 0; `restored` is called with the time the checkpoint holds before the phase
// goes on (progress, the note of the resume).
System resume_preparation(const Scene& s, const PreparationSetup& p, ByteReader& saved,
                          PreparationReport& report, const std::function<void(double)>& restored);

struct SeedOutput {
  std::string dir;    // where per-seed files go
  std::string cache;  // preparation cache ("" = none)
  std::string init;   // start from this state file instead of the protocol
  // The --init state, read and checked once before the run (read from `init` when not given).
  std::shared_ptr<const System> init_state;
  int threads = 1;
  // Called with the simulated time reached, from -preparation.duration on (for progress).
  std::function<void(double)> progress;
  // Checkpoints, <dir>/seed_NNN.ckpt: every `checkpoint_every` units of simulated time and every
  // `checkpoint_wall` wall seconds (0: never), in the elastic phase as in the production run, and
  // always when a stop is requested (SIGTERM, SIGINT: the seed then throws Interrupted).
  // Checkpoints only read the state: a run with them is bit-identical to one without.
  double checkpoint_every = 0.0;
  double checkpoint_wall = 0.0;
  // Continue from <dir>/seed_NNN.ckpt when it exists (else start afresh); a seed whose result
  // file <dir>/seed_NNN.result exists is not run again, its result is read back.
  bool resume = false;
  // Tests: stop as on a signal after this many steps of the elastic phase or of the run (-1: no).
  std::int64_t stop_after_prep_steps = -1;
  std::int64_t stop_after_run_steps = -1;
  // One-line notes (a resume: from where, what is redone); none under --quiet.
  std::function<void(const std::string&)> log;
  // One-line warnings (a damaged checkpoint or cache entry set aside): printed even under --quiet;
  // to stderr when not given.
  std::function<void(const std::string&)> warn;
};

// Runs one seed: writes seed_NNN.csv as it goes, snapshots, the final state and the velocity
// field around the intruder, then seed_NNN.result (the returned steady-state averages and series,
// for a later merge; seed_outputs.hpp reads it back); checkpoints as asked (seed_run.hpp).
SeedResult run_seed(const Scene& s, std::size_t index, const SeedOutput& out);

// <dir>/seed_NNN plus `suffix` (".csv", ".result", ".ckpt", ...).
std::string seed_path(const std::string& dir, std::size_t index, const std::string& suffix);

}  // namespace imd
