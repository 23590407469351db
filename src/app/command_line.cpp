// The command line: one CLI11 parser for every command. Each option is declared once, with its
// range, and fills the arguments of the command functions (commands.hpp); --help on any command
// prints its usage, every parse error is one line naming the option and exits kExitInput.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "commands.hpp"
#include "intrudermd/app/app.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/base/version.hpp"

namespace imd {

namespace {

const std::vector<std::string> kCommands = {"run", "scene", "keys", "sweep", "analyze", "figures"};

std::string number_text(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", x);
  return b;
}

// Integer option in [lo, hi]: the message names the value and the range (CLI11 prefixes the option).
CLI::Validator integer_in(long lo, long hi) {
  return CLI::Validator(
      [lo, hi](std::string& v) -> std::string {
        char* end = nullptr;
        const long x = std::strtol(v.c_str(), &end, 10);
        if (v.empty() || *end != '\0' || x < lo || x > hi)
          return v + " is not an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
        return "";
      },
      "");
}

// Real option in [lo, hi], or in (lo, hi) when open.
CLI::Validator number_in(double lo, double hi, bool open = false) {
  return CLI::Validator(
      [lo, hi, open](std::string& v) -> std::string {
        char* end = nullptr;
        const double x = std::strtod(v.c_str(), &end);
        const bool inside = open ? (x > lo && x < hi) : (x >= lo && x <= hi);
        if (v.empty() || *end != '\0' || !std::isfinite(x) || !inside)
          return v + " is not a number in " + std::string(open ? "(" : "[") + number_text(lo) + ", " +
                 number_text(hi) + (open ? ")" : "]");
        return "";
      },
      "");
}

std::string exit_codes_text() {
  return "Exit codes:\n"
         "  " +
         std::to_string(kExitOk) +
         "   done\n"
         "  " +
         std::to_string(kExitInternal) +
         "   internal error (a bug: please report it)\n"
         "  " +
         std::to_string(kExitInput) +
         "   bad input: command line, scene, sweep or state file, or more threads or\n"
         "      memory than the machine has (nothing written)\n"
         "  " +
         std::to_string(kExitIncomplete) +
         "   incomplete: sweep --merge found points not done yet\n"
         "  " +
         std::to_string(kExitSimulation) +
         "   a run went numerically wrong (the message gives the diagnosis)\n"
         "  " +
         std::to_string(kExitIo) +
         "   a file could not be read, written, renamed, removed or locked (a sweep task\n"
         "      another process is running), or figures gnuplot could not render\n"
         "  " +
         std::to_string(kExitInterrupted) +
         "  stopped by SIGTERM or SIGINT after writing checkpoints: rerun to resume\n";
}

std::string version_text() {
  return std::string("intrudermd ") + INTRUDERMD_VERSION + " (git " + git_version() + ", g++ " + __VERSION__ +
         ", " + INTRUDERMD_CXX_FLAGS + ")";
}

std::string joined(int argc, char** argv) {
  std::string cmd;
  for (int i = 0; i < argc; ++i) cmd += (i ? " " : "") + std::string(argv[i]);
  return cmd;
}

// The options `run`, `scene` and `sweep` share, with the same meaning everywhere.
void add_scene_options(CLI::App* c, std::vector<std::string>& sets, long& seeds, const std::string& where) {
  c->add_option("--set", sets, "override a scene key" + where + " (repeatable), e.g. --set drive.force=50")
      ->type_name("SECTION.KEY=VALUE")
      ->allow_extra_args(false);
  c->add_option("--seeds", seeds,
                "number of seeds" + where + ", an integer in [1, 100000] (overrides seeds.count)")
      ->type_name("N")
      ->check(integer_in(1, 100000));
}

void add_parallel_options(CLI::App* c, EnsembleOptions& e) {
  c->add_option("--threads", e.threads,
                "OpenMP threads per seed, in [1, 4096] (default: chosen from N and the cores)")
      ->type_name("T")
      ->check(integer_in(1, 4096));
  c->add_option("--jobs", e.jobs, "seeds run at a time, in [1, 4096] (default: chosen likewise)")
      ->type_name("J")
      ->check(integer_in(1, 4096));
  c->add_option("--cache", e.cache, "prepared t = 0 states, or none (default runs/prepared)")
      ->type_name("DIR|none");
  c->add_flag("--quiet", e.quiet, "on stderr only errors and warnings (no progress, no notes)");
  c->add_flag("--oversubscribe", e.oversubscribe,
              "run more threads (threads x jobs) than this process has cores; refused otherwise (the thread "
              "count is never changed for you)");
  c->add_option(
       "--progress-every", e.progress_every,
       "seconds between progress lines when stderr is a log, not a terminal, in [0, 1e9] (default 30)")
      ->type_name("S")
      ->check(number_in(0.0, 1e9));
}

void add_checkpoint_options(CLI::App* c, double& every, double& wall) {
  c->add_option("--checkpoint-every", every,
                "checkpoint each seed every T units of simulated time, in [0, 1e12] (default 0: off)")
      ->type_name("T")
      ->check(number_in(0.0, 1e12));
  c->add_option("--checkpoint-wall", wall,
                "checkpoint each seed every S wall seconds, in [0, 1e12] (default 600; 0: off)")
      ->type_name("S")
      ->check(number_in(0.0, 1e12));
}

// The subcommand the user named (for the hint after a parse error).
std::string named_command(const CLI::App& app) {
  const auto subs = app.get_subcommands();
  return subs.empty() ? std::string() : subs.front()->get_name() + " ";
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// Arguments no option took: an unknown option (with the nearest known one when it is a likely
// typo) or a surplus positional argument.
void refuse_leftovers(const CLI::App& app, const CLI::App* command) {
  const std::vector<std::string> left = command ? command->remaining() : app.remaining();
  if (left.empty()) return;
  const std::string& arg = left.front();
  const std::string hint =
      " (intrudermd " + (command ? command->get_name() + " " : std::string()) + "--help lists the options)";
  if (arg.size() > 1 && arg[0] == '-') {
    const std::string name = arg.substr(0, arg.find('='));
    std::string nearest;
    std::size_t best = 3;
    for (const CLI::Option* o : (command ? command : &app)->get_options()) {
      for (const std::string& l : o->get_lnames()) {
        const std::size_t d = edit_distance(name, "--" + l);
        if (d < best) best = d, nearest = "--" + l;
      }
    }
    throw InputError("unknown option " + name + (nearest.empty() ? "" : "; did you mean " + nearest + "?") +
                     hint);
  }
  throw InputError("unexpected argument '" + arg + "'" + hint);
}

// The first argument is a command, -h/--help or -V/--version.
void check_first_argument(int argc, char** argv) {
  if (argc < 2)
    throw InputError(
        "no command given; the commands are run, scene, keys, sweep, analyze, figures (see intrudermd "
        "--help)");
  const std::string first = argv[1];
  const std::string first_name = first.substr(0, first.find('='));
  if (first.size() > 1 && first[0] == '-' && first_name != "-h" && first_name != "--help" &&
      first_name != "-V" && first_name != "--version")
    throw InputError("unknown option " + first_name +
                     "; before the command only -h/--help and -V/--version (see intrudermd --help)");
  bool known = first == "-h" || first == "--help" || first == "-V" || first == "--version";
  for (const auto& c : kCommands) known = known || first == c;
  if (!known)
    throw InputError("unknown command '" + first +
                     "'; the commands are run, scene, keys, sweep, analyze, figures (see intrudermd --help)");
}

CLI::App* add_run_command(CLI::App& app, RunArgs& a) {
  a.opt.cache = "runs/prepared";
  CLI::App* run =
      app.add_subcommand("run", "run an ensemble of seeds of a scene (default: the built-in scene)");
  run->add_option("SCENE", a.scene_file, "scene file (TOML); `intrudermd keys` lists its keys")
      ->type_name("FILE");
  add_scene_options(run, a.sets, a.seeds, "");
  add_parallel_options(run, a.opt);
  run->add_option("--out", a.opt.out, "output directory (default runs/<scene name>); must not exist")
      ->type_name("DIR");
  run->add_flag("--force", a.opt.force, "replace an existing output directory");
  run->add_option(
         "--init", a.opt.init,
         "start every seed from this extended-XYZ state (skips preparation): its last frame, or frame K "
         "(from 0; -1 the last) of a trajectory with FILE@K")
      ->type_name("FILE[@K]");
  run->add_flag(
      "--resume", a.opt.resume,
      "continue the run in --out: finished seeds are kept, the others go on from their checkpoints (same "
      "scene and --threads), the rest start");
  add_checkpoint_options(run, a.opt.checkpoint_every, a.opt.checkpoint_wall);
  run->footer(
      "On SIGTERM or SIGINT every running seed writes its checkpoint and intrudermd exits with code " +
      std::to_string(kExitInterrupted) +
      "; rerun the same command with --resume to continue. Checkpoints never change the trajectory.\n\n" +
      exit_codes_text());
  return run;
}

CLI::App* add_scene_command(CLI::App& app, RunArgs& a) {
  CLI::App* scene =
      app.add_subcommand("scene", "print the resolved scene: every key, defaults filled in (TOML)");
  scene->add_option("SCENE", a.scene_file, "scene file (TOML; default: the built-in scene)")
      ->type_name("FILE");
  add_scene_options(scene, a.sets, a.seeds, "");
  scene->footer(exit_codes_text());
  return scene;
}

// The sweep command's arguments with the options that choose its mode, read after parsing.
struct SweepCommandLine {
  SweepArgs args;
  CLI::App* command = nullptr;
  bool flag_list = false, flag_pending = false, flag_merge = false, flag_slurm = false;
  std::vector<std::pair<CLI::Option*, SweepMode>> mode_options;
  std::vector<CLI::Option*> slurm_options;
};

void add_sweep_modes(SweepCommandLine& s) {
  const std::string modes = "Modes (at most one)";
  CLI::App* sweep = s.command;
  SweepArgs& sw = s.args;
  CLI::Option* task =
      sweep
          ->add_option("--task", sw.task, "run task I alone (one seed of one point), resuming its checkpoint")
          ->type_name("I")
          ->check(integer_in(0, 100000000))
          ->group(modes);
  CLI::Option* list = sweep
                          ->add_flag("--list-tasks", s.flag_list,
                                     "print the task list: one line per point and seed, with its state")
                          ->group(modes);
  CLI::Option* pending =
      sweep->add_flag("--pending", s.flag_pending, "print the tasks not done yet as an --array list")
          ->group(modes);
  CLI::Option* merge = sweep
                           ->add_flag("--merge", s.flag_merge,
                                      "merge every complete point into its ensemble outputs; exit " +
                                          std::to_string(kExitIncomplete) + " if some are not done")
                           ->group(modes);
  CLI::Option* slurm = sweep
                           ->add_flag("--emit-slurm", s.flag_slurm,
                                      "write a Slurm job array (one task per seed, requeued after "
                                      "SIGTERM), a merge job and submit.sh into <out>/slurm/")
                           ->group(modes);
  s.mode_options = {{task, SweepMode::Task},
                    {list, SweepMode::List},
                    {pending, SweepMode::Pending},
                    {merge, SweepMode::Merge},
                    {slurm, SweepMode::Slurm}};
}

void add_slurm_options(SweepCommandLine& s) {
  const std::string slurm_group = "Slurm options (with --emit-slurm)";
  CLI::App* sweep = s.command;
  SweepArgs& sw = s.args;
  s.slurm_options = {
      sweep->add_option("--partition", sw.slurm.partition, "partition (default: the cluster's default)")
          ->type_name("P")
          ->group(slurm_group),
      sweep->add_option("--account", sw.slurm.account, "account the jobs are charged to (default: yours)")
          ->type_name("A")
          ->group(slurm_group),
      sweep
          ->add_option("--time", sw.slurm.time,
                       "wall-time limit per task, [D-]HH:MM:SS, MM:SS or minutes (default 24:00:00)")
          ->type_name("T")
          ->group(slurm_group),
      sweep
          ->add_option("--cpus", sw.slurm.cpus,
                       "CPUs per task = OpenMP threads of its seed, in [1, 4096] (default 1)")
          ->type_name("C")
          ->check(integer_in(1, 4096))
          ->group(slurm_group),
      sweep
          ->add_option("--max-running", sw.slurm.max_running,
                       "at most M tasks at a time, in [1, 100000] (default: no limit)")
          ->type_name("M")
          ->check(integer_in(1, 100000))
          ->group(slurm_group),
      sweep
          ->add_option("--binary", sw.slurm.binary,
                       "path of intrudermd on the compute nodes (default: this program)")
          ->type_name("PATH")
          ->group(slurm_group)};
}

void add_sweep_command(CLI::App& app, SweepCommandLine& s) {
  SweepArgs& sw = s.args;
  sw.opt.ensemble.cache = "runs/prepared";
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "run every seed of every point of a sweep not done yet (J at a time), then merge each point into its "
      "ensemble "
      "outputs; or, with one of the modes, list, run or merge its tasks, or write Slurm scripts");
  s.command = sweep;
  sweep
      ->add_option("SWEEP", sw.file,
                   "sweep file (TOML: scene, [set], [vary]); its scene is looked for next to it, "
                   "in ../scenes/ beside it, then in the installed scenes")
      ->type_name("FILE");
  add_scene_options(sweep, sw.sets, sw.seeds, " at every point");
  add_parallel_options(sweep, sw.opt.ensemble);
  sweep->add_option("--out", sw.opt.out, "sweep directory (default runs/<sweep name>)")->type_name("DIR");
  add_checkpoint_options(sweep, sw.opt.ensemble.checkpoint_every, sw.opt.ensemble.checkpoint_wall);
  add_sweep_modes(s);
  add_slurm_options(s);
  // Written into the Slurm scripts by --emit-slurm; not for users.
  sweep->add_option("--fingerprint", sw.fingerprint, "")->group("");
  sweep->footer(exit_codes_text());
}

CLI::App* add_analyze_command(CLI::App& app, AnalyzeArgs& an) {
  CLI::App* analyze = app.add_subcommand(
      "analyze",
      "fit V_s(F) (exponents, crossover, mobility), the steady-state start and the time-averaged V of each "
      "run; Markdown on stdout, JSON in --out");
  analyze->add_option("DIR", an.dirs, "run or sweep directories")->type_name("DIR...");
  analyze->add_option("--out", an.opt.out, "JSON file (default analysis.json)")->type_name("FILE");
  analyze
      ->add_option("--phi-j", an.opt.phi_J,
                   "the fixed phi_J of the 1/mu_m divergence fit, in (0, 1) (default 0.48)")
      ->type_name("X")
      ->check(number_in(0.0, 1.0, true));
  analyze->footer(exit_codes_text());
  return analyze;
}

CLI::App* add_figures_command(CLI::App& app, FiguresArgs& fig, bool& no_render) {
  CLI::App* figures = app.add_subcommand(
      "figures",
      "the paper's figures: a data table (.dat) and a gnuplot script (.gp) per figure, rendered to PNG "
      "when gnuplot is installed (tools/install_deps.sh figures)");
  figures->add_option("DIR", fig.dirs, "run or sweep directories")->type_name("DIR...");
  figures->add_option("--out", fig.opt.out, "figure directory (default figures)")->type_name("FIGDIR");
  figures->add_option("--phi-j", fig.opt.phi_J, "the fixed phi_J of Fig. 4, in (0, 1) (default 0.48)")
      ->type_name("X")
      ->check(number_in(0.0, 1.0, true));
  figures->add_flag("--no-render", no_render, "write the tables and scripts only");
  figures->footer(exit_codes_text());
  return figures;
}

// After parsing: the one mode chosen, the Slurm options only with --emit-slurm, the cache and
// the intervals the Slurm tasks inherit; then runs the command.
int sweep_from_command_line(SweepCommandLine& s, const std::string& command_line) {
  SweepArgs& sw = s.args;
  CLI::App* sweep = s.command;
  if (sw.file.empty()) throw InputError("sweep: no sweep file given (intrudermd sweep --help)");
  for (const auto& [flag, mode] : s.mode_options) {
    if (flag->count() == 0) continue;
    if (sw.mode != SweepMode::Run)
      throw InputError(
          "sweep: " + flag->get_name() +
          " cannot be combined with another of --task, --list-tasks, --pending, --merge, --emit-slurm");
    sw.mode = mode;
  }
  for (const CLI::Option* o : s.slurm_options)
    if (o->count() > 0 && sw.mode != SweepMode::Slurm)
      throw InputError("sweep: " + o->get_name() +
                       " is a Slurm option: --partition, --account, --time, --cpus, "
                       "--max-running and --binary go with --emit-slurm");
  if (sw.opt.ensemble.cache == "none") sw.opt.ensemble.cache.clear();
  // The Slurm tasks get the checkpoint intervals only when given here.
  if (sweep->get_option("--checkpoint-every")->count() > 0)
    sw.slurm.checkpoint_every = sw.opt.ensemble.checkpoint_every;
  if (sweep->get_option("--checkpoint-wall")->count() > 0)
    sw.slurm.checkpoint_wall = sw.opt.ensemble.checkpoint_wall;
  if (sweep->get_option("--progress-every")->count() > 0)
    sw.slurm.progress_every = sw.opt.ensemble.progress_every;
  return sweep_command(sw, command_line);
}

}  // namespace

int app_main(int argc, char** argv) {
  const std::string command_line = joined(argc, argv);
  check_first_argument(argc, argv);

  CLI::App app{
      "IntruderMD: an intruder pulled through a driven, frictional granular fluid (molecular dynamics).",
      "intrudermd"};
  app.set_version_flag("-V,--version", version_text(),
                       "print the version, the git commit and the compiler, and exit");
  app.require_subcommand(1);
  app.footer(exit_codes_text());
  app.get_formatter()->column_width(34);

  RunArgs run_args, scene_args;
  CLI::App* run = add_run_command(app, run_args);
  CLI::App* scene = add_scene_command(app, scene_args);
  CLI::App* keys =
      app.add_subcommand("keys", "print the table of scene keys: default, range, meaning (Markdown)");
  keys->footer(exit_codes_text());
  SweepCommandLine sw;
  add_sweep_command(app, sw);
  AnalyzeArgs an;
  CLI::App* analyze = add_analyze_command(app, an);
  FiguresArgs fig;
  bool no_render = false;
  CLI::App* figures = add_figures_command(app, fig, no_render);

  for (CLI::App* c : {run, scene, keys, sw.command, analyze, figures}) c->allow_extras();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version: printed on stdout
    throw InputError(std::string(e.what()) + " (intrudermd " + named_command(app) +
                     "--help lists the options)");
  }
  const auto chosen = app.get_subcommands();
  refuse_leftovers(app, chosen.empty() ? nullptr : chosen.front());

  if (run->parsed()) {
    if (run_args.opt.cache == "none") run_args.opt.cache.clear();
    return run_command(run_args, command_line);
  }
  if (scene->parsed()) return scene_command(scene_args);
  if (keys->parsed()) return keys_command();
  if (sw.command->parsed()) return sweep_from_command_line(sw, command_line);
  if (analyze->parsed()) {
    if (an.dirs.empty()) throw InputError("analyze: no run directories given (intrudermd analyze --help)");
    return analyze_command(an);
  }
  if (figures->parsed()) {
    if (fig.dirs.empty()) throw InputError("figures: no run directories given (intrudermd figures --help)");
    fig.opt.render = !no_render;
    return figures_command(fig);
  }
  throw InputError("no command given (see intrudermd --help)");
}

}  // namespace imd
