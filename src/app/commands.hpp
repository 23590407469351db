#pragma once
// The program's commands, one function each, called by the command-line parser (command_line.cpp)
// with the options it read. The parser checks syntax and ranges; these functions do the work and
// the cross-option checks that need the scene or the sweep.
#include <string>
#include <vector>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/ensemble/ensemble.hpp"
#include "intrudermd/analysis/figures.hpp"
#include "intrudermd/ensemble/slurm.hpp"
#include "intrudermd/ensemble/sweep.hpp"

namespace imd {

// What `run` and `scene` read: a scene, its overrides, and how to run it.
struct RunArgs {
  std::string scene_file;         // "" = the built-in scene
  std::vector<std::string> sets;  // "section.key=value", in order
  long seeds = 0;                 // 0 = the scene's seeds.count
  EnsembleOptions opt;
};

enum class SweepMode { Run, Task, List, Pending, Merge, Slurm };

struct SweepArgs {
  std::string file;
  std::vector<std::string> sets;  // applied to every point, after the sweep's [set]
  long seeds = 0;                 // 0 = the scene's seeds.count
  SweepMode mode = SweepMode::Run;
  std::size_t task = 0;     // with SweepMode::Task
  std::string fingerprint;  // "" = not checked
  SweepOptions opt;
  SlurmOptions slurm;
};

struct AnalyzeArgs {
  std::vector<std::string> dirs;
  analysis::AnalyzeOptions opt;
};

struct FiguresArgs {
  std::vector<std::string> dirs;
  analysis::FiguresOptions opt;
};

// Each returns the exit code (errors.hpp); failures are thrown as the error classes.
int run_command(const RunArgs& a, const std::string& command_line);
int scene_command(const RunArgs& a);
int keys_command();
int sweep_command(const SweepArgs& a, const std::string& command_line);
int analyze_command(const AnalyzeArgs& a);
int figures_command(const FiguresArgs& a);

}  // namespace imd
