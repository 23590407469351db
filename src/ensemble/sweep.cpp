#include "intrudermd/ensemble/sweep.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>

#include <toml++/toml.h>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/json_file.hpp"
#include "intrudermd/io/output_file.hpp"
#include "intrudermd/ensemble/progress.hpp"
#include "intrudermd/protocol/protocol.hpp"
#include "intrudermd/protocol/seed_checkpointing.hpp"
#include "intrudermd/ensemble/resources.hpp"
#include "intrudermd/io/run_directory.hpp"
#include "intrudermd/protocol/run_inputs.hpp"
#include "intrudermd/io/seed_outputs.hpp"
#include "intrudermd/ensemble/task_lock.hpp"

namespace fs = std::filesystem;

namespace imd {

namespace {

// A TOML value as the text `--set` accepts.
std::string value_text(const toml::node& n, const std::string& where) {
  if (auto v = n.value_exact<double>()) {
    std::ostringstream o;
    o.precision(17);
    o << *v;
    std::string t = o.str();
    if (t.find_first_of(".eEn") == std::string::npos) t += ".0";
    return t;
  }
  if (auto v = n.value_exact<std::int64_t>()) return std::to_string(*v);
  if (const toml::array* a = n.as_array()) {
    std::string t = "[";
    for (std::size_t i = 0; i < a->size(); ++i) t += (i ? ", " : "") + value_text(*a->get(i), where);
    return t + "]";
  }
  throw InputError(where + ": values must be numbers or arrays of numbers");
}

// A value's numbers, whatever their spelling (10, 10.0 and 1e1 are one value): for finding
// duplicates in a [vary] list.
std::vector<double> value_numbers(const std::string& v) {
  std::vector<double> x;
  std::string token;
  for (char c : v + ",") {
    if (c == ',' || c == '[' || c == ']' || c == ' ') {
      if (!token.empty()) x.push_back(std::strtod(token.c_str(), nullptr));
      token.clear();
    } else {
      token += c;
    }
  }
  return x;
}

std::string short_value(const std::string& v) {
  std::string s;
  for (char c : v)
    if (c != ' ' && c != '[' && c != ']') s += c == ',' ? 'x' : c;
  return s;
}

}  // namespace

std::string find_sweep_scene(const std::string& sweep_file, const std::string& scene) {
  const fs::path dir = fs::path(sweep_file).parent_path();
  std::vector<fs::path> places = {dir / scene, dir / ".." / "scenes" / scene};
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  // The installed data directory, relative to the installed program: an install moved whole
  // (cmake --install --prefix P, a module tree) keeps finding its scenes.
  if (!ec) places.push_back(exe.parent_path() / INTRUDERMD_DATA_FROM_BIN / "scenes" / scene);
  std::string tried;
  for (const fs::path& p : places) {
    if (fs::is_regular_file(p, ec)) return p.lexically_normal().string();
    tried += (tried.empty() ? "" : ", ") + p.lexically_normal().string();
  }
  throw InputError(sweep_file + ": scene file " + scene + " not found (looked for " + tried + ")");
}

namespace {

using SweepAxis = std::pair<std::string, std::vector<std::string>>;

toml::table parse_sweep_file(const std::string& path) {
  try {
    return toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    std::ostringstream o;
    o << path << ":" << e.source().begin.line << ":" << e.source().begin.column
      << ": malformed TOML: " << e.description();
    throw InputError(o.str());
  }
}

// The values of one [vary] key, each different from the others.
std::vector<std::string> vary_values(const toml::node& value, const std::string& where) {
  const toml::array* a = value.as_array();
  if (!a || a->empty()) throw InputError(where + " must be a non-empty array of values");
  std::vector<std::string> values;
  for (std::size_t i = 0; i < a->size(); ++i) {
    values.push_back(value_text(*a->get(i), where));
    // Two equal values would be two points in one directory, counted twice by the fits.
    for (std::size_t j = 0; j + 1 < values.size(); ++j)
      if (value_numbers(values[j]) == value_numbers(values.back()))
        throw InputError(where + ": the value " + values.back() + " is listed twice (entries " +
                         std::to_string(j + 1) + " and " + std::to_string(i + 1) +
                         "); every value of a [vary] list must differ");
  }
  return values;
}

// Reads the table [set] or [vary] (`key`) into the sweep's fixed keys or its axes.
void read_keys_table(const std::string& key, const toml::node& node, const std::string& path, Sweep& sw,
                     std::vector<SweepAxis>& axes) {
  const toml::table* t = node.as_table();
  if (!t) throw InputError(path + ": [" + key + "] must be a table of \"section.key\" = value");
  for (const auto& [name, value] : *t) {
    const std::string where = path + ": " + key + "." + std::string(name.str());
    if (key == "set")
      sw.fixed.emplace_back(std::string(name.str()), value_text(value, where));
    else
      axes.emplace_back(std::string(name.str()), vary_values(value, where));
  }
}

// Reads the sweep file's top-level keys into `sw` and `axes`.
void read_sweep_keys(const toml::table& root, const std::string& path, Sweep& sw,
                     std::vector<SweepAxis>& axes) {
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (key == "name") {
      auto v = node.value_exact<std::string>();
      if (!v) throw InputError(path + ": name must be a string");
      check_run_name(*v, path + ": name");
      sw.name = *v;
    } else if (key == "scene") {
      auto v = node.value_exact<std::string>();
      if (!v) throw InputError(path + ": scene must be a path string");
      sw.scene_file = find_sweep_scene(path, *v);
    } else if (key == "set" || key == "vary") {
      read_keys_table(key, node, path, sw, axes);
    } else {
      throw InputError(path + ": unknown key '" + key + "'; a sweep has name, scene, [set] and [vary]");
    }
  }
}

void check_sweep_name(const Sweep& sw, const std::string& path) {
  // The name becomes a directory, a Slurm job name and text in the emitted scripts.
  static const std::regex safe_name(R"(^[A-Za-z0-9][A-Za-z0-9_.+=-]*$)");
  if (!std::regex_match(sw.name, safe_name) || sw.name.size() > 200)
    throw InputError(path + ": name \"" + sw.name +
                     "\" must be 1 to 200 letters, digits and _ . + = - (no spaces, "
                     "slashes or other characters), starting with a letter or digit");
}

// Each --set must name a key the sweep does not vary and apply to its scene.
void check_overrides(const std::vector<std::string>& overrides, const std::vector<SweepAxis>& axes,
                     const std::string& scene_file, const std::string& path) {
  for (const std::string& o : overrides) {
    const std::string key = o.substr(0, o.find('='));
    for (const auto& axis : axes)
      if (axis.first == key)
        throw InputError("--set " + o + ": " + path + " varies " + key +
                         " ([vary]); a varied key cannot be set for every point");
    Scene s = load_scene(scene_file);
    try {
      apply_override(s, o);
    } catch (const InputError& e) { throw InputError("--set " + o + ": " + e.what()); }
  }
}

// The Cartesian product of the axes, first axis slowest.
std::vector<SweepPoint> sweep_points(const std::vector<SweepAxis>& axes) {
  std::vector<SweepPoint> points(1);
  for (const auto& [key, values] : axes) {
    std::vector<SweepPoint> next;
    for (const SweepPoint& p : points)
      for (const auto& v : values) {
        SweepPoint q = p;
        q.sets.emplace_back(key, v);
        q.label += (q.label.empty() ? "" : "_") + key + "=" + short_value(v);
        next.push_back(q);
      }
    points.swap(next);
  }
  return points;
}

}  // namespace

Sweep load_sweep(const std::string& path, const std::vector<std::string>& overrides) {
  Sweep sw;
  sw.source = path;
  const toml::table root = parse_sweep_file(path);
  sw.name = fs::path(path).stem().string();
  std::vector<SweepAxis> axes;
  read_sweep_keys(root, path, sw, axes);
  check_sweep_name(sw, path);
  if (sw.scene_file.empty()) throw InputError(path + ": scene is missing");
  if (axes.empty()) throw InputError(path + ": [vary] is missing or empty");
  check_overrides(overrides, axes, sw.scene_file, path);
  sw.overrides = overrides;
  sw.points = sweep_points(axes);
  // Check every key and value now: a typo must not surface hours into a sweep.
  for (const SweepPoint& p : sw.points) {
    try {
      point_scene(sw, p);
    } catch (const InputError& e) { throw InputError(path + ": point " + p.label + ": " + e.what()); }
  }
  return sw;
}

Scene point_scene(const Sweep& sw, const SweepPoint& p) {
  Scene s = load_scene(sw.scene_file);
  for (const auto& [k, v] : sw.fixed) apply_override(s, k + "=" + v);
  for (const std::string& o : sw.overrides) apply_override(s, o);
  for (const auto& [k, v] : p.sets) apply_override(s, k + "=" + v);
  s.name = sw.name + "/" + p.label;
  validate(s);
  return s;
}

std::string sweep_root(const Sweep& sw, const SweepOptions& opt) {
  return opt.out.empty() ? (fs::path("runs") / sw.name).string() : opt.out;
}

std::vector<SweepTask> sweep_tasks(const Sweep& sw) {
  std::vector<SweepTask> tasks;
  for (std::size_t p = 0; p < sw.points.size(); ++p) {
    const auto seeds = static_cast<std::size_t>(point_scene(sw, sw.points[p]).seeds);
    for (std::size_t k = 0; k < seeds; ++k) tasks.push_back({tasks.size(), p, k});
  }
  return tasks;
}

std::string sweep_fingerprint(const Sweep& sw) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a over every point's resolved scene
  for (const SweepPoint& p : sw.points)
    for (unsigned char c : p.label + "\n" + to_toml(point_scene(sw, p))) {
      h ^= c;
      h *= 1099511628211ull;
    }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

const char* task_state_name(TaskState s) {
  switch (s) {
    case TaskState::Pending:
      return "pending";
    case TaskState::Partial:
      return "partial";
    case TaskState::Failed:
      return "failed";
    case TaskState::Corrupt:
      return "corrupt";
    case TaskState::Done:
      return "done";
  }
  return "?";
}

std::string task_failure_file(const Sweep& sw, const SweepOptions& opt, const SweepTask& t) {
  return seed_path((fs::path(sweep_root(sw, opt)) / sw.points[t.point].label).string(), t.seed, ".failed");
}

TaskState task_state(const Sweep& sw, const SweepOptions& opt, const SweepTask& t) {
  const fs::path dir = fs::path(sweep_root(sw, opt)) / sw.points[t.point].label;
  // A point merged by an older IntruderMD has its summary but no per-seed result files.
  if (fs::exists(dir / "summary.json")) return TaskState::Done;
  const std::string result = seed_path(dir.string(), t.seed, ".result");
  if (fs::exists(result)) {
    // Done only when the result reads back whole (checksum, length, the seed it names).
    try {
      const SeedResult r = read_seed_result(result);
      return r.index == t.seed ? TaskState::Done : TaskState::Corrupt;
    } catch (const IoError&) { return TaskState::Corrupt; }
  }
  if (fs::exists(seed_path(dir.string(), t.seed, ".failed"))) return TaskState::Failed;
  if (fs::exists(seed_path(dir.string(), t.seed, ".ckpt"))) return TaskState::Partial;
  return TaskState::Pending;
}

namespace {

// The point's scene next to its seeds. The seeds already in a point's directory belong to the
// scene written there: a sweep file edited since (same label, other values) must not mix them.
void check_point_scene(const fs::path& dir, const Scene& s) {
  const fs::path file = dir / "scene.toml";
  if (!fs::exists(file)) return;
  std::ifstream in(file);
  std::stringstream was;
  was << in.rdbuf();
  if (was.str() != to_toml(s))
    throw InputError(file.string() +
                     ": this point was run with another scene than the sweep file now gives (compare "
                     "with `intrudermd scene`); restore the sweep file or choose another --out");
}

// Tasks of one point may race to write it (threads of the local runner, array tasks on other
// nodes): the same bytes, each through a temporary of its own, renamed.
void write_point_scene(const fs::path& dir, const Scene& s) {
  if (fs::exists(dir / "scene.toml")) return;
  write_file_atomically((dir / "scene.toml").string(), to_toml(s));
}

}  // namespace

namespace {

ProgressUnit progress_unit(const Scene& s) {
  return {-s.prep_duration, s.duration, s.dt, static_cast<double>(s.grain_count() + (s.k > 0.0 ? 1 : 0))};
}

}  // namespace

std::string task_context(const Sweep& sw, const SweepTask& t) {
  return "sweep " + sw.name + ", point " + sw.points[t.point].label + ", seed " + std::to_string(t.seed) +
         " (task " + std::to_string(t.index) + "): ";
}

namespace {

const SweepTask& task_at(const Sweep& sw, const std::vector<SweepTask>& tasks, std::size_t index) {
  if (index >= tasks.size())
    throw InputError("--task " + std::to_string(index) + ": " + sw.source + " has " +
                     std::to_string(tasks.size()) + " tasks (0 to " + std::to_string(tasks.size() - 1) + ")");
  return tasks[index];
}

// Under the task's lock: true when an earlier attempt finished it; a result that does not read
// back is kept for inspection beside the rerun, never counted.
bool finished_meanwhile(const Sweep& sw, const SweepOptions& opt, const SweepTask& t, const fs::path& dir) {
  switch (task_state(sw, opt, t)) {
    case TaskState::Done:
      return true;
    case TaskState::Corrupt: {
      const std::string result = seed_path(dir.string(), t.seed, ".result");
      fs::rename(result, result + ".corrupt");
      std::fprintf(
          stderr,
          "[intrudermd] %s%s is unreadable (torn or edited): moved to %s.corrupt, the seed is rerun\n",
          task_context(sw, t).c_str(), result.c_str(), result.c_str());
      return false;
    }
    default:
      return false;
  }
}

SeedOutput task_output(const SweepOptions& opt, const fs::path& dir) {
  SeedOutput out;
  out.dir = dir.string();
  out.cache = opt.ensemble.cache;
  out.threads = opt.ensemble.threads > 0 ? opt.ensemble.threads : 1;
  out.checkpoint_every = opt.ensemble.checkpoint_every;
  out.checkpoint_wall = opt.ensemble.checkpoint_wall;
  out.resume = true;  // a task always continues what an earlier attempt left
  out.warn = [](const std::string& m) { std::fprintf(stderr, "[intrudermd] %s\n", m.c_str()); };
  if (!opt.ensemble.quiet) out.log = out.warn;
  return out;
}

// Runs the task's seed; a failure leaves the task's .failed marker and is rethrown with the
// task named.
int run_task_seed(const Sweep& sw, const SweepTask& t, const Scene& s, const SeedOutput& out,
                  std::optional<Progress>& own, const std::string& failed) {
  try {
    run_seed(s, t.seed, out);  // writes seed_NNN.result, which the merge reads
    if (own) own->done(0), own->finish();
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "[intrudermd] sweep %s: task %zu (%s, seed %zu) stopped: %s\n", sw.name.c_str(),
                 t.index, sw.points[t.point].label.c_str(), t.seed, e.what());
    return kExitInterrupted;
  } catch (const std::exception& e) {
    // The task's own marker: --list-tasks shows it failed, --pending lists it again. Written
    // whole or not at all; a marker that cannot be written (the disk that made the task fail may
    // be full) is said so and never hides the failure.
    std::string marker;
    try {
      write_file_atomically(failed, task_context(sw, t) + e.what() + "\n");
    } catch (const IoError& m) {
      marker = std::string("; the task's .failed marker could not be written either: ") + m.what();
    }
    rethrow_with_context(std::current_exception(), task_context(sw, t), marker);
  }
  return 0;
}

}  // namespace

int run_sweep_task(const Sweep& sw, const SweepOptions& opt, std::size_t index) {
  const std::vector<SweepTask> tasks = sweep_tasks(sw);
  const SweepTask& t = task_at(sw, tasks, index);
  const SweepPoint& p = sw.points[t.point];
  const Scene s = point_scene(sw, p);
  const fs::path dir = fs::path(sweep_root(sw, opt)) / p.label;
  check_point_scene(dir, s);
  if (task_state(sw, opt, t) == TaskState::Done) {
    if (!opt.ensemble.quiet)
      std::fprintf(stderr, "[intrudermd] sweep %s: task %zu (%s, seed %zu) already done\n", sw.name.c_str(),
                   index, p.label.c_str(), t.seed);
    return 0;
  }
  if (stop_requested()) return kExitInterrupted;  // nothing started, nothing to checkpoint
  if (!opt.progress)  // run alone (--task): its own threads and memory; run_sweep checked its whole pool
    check_resources({s}, opt.ensemble.threads, 1, available_cores(), opt.ensemble.oversubscribe,
                    memory_limit());
  check_cache_directory(opt.ensemble.cache);
  fs::create_directories(dir);
  if (!fs::exists(dir / kRunMarker)) mark_run_directory(dir.string());
  // From here on this process alone runs the task; what an earlier attempt left is looked at
  // again under the lock (it may have finished meanwhile).
  const TaskLock lock(seed_path(dir.string(), t.seed, ".lock"));
  const std::string failed = seed_path(dir.string(), t.seed, ".failed");
  if (finished_meanwhile(sw, opt, t, dir)) return 0;
  fs::remove(failed);
  write_point_scene(dir, s);
  SeedOutput out = task_output(opt, dir);
  // A task run on its own (a Slurm array element) has a progress line of its own, a full line
  // every progress_every seconds in its log.
  std::optional<Progress> own;
  if (opt.progress) {
    out.progress = [&](double time) { opt.progress(index, time); };
  } else if (!opt.ensemble.quiet) {
    own.emplace("sweep " + sw.name + ": task " + std::to_string(index) + " (" + p.label + ", seed " +
                    std::to_string(t.seed) + "):",
                std::vector<ProgressUnit>{progress_unit(s)}, opt.ensemble.progress_every, false);
    out.progress = [&](double time) { own->update(0, time); };
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (run_task_seed(sw, t, s, out, own, failed) == kExitInterrupted) return kExitInterrupted;
  if (!opt.ensemble.quiet)
    std::fprintf(stderr, "[intrudermd] sweep %s: task %zu (%s, seed %zu) done in %.1f s\n", sw.name.c_str(),
                 index, p.label.c_str(), t.seed,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}

namespace {

// Merges point pi when every one of its seeds has its result file; true when it did.
bool merge_point(const Sweep& sw, const SweepOptions& opt, const std::vector<SweepTask>& tasks,
                 std::size_t pi, const std::string& command_line) {
  const SweepPoint& p = sw.points[pi];
  const fs::path dir = fs::path(sweep_root(sw, opt)) / p.label;
  std::vector<const SweepTask*> seeds;
  for (const SweepTask& t : tasks)
    if (t.point == pi) seeds.push_back(&t);
  for (const SweepTask* t : seeds)
    if (!fs::exists(seed_path(dir.string(), t->seed, ".result"))) return false;
  check_point_scene(dir, point_scene(sw, p));
  std::vector<SeedResult> results;
  double wall = 0.0;
  for (const SweepTask* t : seeds) {
    // A result that does not read back whole is never merged: the point waits for its rerun.
    try {
      results.push_back(read_seed_result(seed_path(dir.string(), t->seed, ".result")));
    } catch (const IoError& e) {
      std::fprintf(stderr, "[intrudermd] %s%s; not merged: rerun the task (submit.sh or --task %zu)\n",
                   task_context(sw, *t).c_str(), e.what(), t->index);
      return false;
    }
    wall += results.back().wall;
  }
  // The seeds ran apart: run.json's wall_s is their sum (seed-seconds), not one elapsed time.
  write_ensemble_outputs(point_scene(sw, p), dir.string(), results, std::max(1, opt.ensemble.threads),
                         opt.ensemble.jobs, wall, command_line);
  return true;
}

}  // namespace

std::size_t merge_sweep(const Sweep& sw, const SweepOptions& opt, const std::string& command_line) {
  const fs::path root = sweep_root(sw, opt);
  fs::create_directories(root);
  const std::vector<SweepTask> tasks = sweep_tasks(sw);
  std::size_t complete = 0;
  std::vector<std::string> dirs;
  for (std::size_t pi = 0; pi < sw.points.size(); ++pi) {
    const SweepPoint& p = sw.points[pi];
    const fs::path dir = root / p.label;
    merge_point(sw, opt, tasks, pi, command_line);
    if (fs::exists(dir / "summary.json")) {
      ++complete;
      dirs.push_back(dir.string());
    } else if (!opt.ensemble.quiet) {
      std::size_t have = 0, want = 0;
      for (const SweepTask& t : tasks)
        if (t.point == pi) ++want, have += task_state(sw, opt, t) == TaskState::Done;
      std::fprintf(stderr, "[intrudermd] sweep %s: point %s has %zu of %zu seeds, not merged\n",
                   sw.name.c_str(), p.label.c_str(), have, want);
    }
  }
  // The index of points, for the analysis: its header is the first line, the sweep it indexes is
  // named in sweep.json.
  {
    std::ostringstream idx;
    idx << "point";
    for (const auto& kv : sw.points.front().sets) idx << "," << kv.first;
    idx << ",complete\n";
    for (const SweepPoint& p : sw.points) {
      idx << p.label;
      for (const auto& kv : p.sets) idx << "," << kv.second;
      idx << "," << (fs::exists(root / p.label / "summary.json") ? 1 : 0) << "\n";
    }
    write_file_atomically((root / "sweep.csv").string(), idx.str());
    Json varied = Json::array();
    for (const auto& kv : sw.points.front().sets) varied.push_back(kv.first);
    const Json index = {{"sweep", sw.name},
                        {"scene", sw.scene_file},
                        {"points", sw.points.size()},
                        {"complete", complete},
                        {"files",
                         {{"sweep.csv",
                           {{"rows",
                             "one per point: its directory, the values of the varied keys, complete (1 when "
                             "the point's summary.json is there)"},
                            {"varied", varied}}}}}};
    write_json_file((root / "sweep.json").string(), index);
  }
  if (!dirs.empty()) {
    analysis::AnalyzeOptions ao;
    ao.out = (root / "analysis.json").string();
    // The Markdown goes to memory first, then into place whole, like every result file.
    char* text = nullptr;
    std::size_t size = 0;
    std::FILE* md = ::open_memstream(&text, &size);
    if (!md) throw IoError((root / "analysis.md").string() + ": open_memstream failed");
    try {
      analysis::analyze(dirs, ao, md);
    } catch (...) {
      std::fclose(md);
      std::free(text);
      throw;
    }
    std::fclose(md);
    const std::string body(text, size);
    std::free(text);
    write_file_atomically((root / "analysis.md").string(), body);
  }
  return complete;
}

namespace {

// Threads per task and tasks at a time for the tasks still to run (threads and jobs hold what
// the options asked for, 0 for a choice), checked against the machine's cores and memory.
std::string choose_sweep_parallelism(const std::vector<Scene>& scenes,
                                     const std::vector<SweepTask>& all_tasks,
                                     const std::vector<std::size_t>& todo, const SweepOptions& opt,
                                     int& threads, int& jobs) {
  std::size_t largest = 0;
  double largest_bytes = 0.0;
  bool elastic = true;
  for (const Scene& s : scenes) {
    largest = std::max(largest, s.grain_count() + 1);
    largest_bytes = std::max(largest_bytes, seed_memory_bytes(s, 1));
    elastic = elastic && s.mu == 0.0 && s.xi == 0.0;
  }
  const int cores = available_cores();
  const MemoryLimit limit = memory_limit();
  std::string why = choose_parallelism(largest, todo.size(), cores, largest_bytes, limit.bytes,
                                       barrier_wait(), elastic, threads, jobs);
  std::vector<Scene> pending;
  pending.reserve(todo.size());
  for (std::size_t i : todo) pending.push_back(scenes[all_tasks[i].point]);
  check_resources(pending, threads, jobs, cores, opt.ensemble.oversubscribe, limit);
  return why;
}

// Runs the tasks `todo` on `jobs` workers, merging each point as its last seed is done; false
// when a stop was requested. The first failure is rethrown once every worker has returned.
bool run_task_pool(const Sweep& sw, const SweepOptions& o, const std::vector<SweepTask>& all_tasks,
                   const std::vector<std::size_t>& todo, int jobs, Progress& progress,
                   const std::string& command_line) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false}, stopped{false};
  std::exception_ptr failure;  // the first, rethrown with its class (its exit code)
  std::mutex error_lock, merge_lock;
  auto worker = [&]() {
    while (!failed && !stopped) {
      // Between tasks too: a stop request leaves the tasks not started to do (with none left,
      // the merge goes on: it takes moments).
      if (next >= todo.size()) return;
      if (stop_requested()) {
        stopped = true;
        return;
      }
      const std::size_t i = next++;
      if (i >= todo.size()) return;
      try {
        if (run_sweep_task(sw, o, todo[i]) == kExitInterrupted) {
          stopped = true;
        } else {
          progress.done(todo[i]);
          // A point is merged as soon as its last seed is done, so that a long sweep's finished
          // points can be analysed (and survive a kill) before the whole sweep ends.
          std::lock_guard<std::mutex> lock(merge_lock);
          merge_point(sw, o, all_tasks, all_tasks[todo[i]].point, command_line);
        }
      } catch (const std::exception&) {
        std::lock_guard<std::mutex> lock(error_lock);
        if (!failed) failure = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 0; j < jobs && j < static_cast<int>(todo.size()); ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  progress.finish();
  if (failed) std::rethrow_exception(failure);  // the task already named itself
  return !stopped;
}

}  // namespace

int run_sweep(const Sweep& sw, const SweepOptions& opt, const std::string& command_line) {
  check_cache_directory(opt.ensemble.cache);

  const std::vector<SweepTask> all_tasks = sweep_tasks(sw);
  std::vector<std::size_t> todo;
  std::vector<ProgressUnit> units;
  std::vector<Scene> scenes;
  for (const SweepPoint& p : sw.points) scenes.push_back(point_scene(sw, p));
  for (const SweepTask& t : all_tasks) {
    units.push_back(progress_unit(scenes[t.point]));
    if (task_state(sw, opt, t) != TaskState::Done) todo.push_back(t.index);
  }
  int threads = opt.ensemble.threads, jobs = opt.ensemble.jobs;
  // Interrupted tasks resume on the threads their checkpoints were written with (the choice
  // depends on the cores and the wait policy, which may differ where and when the sweep resumes).
  bool from_checkpoints = false;
  if (threads <= 0) {
    std::vector<std::string> ckpts;
    ckpts.reserve(todo.size());
    for (std::size_t i : todo) {
      const SweepTask& t = all_tasks[i];
      ckpts.push_back(
          seed_path((fs::path(sweep_root(sw, opt)) / sw.points[t.point].label).string(), t.seed, ".ckpt"));
    }
    threads = first_checkpoint_threads(ckpts);
    from_checkpoints = threads > 0;
  }
  std::string why;
  if (!todo.empty()) why = choose_sweep_parallelism(scenes, all_tasks, todo, opt, threads, jobs);
  if (from_checkpoints) why = "the threads its interrupted tasks' checkpoints were written with";
  SweepOptions o = opt;
  o.ensemble.threads = threads;
  if (!opt.ensemble.quiet)
    std::fprintf(stderr,
                 "[intrudermd] sweep %s: %zu of %zu tasks to run, %d at a time with %d thread%s each%s\n",
                 sw.name.c_str(), todo.size(), all_tasks.size(), jobs, threads, threads == 1 ? "" : "s",
                 why.empty() ? "" : (" (" + why + ")").c_str());
  // One progress line over the whole sweep; the tasks done before count as done, not as speed.
  Progress progress("sweep " + sw.name + ": tasks", units, opt.ensemble.progress_every, opt.ensemble.quiet);
  {
    std::vector<bool> pending(all_tasks.size(), false);
    for (std::size_t i : todo) pending[i] = true;
    for (std::size_t i = 0; i < all_tasks.size(); ++i)
      if (!pending[i]) progress.done(i);
  }
  o.progress = [&progress](std::size_t task, double t) { progress.update(task, t); };
  if (!run_task_pool(sw, o, all_tasks, todo, jobs, progress, command_line)) return -1;
  merge_sweep(sw, opt, command_line);
  std::vector<bool> touched(sw.points.size(), false);
  for (std::size_t i : todo) touched[all_tasks[i].point] = true;
  return static_cast<int>(std::count(touched.begin(), touched.end(), true));
}

}  // namespace imd
