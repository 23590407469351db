// The commands behind the command line (command_line.cpp parses it and calls these).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.hpp"
#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/ensemble/ensemble.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/analysis/figures.hpp"
#include "intrudermd/io/run_directory.hpp"
#include "intrudermd/io/scene.hpp"
#include "intrudermd/ensemble/slurm.hpp"
#include "intrudermd/ensemble/sweep.hpp"

namespace imd {

namespace {

Scene resolve(const RunArgs& a) {
  Scene s = a.scene_file.empty() ? default_scene() : load_scene(a.scene_file);
  for (const auto& set : a.sets) apply_override(s, set);
  if (a.seeds > 0) s.seeds = a.seeds;
  validate(s);
  return s;
}

}  // namespace

int keys_command() {
  std::printf("%s", key_table_markdown().c_str());
  return 0;
}

int scene_command(const RunArgs& a) {
  std::printf("%s", to_toml(resolve(a)).c_str());
  return 0;
}

int run_command(const RunArgs& a, const std::string& cmd) {
  const Scene s = resolve(a);
  if (a.opt.resume && a.opt.force)
    throw InputError("--resume and --force contradict each other: keep or replace --out?");
  install_stop_handlers();
  EnsembleOptions opt = a.opt;
  if (opt.out.empty())
    opt.out = default_run_directory(s.name, (s.source.empty() ? "scene" : s.source) + ": name");
  if (!opt.quiet)
    std::fprintf(
        stderr, "[intrudermd] scene %s: N = %zu grains, phi = %.4f (%s), k = %g, F = %g, %lld seeds -> %s\n",
        s.name.c_str(), s.grain_count(), s.actual_phi(), s.phi_given() ? "as given" : "from the grain count",
        s.k, s.force, static_cast<long long>(s.seeds), opt.out.c_str());
  const EnsembleSummary r = run_ensemble(s, opt, cmd);
  std::printf("%s\n", result_line(r).c_str());
  std::printf("wall %.1f s, %.3g ns per particle-step per core; outputs in %s/\n", r.wall,
              r.ns_per_particle_step, opt.out.c_str());
  return 0;
}

int analyze_command(const AnalyzeArgs& a) {
  analysis::analyze(a.dirs, a.opt, stdout);
  std::fprintf(stderr, "[intrudermd] analysis of %zu runs -> %s\n", analysis::expand_run_dirs(a.dirs).size(),
               a.opt.out.c_str());
  return 0;
}

int figures_command(const FiguresArgs& a) {
  const analysis::FiguresOptions& o = a.opt;
  const analysis::FiguresResult r = analysis::make_figures(a.dirs, o);
  int failed = 0;
  for (const auto& f : r.figures) {
    std::printf("%-28s %s  %s\n", f.name.c_str(),
                r.gnuplot_found ? (f.rendered ? "png svg" : "FAILED ") : "gp     ", f.caption.c_str());
    if (r.gnuplot_found && !f.rendered) {
      ++failed;
      std::fprintf(stderr, "[intrudermd] %s: gnuplot failed:\n%s\n", f.name.c_str(), f.error.c_str());
    }
    if (!f.warnings.empty())
      std::fprintf(stderr, "[intrudermd] %s: gnuplot warned:\n%s\n", f.name.c_str(), f.warnings.c_str());
  }
  if (!o.render)
    std::fprintf(stderr, "[intrudermd] %zu figures: tables and scripts in %s/ (not rendered: --no-render)\n",
                 r.figures.size(), o.out.c_str());
  else if (!r.gnuplot_found)
    std::fprintf(
        stderr,
        "[intrudermd] gnuplot (with pngcairo and svg) not found: %zu figures written as tables and "
        "scripts only, in %s/. Install it with `tools/install_deps.sh figures` (Debian gnuplot-nox), "
        "then rerun, or run `cd %s && gnuplot *.gp`.\n",
        r.figures.size(), o.out.c_str(), o.out.c_str());
  else
    std::fprintf(stderr, "[intrudermd] %zu figures in %s/, %d failed\n", r.figures.size(), o.out.c_str(),
                 failed);
  if (failed)
    throw IoError(
        std::to_string(failed) + " of " + std::to_string(r.figures.size()) +
        " figures could not be rendered by gnuplot (its messages above); their tables and scripts are in " +
        a.opt.out + "/");
  return 0;
}

namespace {

// sweep --list-tasks: every task with its point, seed and state.
int list_sweep_tasks(const Sweep& sw, const SweepOptions& o, const std::string& root) {
  std::printf("# task point seed label state (sweep %s, %s)\n", sw.name.c_str(), root.c_str());
  for (const SweepTask& t : sweep_tasks(sw))
    std::printf("%zu %zu %zu %s %s\n", t.index, t.point, t.seed, sw.points[t.point].label.c_str(),
                task_state_name(task_state(sw, o, t)));
  return 0;
}

// sweep --pending: the tasks not done, as array ranges (what submit.sh resubmits).
int print_pending_tasks(const Sweep& sw, const SweepOptions& o) {
  std::vector<std::size_t> pending;
  for (const SweepTask& t : sweep_tasks(sw))
    if (task_state(sw, o, t) != TaskState::Done) pending.push_back(t.index);
  std::printf("%s\n", array_ranges(pending).c_str());
  return 0;
}

// sweep --merge: exit 3 (incomplete) while points are still missing seeds.
int merge_sweep_points(const Sweep& sw, const SweepOptions& o, const std::string& root,
                       const std::string& cmd) {
  const std::size_t n = merge_sweep(sw, o, cmd);
  std::printf("sweep %s: %zu of %zu points complete and merged; analysis in %s/analysis.md\n",
              sw.name.c_str(), n, sw.points.size(), root.c_str());
  return n == sw.points.size() ? 0 : kExitIncomplete;
}

// sweep --emit-slurm: the array scripts; the tasks run this program (or --binary) in the working
// directory.
int emit_slurm_scripts(const Sweep& sw, const SweepOptions& o, SlurmOptions so) {
  if (so.binary.empty()) so.binary = std::filesystem::read_symlink("/proc/self/exe").string();
  so.workdir = std::filesystem::current_path().string();
  const std::string dir = write_slurm_scripts(sw, o, so);
  std::printf("sweep %s: %zu tasks; Slurm scripts in %s/ (submit with: bash %s/submit.sh)\n", sw.name.c_str(),
              sweep_tasks(sw).size(), dir.c_str(), dir.c_str());
  return 0;
}

// sweep (the default): every task here, the points merged as they complete.
int run_sweep_here(const Sweep& sw, const SweepOptions& o, const std::string& root, const std::string& cmd) {
  install_stop_handlers();
  const int ran = run_sweep(sw, o, cmd);
  if (ran < 0) {
    std::fprintf(stderr, "[intrudermd] sweep %s stopped by a signal; checkpoints written, rerun to resume\n",
                 sw.name.c_str());
    return kExitInterrupted;
  }
  std::printf("sweep %s: %zu points, %d run now; outputs in %s/\n", sw.name.c_str(), sw.points.size(), ran,
              root.c_str());
  return 0;
}

}  // namespace

// `sweep` and its modes: run locally (default), one task, the task list, merge, Slurm scripts.
int sweep_command(const SweepArgs& a, const std::string& cmd) {
  std::vector<std::string> sets = a.sets;
  if (a.seeds > 0) sets.push_back("seeds.count=" + std::to_string(a.seeds));
  const Sweep sw = load_sweep(a.file, sets);
  const SweepOptions& o = a.opt;
  if (!a.fingerprint.empty() && a.fingerprint != sweep_fingerprint(sw))
    throw InputError(a.file + ": the sweep changed since its Slurm scripts were written (fingerprint " +
                     a.fingerprint + ", now " + sweep_fingerprint(sw) +
                     "); its task numbers may have moved: emit the scripts again");
  const std::string root = sweep_root(sw, o);
  switch (a.mode) {
    case SweepMode::List:
      return list_sweep_tasks(sw, o, root);
    case SweepMode::Pending:
      return print_pending_tasks(sw, o);
    case SweepMode::Task:
      install_stop_handlers();
      return run_sweep_task(sw, o, a.task);
    case SweepMode::Merge:
      return merge_sweep_points(sw, o, root, cmd);
    case SweepMode::Slurm:
      return emit_slurm_scripts(sw, o, a.slurm);
    case SweepMode::Run:
      return run_sweep_here(sw, o, root, cmd);
  }
  return 0;
}

}  // namespace imd
