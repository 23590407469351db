#include "intrudermd/app.hpp"

#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "intrudermd/analysis.hpp"
#include "intrudermd/checkpoint.hpp"
#include "intrudermd/ensemble.hpp"
#include "intrudermd/errors.hpp"
#include "intrudermd/figures.hpp"
#include "intrudermd/scene.hpp"
#include "intrudermd/slurm.hpp"
#include "intrudermd/sweep.hpp"
#include "intrudermd/version.hpp"

namespace imd {

namespace {

constexpr const char* kUsage = R"(usage:
  intrudermd run [SCENE.toml] [options]   run an ensemble of seeds (default: the built-in scene)
  intrudermd scene [SCENE.toml] [--set section.key=value]...
                                          print the resolved scene (every key, defaults filled in)
  intrudermd keys                         print the table of scene keys (Markdown)
  intrudermd sweep SWEEP.toml [--threads T] [--jobs J] [--cache DIR] [--out DIR] [--quiet]
                                          run every seed of every point not done yet (J at a
                                          time), then merge each point into its ensemble outputs
  intrudermd sweep SWEEP.toml --list-tasks | --pending | --task I | --merge  [--out DIR ...]
                                          the task list (one line per point and seed, with its
                                          state), the pending tasks as an --array list, run task
                                          I alone (resuming its checkpoint), merge complete points
  intrudermd sweep SWEEP.toml --emit-slurm [--partition P] [--time T] [--cpus C]
                   [--max-running M] [--binary PATH]
                                          write a Slurm job array (one task per seed, requeued
                                          after SIGTERM), a merge job and submit.sh into
                                          <out>/slurm/
  intrudermd analyze RUN_OR_SWEEP_DIR... [--out FILE] [--phi-j X]
                                          fit V_s(F) (exponents, crossover, mobility), steady-state
                                          start and time-averaged V per run; Markdown on stdout,
                                          JSON in FILE (default analysis.json); X: the fixed phi_J
                                          of the 1/mu_m divergence fit (default 0.48)
  intrudermd figures RUN_OR_SWEEP_DIR... [--out FIGDIR] [--phi-j X] [--no-render]
                                          the paper's figures: a data table (.dat) and a gnuplot
                                          script (.gp) per figure in FIGDIR (default figures),
                                          rendered to PNG when gnuplot is installed
                                          (tools/install_deps.sh figures)
  intrudermd --version

run options:
  --set section.key=value   override a scene key (repeatable), e.g. --set drive.force=50
  --seeds N                 number of seeds (overrides seeds.count)
  --threads T               OpenMP threads per seed (default: chosen from N and the cores)
  --jobs J                  seeds run at a time (default: chosen likewise)
  --out DIR                 output directory (default runs/<scene name>); must not exist
  --force                   replace an existing output directory
  --init FILE               start every seed from this extended-XYZ state (skips preparation)
  --cache DIR|none          prepared t = 0 states (default runs/prepared)
  --quiet                   no progress on stderr
  --resume                  continue the run in --out: finished seeds are kept, the others go on
                            from their checkpoints (same scene and --threads), the rest start
  --checkpoint-every T      checkpoint each seed every T units of simulated time (default: off)
  --checkpoint-wall S       checkpoint each seed every S wall seconds (default 600; 0: off)

On SIGTERM or SIGINT every running seed writes its checkpoint and intrudermd exits with code 75;
rerun the same command with --resume to continue. Checkpoints never change the trajectory.
)";

double to_double(const std::string& flag, const std::string& v, double lo, double hi) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end != '\0' || !(x >= lo && x <= hi))
    throw InputError(flag + " " + v + ": expected a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return x;
}

struct Args {
  std::string command;
  std::string scene_file;
  std::vector<std::string> sets;
  EnsembleOptions opt;
  long seeds = 0;
};

long to_long(const std::string& flag, const std::string& v, long lo, long hi) {
  char* end = nullptr;
  const long x = std::strtol(v.c_str(), &end, 10);
  if (v.empty() || *end != '\0' || x < lo || x > hi)
    throw InputError(flag + " " + v + ": expected an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return x;
}

Args parse(int argc, char** argv) {
  Args a;
  a.opt.cache = "runs/prepared";
  std::vector<std::string> v(argv + 1, argv + argc);
  if (v.empty()) throw InputError(std::string("no command\n") + kUsage);
  a.command = v[0];
  for (std::size_t i = 1; i < v.size(); ++i) {
    const std::string& f = v[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= v.size()) throw InputError(f + " needs a value");
      return v[++i];
    };
    if (f == "--set") a.sets.push_back(value());
    else if (f == "--seeds") a.seeds = to_long(f, value(), 1, 100000);
    else if (f == "--threads") a.opt.threads = static_cast<int>(to_long(f, value(), 1, 4096));
    else if (f == "--jobs") a.opt.jobs = static_cast<int>(to_long(f, value(), 1, 4096));
    else if (f == "--out") a.opt.out = value();
    else if (f == "--init") a.opt.init = value();
    else if (f == "--cache") a.opt.cache = value();
    else if (f == "--force") a.opt.force = true;
    else if (f == "--quiet") a.opt.quiet = true;
    else if (f == "--resume") a.opt.resume = true;
    else if (f == "--checkpoint-every") a.opt.checkpoint_every = to_double(f, value(), 0.0, 1e12);
    else if (f == "--checkpoint-wall") a.opt.checkpoint_wall = to_double(f, value(), 0.0, 1e12);
    else if (!f.empty() && f[0] == '-') throw InputError("unknown option " + f + "\n" + kUsage);
    else if (a.scene_file.empty()) a.scene_file = f;
    else throw InputError("more than one scene file: " + a.scene_file + ", " + f);
  }
  if (a.opt.cache == "none") a.opt.cache.clear();
  return a;
}

// The fixed phi_J of the divergence fit (analyze, figures).
double phi_j(const std::string& x) {
  char* end = nullptr;
  const double v = std::strtod(x.c_str(), &end);
  if (x.empty() || *end != '\0' || !(v > 0.0 && v < 1.0)) throw InputError("--phi-j " + x + ": expected a number in (0, 1)");
  return v;
}

int analyze_command(const std::vector<std::string>& v) {
  analysis::AnalyzeOptions o;
  std::vector<std::string> dirs;
  for (std::size_t i = 1; i < v.size(); ++i) {
    const std::string& f = v[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= v.size()) throw InputError(f + " needs a value");
      return v[++i];
    };
    if (f == "--out") o.out = value();
    else if (f == "--phi-j") o.phi_J = phi_j(value());
    else if (!f.empty() && f[0] == '-') throw InputError("unknown option " + f + "\n" + kUsage);
    else dirs.push_back(f);
  }
  if (dirs.empty()) throw InputError(std::string("analyze: no run directories given\n") + kUsage);
  analysis::analyze(dirs, o, stdout);
  std::fprintf(stderr, "[intrudermd] analysis of %zu runs -> %s\n", analysis::expand_run_dirs(dirs).size(),
               o.out.c_str());
  return 0;
}

int figures_command(const std::vector<std::string>& v) {
  analysis::FiguresOptions o;
  std::vector<std::string> dirs;
  for (std::size_t i = 1; i < v.size(); ++i) {
    const std::string& f = v[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= v.size()) throw InputError(f + " needs a value");
      return v[++i];
    };
    if (f == "--out") o.out = value();
    else if (f == "--no-render") o.render = false;
    else if (f == "--phi-j") o.phi_J = phi_j(value());
    else if (!f.empty() && f[0] == '-') throw InputError("unknown option " + f + "\n" + kUsage);
    else dirs.push_back(f);
  }
  if (dirs.empty()) throw InputError(std::string("figures: no run directories given\n") + kUsage);
  const analysis::FiguresResult r = analysis::make_figures(dirs, o);
  int failed = 0;
  for (const auto& f : r.figures) {
    std::printf("%-28s %s  %s\n", f.name.c_str(),
                r.gnuplot_found ? (f.rendered ? "png " : "FAILED") : "gp  ", f.caption.c_str());
    if (r.gnuplot_found && !f.rendered) {
      ++failed;
      std::fprintf(stderr, "[intrudermd] %s: gnuplot failed:\n%s\n", f.name.c_str(), f.error.c_str());
    }
  }
  if (!o.render)
    std::fprintf(stderr, "[intrudermd] %zu figures: tables and scripts in %s/ (not rendered: --no-render)\n",
                 r.figures.size(), o.out.c_str());
  else if (!r.gnuplot_found)
    std::fprintf(stderr, "[intrudermd] gnuplot (with pngcairo) not found: %zu figures written as tables and "
                 "scripts only, in %s/. Install it with `tools/install_deps.sh figures` (Debian gnuplot-nox), "
                 "then rerun, or run `cd %s && gnuplot *.gp`.\n", r.figures.size(), o.out.c_str(), o.out.c_str());
  else
    std::fprintf(stderr, "[intrudermd] %zu figures in %s/, %d failed\n", r.figures.size(), o.out.c_str(), failed);
  return failed ? 1 : 0;
}

// `sweep` and its modes: run locally (default), one task, the task list, merge, Slurm scripts.
int sweep_command(const std::vector<std::string>& v, const std::string& cmd) {
  enum class Mode { Run, Task, List, Pending, Merge, Slurm } mode = Mode::Run;
  auto set_mode = [&mode](Mode m, const std::string& f) {
    if (mode != Mode::Run && mode != m)
      throw InputError("sweep: " + f + " cannot be combined with another of --task, --list-tasks, --pending, --merge, --emit-slurm");
    mode = m;
  };
  SweepOptions o;
  o.ensemble.cache = "runs/prepared";
  SlurmOptions so;
  std::string file, fingerprint;
  std::size_t task = 0;
  bool slurm_flag = false;
  for (std::size_t i = 1; i < v.size(); ++i) {
    const std::string& f = v[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= v.size()) throw InputError(f + " needs a value");
      return v[++i];
    };
    if (f == "--threads") o.ensemble.threads = static_cast<int>(to_long(f, value(), 1, 4096));
    else if (f == "--jobs") o.ensemble.jobs = static_cast<int>(to_long(f, value(), 1, 4096));
    else if (f == "--cache") o.ensemble.cache = value();
    else if (f == "--out") o.out = value();
    else if (f == "--quiet") o.ensemble.quiet = true;
    else if (f == "--checkpoint-every") o.ensemble.checkpoint_every = so.checkpoint_every = to_double(f, value(), 0.0, 1e12);
    else if (f == "--checkpoint-wall") o.ensemble.checkpoint_wall = so.checkpoint_wall = to_double(f, value(), 0.0, 1e12);
    else if (f == "--task") set_mode(Mode::Task, f), task = static_cast<std::size_t>(to_long(f, value(), 0, 100000000));
    else if (f == "--fingerprint") fingerprint = value();
    else if (f == "--list-tasks") set_mode(Mode::List, f);
    else if (f == "--pending") set_mode(Mode::Pending, f);
    else if (f == "--merge") set_mode(Mode::Merge, f);
    else if (f == "--emit-slurm") set_mode(Mode::Slurm, f);
    else if (f == "--partition") so.partition = value(), slurm_flag = true;
    else if (f == "--time") so.time = value(), slurm_flag = true;
    else if (f == "--cpus") so.cpus = static_cast<int>(to_long(f, value(), 1, 4096)), slurm_flag = true;
    else if (f == "--max-running") so.max_running = static_cast<int>(to_long(f, value(), 1, 100000)), slurm_flag = true;
    else if (f == "--binary") so.binary = value(), slurm_flag = true;
    else if (!f.empty() && f[0] == '-') throw InputError("unknown option " + f + "\n" + kUsage);
    else if (file.empty()) file = f;
    else throw InputError("sweep: more than one sweep file: " + file + ", " + f);
  }
  if (file.empty()) throw InputError(std::string("sweep: no sweep file given\n") + kUsage);
  if (slurm_flag && mode != Mode::Slurm) throw InputError("sweep: --partition, --time, --cpus, --max-running and --binary go with --emit-slurm");
  if (o.ensemble.cache == "none") o.ensemble.cache.clear();
  const Sweep sw = load_sweep(file);
  if (!fingerprint.empty() && fingerprint != sweep_fingerprint(sw))
    throw InputError(file + ": the sweep changed since its Slurm scripts were written (fingerprint " + fingerprint +
                     ", now " + sweep_fingerprint(sw) + "); its task numbers may have moved: emit the scripts again");
  const std::string root = sweep_root(sw, o);
  switch (mode) {
    case Mode::List:
      std::printf("# task point seed label state (sweep %s, %s)\n", sw.name.c_str(), root.c_str());
      for (const SweepTask& t : sweep_tasks(sw))
        std::printf("%zu %zu %zu %s %s\n", t.index, t.point, t.seed, sw.points[t.point].label.c_str(),
                    task_state_name(task_state(sw, o, t)));
      return 0;
    case Mode::Pending: {
      std::vector<std::size_t> pending;
      for (const SweepTask& t : sweep_tasks(sw))
        if (task_state(sw, o, t) != TaskState::Done) pending.push_back(t.index);
      std::printf("%s\n", array_ranges(pending).c_str());
      return 0;
    }
    case Mode::Task:
      install_stop_handlers();
      return run_sweep_task(sw, o, task);
    case Mode::Merge: {
      const std::size_t n = merge_sweep(sw, o, cmd);
      std::printf("sweep %s: %zu of %zu points complete and merged; analysis in %s/analysis.md\n", sw.name.c_str(), n,
                  sw.points.size(), root.c_str());
      return n == sw.points.size() ? 0 : kExitIncomplete;
    }
    case Mode::Slurm: {
      if (so.binary.empty()) so.binary = std::filesystem::read_symlink("/proc/self/exe").string();
      so.workdir = std::filesystem::current_path().string();
      const std::string dir = write_slurm_scripts(sw, o, so);
      std::printf("sweep %s: %zu tasks; Slurm scripts in %s/ (submit with: bash %s/submit.sh)\n", sw.name.c_str(),
                  sweep_tasks(sw).size(), dir.c_str(), dir.c_str());
      return 0;
    }
    case Mode::Run: {
      install_stop_handlers();
      const int ran = run_sweep(sw, o, cmd);
      if (ran < 0) {
        std::fprintf(stderr, "[intrudermd] sweep %s stopped by a signal; checkpoints written, rerun to resume\n", sw.name.c_str());
        return kExitInterrupted;
      }
      std::printf("sweep %s: %zu points, %d run now; outputs in %s/\n", sw.name.c_str(), sw.points.size(), ran,
                  root.c_str());
      return 0;
    }
  }
  return 0;
}

Scene resolve(const Args& a) {
  Scene s = a.scene_file.empty() ? default_scene() : load_scene(a.scene_file);
  for (const auto& set : a.sets) apply_override(s, set);
  if (a.seeds > 0) s.seeds = a.seeds;
  validate(s);
  return s;
}

}  // namespace

int app_main(int argc, char** argv) {
  if (argc > 1 && (std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h")) {
    std::printf("%s", kUsage);
    return 0;
  }
  if (argc > 1 && std::string(argv[1]) == "--version") {
    std::printf("intrudermd %s (g++ %s, %s)\n", git_version(), __VERSION__, INTRUDERMD_CXX_FLAGS);
    return 0;
  }
  if (argc > 1 && std::string(argv[1]) == "analyze")
    return analyze_command(std::vector<std::string>(argv + 1, argv + argc));
  if (argc > 1 && std::string(argv[1]) == "figures")
    return figures_command(std::vector<std::string>(argv + 1, argv + argc));
  if (argc > 1 && std::string(argv[1]) == "sweep") {
    std::string cmd;
    for (int i = 0; i < argc; ++i) cmd += (i ? " " : "") + std::string(argv[i]);
    return sweep_command(std::vector<std::string>(argv + 1, argv + argc), cmd);
  }
  const Args a = parse(argc, argv);
  if (a.command == "keys") {
    std::printf("%s", key_table_markdown().c_str());
    return 0;
  }
  if (a.command == "scene") {
    std::printf("%s", to_toml(resolve(a)).c_str());
    return 0;
  }
  if (a.command == "run") {
    const Scene s = resolve(a);
    if (a.opt.resume && a.opt.force) throw InputError("--resume and --force contradict each other: keep or replace --out?");
    install_stop_handlers();
    EnsembleOptions opt = a.opt;
    if (opt.out.empty()) opt.out = "runs/" + s.name;
    std::string cmd;
    for (int i = 0; i < argc; ++i) cmd += (i ? " " : "") + std::string(argv[i]);
    std::fprintf(stderr, "[intrudermd] scene %s: N = %zu grains, phi = %.4f (%s), k = %g, F = %g, %lld seeds -> %s\n",
                 s.name.c_str(), s.grain_count(), s.actual_phi(),
                 s.phi_given() ? "as given" : "from the grain count", s.k, s.force,
                 static_cast<long long>(s.seeds), opt.out.c_str());
    const EnsembleSummary r = run_ensemble(s, opt, cmd);
    std::printf("V_s = %.5g +- %.2g (standard error over %zu seeds), T_s = %.4g +- %.2g, a2 = %.3g\n",
                r.vs, r.vs_se, r.seeds, r.T_s, r.T_s_se, r.a2);
    std::printf("wall %.1f s, %.3g ns per particle-step per core; outputs in %s/\n", r.wall,
                r.ns_per_particle_step, opt.out.c_str());
    return 0;
  }
  throw InputError("unknown command '" + a.command + "'\n" + kUsage);
}

}  // namespace imd
