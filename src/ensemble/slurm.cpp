#include "intrudermd/ensemble/slurm.hpp"

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/output_file.hpp"

namespace fs = std::filesystem;

namespace imd {

namespace {

// Single-quoted for bash: paths with spaces or $ survive.
std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string absolute(const std::string& p) { return fs::absolute(p).lexically_normal().string(); }

// Whole or not at all (a script cut short by a full disk would still run); checked.
void write_file(const fs::path& p, const std::string& text, bool executable) {
  write_file_atomically(p.string(), text);
  std::error_code ec;
  if (executable)
    fs::permissions(p, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add, ec);
  if (ec) throw IoError(p.string() + ": cannot make it executable (" + ec.message() + ")");
}

}  // namespace

// GCC 12 reports a bogus overlap (-Wrestrict) in std::string's insert when a literal is prepended to
// a temporary string, as here: GCC bug 105329.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
std::string array_ranges(const std::vector<std::size_t>& tasks) {
  std::string out;
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t j = i;
    while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1) ++j;
    out += (out.empty() ? "" : ",") + std::to_string(tasks[i]);
    if (j > i) out += "-" + std::to_string(tasks[j]);
    i = j + 1;
  }
  return out;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

namespace {

// A value as an error message shows it: in quotes, control characters escaped, so that the
// message stays one line whatever was given.
std::string shown(const std::string& v) {
  std::string o = "'";
  for (unsigned char c : v) {
    if (c == '\n')
      o += "\\n";
    else if (c == '\t')
      o += "\\t";
    else if (c < 0x20 || c == 0x7f)
      o += format_text("\\x%02x", c);
    else
      o += static_cast<char>(c);
  }
  return o + "'";
}

}  // namespace

void check_slurm_time(const std::string& flag, const std::string& t) {
  // sbatch --time forms: M, M:S, H:M:S, D-H, D-H:M, D-H:M:S.
  static const std::regex form(R"(^(\d+|\d+:\d{1,2}|\d+:\d{1,2}:\d{1,2}|\d+-\d+(:\d{1,2}){0,2})$)");
  if (!std::regex_match(t, form))
    throw InputError(flag + " " + shown(t) +
                     ": expected a Slurm time limit (minutes, MM:SS, HH:MM:SS or D-HH[:MM[:SS]])");
}

void check_slurm_name(const std::string& flag, const std::string& v) {
  // Partition and account names (a comma-separated list of partitions is allowed).
  static const std::regex form(R"(^[A-Za-z0-9_.+-]+(,[A-Za-z0-9_.+-]+)*$)");
  if (!std::regex_match(v, form) || v.size() > 200)
    throw InputError(flag + " " + shown(v) +
                     ": expected a Slurm name (letters, digits and _ . + -; partitions "
                     "separated by commas), nothing else: it is written into #SBATCH lines");
}

namespace {

// No value with a control character (a newline would end an #SBATCH line or a command).
void check_no_control(const std::string& what, const std::string& v) {
  for (unsigned char c : v)
    if (c < 0x20 || c == 0x7f)
      throw InputError(what + " " + shown(v) +
                       ": contains a control character (newline, tab, ...), which "
                       "cannot go into a job script");
}

// Paths in #SBATCH lines: sbatch reads those itself, without a shell, taking "..." as one word
// and \\ as an escape, and expanding % patterns in file names. The path is written in double
// quotes; a path with a double quote, a backslash or a % is refused.
void check_directive_path(const std::string& what, const std::string& v) {
  check_no_control(what, v);
  if (v.find_first_of("\"\\%") != std::string::npos)
    throw InputError(what + " " + shown(v) +
                     ": Slurm reads this path from an #SBATCH line, where \", \\ and % "
                     "have meanings of their own: use a directory without them");
}

std::string directive_quote(const std::string& path) { return "\"" + path + "\""; }

}  // namespace

namespace {

// Checks every value that reaches a script (a newline or a quote could add a command or a directive).
void check_slurm_inputs(const Sweep& sw, const SweepOptions& opt, const SlurmOptions& so) {
  if (so.binary.empty()) throw InputError("--emit-slurm: the path of the intrudermd binary is unknown");
  if (so.cpus < 1) throw InputError("--cpus must be at least 1");
  check_slurm_time("--time", so.time);
  if (!so.partition.empty()) check_slurm_name("--partition", so.partition);
  if (!so.account.empty()) check_slurm_name("--account", so.account);
  check_no_control("--binary", so.binary);
  check_no_control("the sweep file", sw.source);
  check_no_control("--cache", opt.ensemble.cache);
  check_directive_path("the working directory", absolute(so.workdir.empty() ? "." : so.workdir));
  check_directive_path("--out", absolute(sweep_root(sw, opt)));
}

// A number as the command line reads it back exactly.
std::string number(double x) {
  std::ostringstream o;
  o.precision(17);
  o << x;
  return o.str();
}

// What the three scripts share: the paths, the sweep's command-line arguments and the directives.
struct JobParts {
  std::size_t tasks = 0;
  std::string bin, workdir, logs;
  std::string common;      // the sweep file, --out, --fingerprint and the --set overrides
  std::string task_args;   // common, with the cache and the checkpoint options of a task
  std::string directives;  // the #SBATCH lines of the partition and the account, if given
  std::string throttle;    // "%M" of --max-running, or ""
};

JobParts job_parts(const Sweep& sw, const SweepOptions& opt, const SlurmOptions& so) {
  JobParts j;
  j.tasks = sweep_tasks(sw).size();
  j.bin = quote(absolute(so.binary));
  j.workdir = absolute(so.workdir.empty() ? "." : so.workdir);
  const std::string root = absolute(sweep_root(sw, opt));
  j.logs = root + "/slurm/logs";
  j.common =
      " " + quote(absolute(sw.source)) + " --out " + quote(root) + " --fingerprint " + sweep_fingerprint(sw);
  for (const std::string& o : sw.overrides) j.common += " --set " + quote(o);
  j.task_args = j.common;
  j.task_args +=
      " --cache " + (opt.ensemble.cache.empty() ? std::string("none") : quote(absolute(opt.ensemble.cache)));
  if (so.checkpoint_every >= 0.0) j.task_args += " --checkpoint-every " + number(so.checkpoint_every);
  if (so.checkpoint_wall >= 0.0) j.task_args += " --checkpoint-wall " + number(so.checkpoint_wall);
  j.directives = (so.partition.empty() ? "" : "#SBATCH --partition=" + so.partition + "\n") +
                 (so.account.empty() ? "" : "#SBATCH --account=" + so.account + "\n");
  j.throttle = so.max_running > 0 ? "%" + std::to_string(so.max_running) : "";
  return j;
}

// array.sbatch: one task per (point, seed), requeued after a SIGTERM that left a checkpoint.
std::string array_script(const Sweep& sw, const SlurmOptions& so, const JobParts& j) {
  std::ostringstream a;
  a << "#!/bin/bash\n"
    << "# IntruderMD sweep " << sw.name << ": one array task per (point, seed), " << j.tasks << " tasks.\n"
    << "# Written by `intrudermd sweep --emit-slurm`; submit with submit.sh next to this file (it\n"
    << "# submits only the tasks not done yet, then the merge after them).\n"
    << "#SBATCH --job-name=imd-" << sw.name << "\n"
    << "#SBATCH --array=0-" << (j.tasks ? j.tasks - 1 : 0) << j.throttle << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=" << so.cpus << "\n"
    << "#SBATCH --time=" << so.time << "\n"
    << j.directives << "#SBATCH --requeue\n"
    << "#SBATCH --signal=TERM@" << so.signal_lead << "\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --output=" << directive_quote(j.logs + "/task_%a.log") << "\n"
    << "#SBATCH --chdir=" << directive_quote(j.workdir) << "\n"
    << "\n"
    << "# Slurm sends SIGTERM to the step (--signal above: before the time limit; scancel --signal=TERM;\n"
    << "# preemption), intrudermd writes its checkpoint and exits 75. The batch shell traps TERM so that it\n"
    << "# lives on to requeue the task, which then resumes from the checkpoint.\n"
    << "trap 'echo \"[slurm] task $SLURM_ARRAY_TASK_ID: batch shell got SIGTERM\"' TERM\n"
    << "export OMP_NUM_THREADS=" << so.cpus << "\n"
    << "echo \"[slurm] task $SLURM_ARRAY_TASK_ID (job ${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}, id "
       "$SLURM_JOB_ID)"
       " start $((${SLURM_RESTART_COUNT:-0} + 1)) on $(hostname) at $(date -Is)\"\n"
    << "# Slurm 22.05's srun does not inherit --cpus-per-task from the batch job: say it again.\n"
    << "srun --ntasks=1 --cpus-per-task=" << so.cpus << " " << j.bin << " sweep" << j.task_args
    << " --threads " << so.cpus << " --progress-every " << number(so.progress_every)
    << " --task \"$SLURM_ARRAY_TASK_ID\"\n"
    << "rc=$?\n"
    << "echo \"[slurm] task $SLURM_ARRAY_TASK_ID: intrudermd exited $rc at $(date -Is)\"\n"
    << "if [ \"$rc\" -eq 75 ]; then\n"
    << "  # Requeue this element only: the first element's SLURM_JOB_ID is the whole array's id.\n"
    << "  if scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"; then\n"
    << "    echo \"[slurm] task $SLURM_ARRAY_TASK_ID: checkpointed and requeued\"\n"
    << "    exit 0\n"
    << "  fi\n"
    << "  echo \"[slurm] task $SLURM_ARRAY_TASK_ID: requeue refused; rerun submit.sh to resume it\"\n"
    << "fi\n"
    << "exit \"$rc\"\n";
  return a.str();
}

// merge.sbatch: the merge of every complete point and the sweep's analysis.
std::string merge_script(const Sweep& sw, const SlurmOptions& so, const JobParts& j) {
  std::ostringstream m;
  m << "#!/bin/bash\n"
    << "# IntruderMD sweep " << sw.name << ": merges the per-seed results of every complete point into its\n"
    << "# ensemble outputs and analyses the sweep (analysis.md, analysis.json in the sweep directory).\n"
    << "#SBATCH --job-name=imd-" << sw.name << "-merge\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --time=01:00:00\n"
    << j.directives << "#SBATCH --open-mode=append\n"
    << "#SBATCH --output=" << directive_quote(j.logs + "/merge.log") << "\n"
    << "#SBATCH --chdir=" << directive_quote(j.workdir) << "\n"
    << "\n"
    << "# --threads: what the tasks ran with, for run.json's cost per particle-step per core.\n"
    << "srun --ntasks=1 " << j.bin << " sweep" << j.common << " --threads " << so.cpus << " --merge\n";
  return m.str();
}

// submit.sh: the pending tasks as one array, the merge after them.
std::string submit_script(const Sweep& sw, const JobParts& j) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Submits the tasks of sweep " << sw.name
    << " that are not done yet as one job array, and the merge\n"
    << "# job after it (afterok: only when every task succeeded). Rerun it to resume a partially failed\n"
    << "# sweep: finished seeds are skipped, interrupted ones resume from their checkpoints.\n"
    << "set -euo pipefail\n"
    << "here=$(cd \"$(dirname \"$0\")\" && pwd)\n"
    << "cd " << quote(j.workdir) << "\n"
    << "mkdir -p " << quote(j.logs) << "\n"
    << "# Two runs of one task at once would write the same files: resubmit only when none is left.\n"
    << "queued=$(squeue -h --me -n " << quote("imd-" + sw.name + ",imd-" + sw.name + "-merge")
    << " -o '%i %T' | head -3)\n"
    << "if [ -n \"$queued\" ]; then\n"
    << "  echo \"submit.sh: jobs of sweep " << sw.name
    << " are still queued or running (${queued//$'\\n'/, }); wait for them or scancel them first\" >&2\n"
    << "  exit 1\n"
    << "fi\n"
    << "pending=$(" << j.bin << " sweep" << j.common << " --pending)\n"
    << "dependency=\"\"\n"
    << "if [ -n \"$pending\" ]; then\n"
    << "  array=$(sbatch --parsable --array=\"$pending" << j.throttle << "\" \"$@\" \"$here/array.sbatch\")\n"
    << "  array=${array%%;*}\n"
    << "  dependency=\"--dependency=afterok:$array --kill-on-invalid-dep=yes\"\n"
    << "  echo \"array=$array tasks=$pending\"\n"
    << "fi\n"
    << "# Extra sbatch arguments (submit.sh --account=A ...) go to the array and the merge alike.\n"
    << "merge=$(sbatch --parsable $dependency \"$@\" \"$here/merge.sbatch\")\n"
    << "echo \"merge=${merge%%;*}\"\n";
  return s.str();
}

}  // namespace

SlurmScripts slurm_scripts(const Sweep& sw, const SweepOptions& opt, const SlurmOptions& so) {
  check_slurm_inputs(sw, opt, so);
  const JobParts j = job_parts(sw, opt, so);
  SlurmScripts out;
  out.array = array_script(sw, so, j);
  out.merge = merge_script(sw, so, j);
  out.submit = submit_script(sw, j);
  return out;
}

std::string write_slurm_scripts(const Sweep& sw, const SweepOptions& opt, const SlurmOptions& so) {
  const SlurmScripts s = slurm_scripts(sw, opt, so);
  const fs::path dir = fs::path(sweep_root(sw, opt)) / "slurm";
  fs::create_directories(dir / "logs");
  write_file(dir / "array.sbatch", s.array, true);
  write_file(dir / "merge.sbatch", s.merge, true);
  write_file(dir / "submit.sh", s.submit, true);
  return dir.string();
}

}  // namespace imd
