#pragma once
// Slurm job arrays for a sweep: one array task per (point, seed), each running
// `intrudermd sweep SWEEP --task I` with its own checkpoint and requeueing itself when a signal
// stopped it, and a merge job that runs after the whole array succeeded. Every value written
// into a script is checked first (names, times, paths) and quoted where a shell reads it.
#include <string>

#include "intrudermd/ensemble/sweep.hpp"

namespace imd {

struct SlurmOptions {
  std::string binary;             // absolute path of intrudermd as the compute nodes see it
  std::string workdir;            // directory the jobs start in (the sweep file's paths are relative to it)
  std::string partition;          // "" = the cluster's default
  std::string account;            // "" = the user's default account
  std::string time = "24:00:00";  // wall-time limit per array task (Slurm's [D-]HH:MM:SS)
  int cpus = 1;                   // CPUs per task = OpenMP threads of its seed
  int max_running = 0;            // array throttle (%N); 0 = none
  int signal_lead = 120;          // seconds before the time limit that the task gets SIGTERM
  // Passed to the tasks: checkpoint every this much simulated time / wall time (< 0: intrudermd's
  // defaults, which are off and 600 s).
  double checkpoint_every = -1.0;
  double checkpoint_wall = -1.0;
  // Seconds between two progress lines in a task's log.
  double progress_every = 60.0;
};

// The files a submission needs, written into <sweep out>/slurm/.
struct SlurmScripts {
  std::string array;   // array.sbatch: one task per (point, seed)
  std::string merge;   // merge.sbatch: the merge and the analysis
  std::string submit;  // submit.sh: submits the pending tasks and the merge after them
};

SlurmScripts slurm_scripts(const Sweep& sw, const SweepOptions& opt, const SlurmOptions& so);

// Writes the three scripts into <sweep out>/slurm/ and returns that directory.
std::string write_slurm_scripts(const Sweep& sw, const SweepOptions& opt, const SlurmOptions& so);

// "0-3,7,9-11": the compact --array list of sorted task indices.
std::string array_ranges(const std::vector<std::size_t>& tasks);

// Checks a [D-]HH:MM:SS, MM:SS or minutes wall time; throws InputError naming the flag.
void check_slurm_time(const std::string& flag, const std::string& t);

// Checks a partition or account name (letters, digits, _ . + -; partitions comma-separated):
// every value that reaches a script is checked, so that none can add a command or a directive.
void check_slurm_name(const std::string& flag, const std::string& v);

}  // namespace imd
