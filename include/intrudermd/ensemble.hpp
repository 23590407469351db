#pragma once
// An ensemble: N seeds of one scene, J at a time with T OpenMP threads each, with progress on
// stderr and the outputs of MODEL.md's "What is measured" written to one directory.
#include <string>

#include "intrudermd/scene.hpp"

namespace imd {

struct EnsembleOptions {
  std::string out;        // output directory (must not exist unless force)
  std::string cache;      // preparation cache directory ("" = none)
  std::string init;       // start every seed from this state file
  int threads = 0;        // per seed (0 = choose)
  int jobs = 0;           // seeds at a time (0 = choose)
  bool force = false;     // overwrite an existing output directory
  bool quiet = false;
};

struct EnsembleSummary {
  double vs = 0.0, vs_se = 0.0;    // V_s: mean and standard error over seeds
  double T_s = 0.0, T_s_se = 0.0;  // steady grain temperature
  double a2 = 0.0;
  std::size_t seeds = 0;
  double wall = 0.0;
  double ns_per_particle_step = 0.0;
};

// Chooses threads and jobs for `seeds` runs of `particles` on `cores` cores when not given.
void choose_parallelism(std::size_t particles, std::size_t seeds, int cores, int& threads, int& jobs);

EnsembleSummary run_ensemble(const Scene& s, EnsembleOptions opt, const std::string& command_line);

}  // namespace imd
