#pragma once
// The paper's protocol for one seed of a scene: the prepared t = 0 state (placed at random,
// equal speeds, elastic evolution from t = -duration to 0), then the production run with
// Maxwellian spins, friction, noise and force switched on.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "intrudermd/engine/books_check.hpp"
#include "intrudermd/io/scene.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

// Seed of run `index` of an ensemble: a Philox hash of (base, index), so runs never share noise.
std::uint32_t derive_seed(std::uint64_t base, std::size_t index);

struct PreparationReport {
  bool from_cache = false;
  std::string key;          // the parameters the cached state is keyed by
  double temperature = 0.0; // translational grain temperature at t = 0
  double a2 = 0.0;          // Sonine coefficient at t = 0
  double ks = 0.0;          // Kolmogorov-Smirnov distance of velocity components from N(0, T)
  double msd = 0.0;         // grains' mean-square displacement over the elastic phase
  bool fluid = true;        // msd above one core diameter squared
  double q6 = 0.0;          // global bond order (neighbours within 1.3 R1): amorphous ~0.02, fcc 0.57
  double solid_fraction = 0.0;
  double phi = 0.0;
  double wall = 0.0;
};

// Every parameter the prepared state depends on, canonically printed. Threads are part of it:
// the elastic phase sums forces in a thread-count dependent order.
std::string preparation_key(const Scene& s, std::uint32_t seed, int threads);

// The t = 0 state of (scene, seed): read from `cache_dir` when a state with the same key exists,
// otherwise computed and stored there (cache_dir empty: no cache).
// `progress`, if given, is called with the simulated time (negative during the elastic phase).
System prepare(const Scene& s, std::uint32_t seed, int threads, const std::string& cache_dir,
               PreparationReport& report, const std::function<void(double)>& progress = {});

struct SeedCheckpointing;  // run_seed's checkpoints, for prepare()'s elastic phase (protocol.cpp)

// One row of a seed's time series.
struct SeriesRow {
  double t;
  double vx, vy, vz;      // intruder velocity in the grains' centre-of-mass frame
  double dy, dz;          // unwrapped transverse displacement of the intruder since t = 0
  double T_trans, T_rot;  // grain temperatures (COM frame)
  double energy;          // total energy
  double residual;        // energy books: E - (E0 + W_F + Q_noise - D)
};

// What run.json says of a seed's field file (seed_NNN_field.csv): when it was taken and the lab
// velocity of the grains' centre of mass that was subtracted from its velocities.
struct FieldRecord {
  bool written = false;
  double t = 0.0, radius = 0.0;
  Vec3 lab_com_velocity{};
};

struct SeedResult {
  std::size_t index = 0;
  std::uint32_t seed = 0;
  PreparationReport prep;
  std::vector<SeriesRow> rows;
  double vs = 0.0;        // time average of V_x over the steady window
  double T_s = 0.0;       // time average of the grain temperature over the steady window
  double a2 = 0.0;        // Sonine a2 averaged over the steady window's rows
  double wall = 0.0;      // seconds for this seed (production only)
  double particle_steps = 0.0;
  std::int64_t builds = 0, dangerous = 0;
  GuardStats guard;
  BooksRecord books;      // the energy books' worst and final residual
  PhaseTimers timers;     // wall seconds per phase of the production steps
  FieldRecord field;      // the field file's time and frame (not written: none, or a result of an older version)
};

struct SeedOutput {
  std::string dir;       // where per-seed files go
  std::string cache;     // preparation cache ("" = none)
  std::string init;      // start from this state file instead of the protocol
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
// for a later merge); checkpoints as asked.
SeedResult run_seed(const Scene& s, std::size_t index, const SeedOutput& out);

// The per-seed result file: versioned and checksummed like a checkpoint, numbers bit-exact.
void write_seed_result(const std::string& path, const SeedResult& r);
SeedResult read_seed_result(const std::string& path);
// <dir>/seed_NNN plus `suffix` (".csv", ".result", ".ckpt", ...).
std::string seed_path(const std::string& dir, std::size_t index, const std::string& suffix);

}  // namespace imd
