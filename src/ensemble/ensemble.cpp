#include "intrudermd/ensemble/ensemble.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "intrudermd/analysis/cloud_table.hpp"
#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/io/output_file.hpp"
#include "intrudermd/io/run_directory.hpp"
#include "intrudermd/protocol/run_inputs.hpp"
#include "intrudermd/protocol/seed_checkpointing.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/ensemble/file_notes.hpp"
#include "intrudermd/io/json_file.hpp"
#include "intrudermd/ensemble/progress.hpp"
#include "intrudermd/protocol/protocol.hpp"
#include "intrudermd/io/scene.hpp"
#include "intrudermd/io/state_file.hpp"
#include "intrudermd/ensemble/resources.hpp"
#include "intrudermd/ensemble/structure_ensemble.hpp"
#include "intrudermd/ensemble/task_lock.hpp"
#include "intrudermd/base/version.hpp"

namespace fs = std::filesystem;

namespace imd {

namespace {

// The standard error of one seed is unknown, not zero: NaN (null in JSON, an empty CSV field).
struct MeanSe {
  double mean = 0.0, se = std::numeric_limits<double>::quiet_NaN();
};

MeanSe mean_se(const std::vector<double>& x) {
  MeanSe m;
  if (x.empty()) return m;
  for (double v : x) m.mean += v;
  m.mean /= x.size();
  if (x.size() > 1) {
    double s = 0.0;
    for (double v : x) s += (v - m.mean) * (v - m.mean);
    m.se = std::sqrt(s / (x.size() - 1) / x.size());
  }
  return m;
}

// A standard error in a CSV field: empty when unknown.
std::string error_field(double se) { return std::isnan(se) ? std::string() : format_text("%.4g", se); }

void write_ensemble_csv(const std::string& path, const std::vector<SeedResult>& runs) {
  // The header is the first line; what the columns mean beyond their names is in run.json.
  std::string text = "t,V_mean,V_se,d_rms,d_rms_se,T_mean,T_se,seeds\n";
  std::size_t rows = runs.front().rows.size();
  for (const auto& r : runs) rows = std::min(rows, r.rows.size());
  for (std::size_t k = 0; k < rows; ++k) {
    std::vector<double> v, d2, T;
    for (const auto& r : runs) {
      const SeriesRow& row = r.rows[k];
      v.push_back(row.vx);
      d2.push_back(row.dy * row.dy + row.dz * row.dz);
      T.push_back(row.T_trans);
    }
    const MeanSe mv = mean_se(v), md = mean_se(d2), mT = mean_se(T);
    const double drms = std::sqrt(md.mean);
    const double drms_se =
        drms > 0.0 ? md.se / (2.0 * drms) : (std::isnan(md.se) ? md.se : 0.0);  // delta method
    text += format_text("%s,%.9g,%s,%.9g,%s,%.9g,%s,%zu\n", exact_number(runs.front().rows[k].t).c_str(),
                        mv.mean, error_field(mv.se).c_str(), drms, error_field(drms_se).c_str(), mT.mean,
                        error_field(mT.se).c_str(), runs.size());
  }
  write_file_atomically(path, text);
}

// ensemble_cloud.csv: the cloud's fields over the seeds, when the scene samples them.
void write_ensemble_cloud(const Scene& s, const std::string& path, const std::vector<SeedResult>& runs) {
  std::vector<CloudSums> seeds;
  for (const SeedResult& r : runs) {
    if (!r.cloud.written)
      throw InputError(path + ": seed " + std::to_string(r.index) +
                       " has no cloud sums though its scene samples the cloud (cloud.interval > 0)");
    seeds.push_back(cloud_sums(s, r.cloud));
  }
  write_file_atomically(path, cloud_ensemble_csv(s, seeds));
}

}  // namespace

std::string result_line(const EnsembleSummary& r) {
  auto pm = [](double se, const char* digits) {
    return std::isnan(se) ? std::string(" +- n/a") : " +- " + format_text(digits, se);
  };
  return format_text("V_s = %.5g", r.vs) + pm(r.vs_se, "%.2g") +
         (r.seeds > 1 ? format_text(" (standard error over %zu seeds)", r.seeds)
                      : std::string(" (one seed: no standard error)")) +
         format_text(", T_s = %.4g", r.T_s) + pm(r.T_s_se, "%.2g") + format_text(", a2 = %.3g", r.a2);
}

std::size_t grains_per_thread(BarrierWait wait, bool elastic) {
  // One seed on 2 cores, 2 threads against 1 (bench/RESULTS.md, "Waiting at barriers"). With
  // friction and noise (whole runs, bench/results/wait_policy.txt): spinning threads gain at
  // 3793 grains (1.18x, 1896 a thread) and lose at 1262 (0.85x, 631 a thread); sleeping ones gain
  // at 55922 (1.92x, 27961 a thread) and lose at 36069 (0.97x, 18035 a thread). Elastic (the step
  // benchmark, thread_scaling.md and thread_scaling_passive.md): spinning, 1.18x at 36070 and
  // 0.82x at 12007; sleeping, 1.10x at 36070 and 1.03x at 55960, as good as even. Counted per
  // thread so that a machine of more cores gives a seed no more threads than its grains keep
  // busy; beyond 2 cores this is not measured, and a barrier of more threads costs more.
  if (wait == BarrierWait::Spin) return elastic ? 9000 : 1250;
  return elastic ? 28000 : 23000;
}

std::string choose_parallelism(std::size_t particles, std::size_t seeds, int cores, double seed_bytes,
                               double memory_bytes, BarrierWait wait, bool elastic, int& threads, int& jobs) {
  cores = std::max(1, cores);
  std::string why;
  if (threads <= 0 && jobs <= 0) {
    // Seeds side by side, one thread each, as many as fit: independent seeds share nothing, so
    // they scale where the threads of one seed do not (docs/performance.md, "Seeds or threads":
    // 25 paper-size seeds on 2 cores run 1.91x and 1.86x faster as 2 jobs than on 1 thread at
    // phi 0.10 and 0.30, where 2 threads a seed give 1.62x and 1.33x. At phi 0.465 2 threads a
    // seed win 4 rounds of 6 there, by about 11%: a rule for that, measured at two densities of
    // one 2-core machine, would not carry to many-core nodes, so it is not made).
    jobs = static_cast<int>(
        std::min<std::size_t>(static_cast<std::size_t>(cores), std::max<std::size_t>(seeds, 1)));
    threads = std::max(1, cores / jobs);
    why = "seeds side by side";
    // Cores left over by too few seeds go to threads only as far as the grains keep them busy.
    const std::size_t per = grains_per_thread(wait, elastic);
    const int busy = static_cast<int>(std::max<std::size_t>(1, particles / per));
    if (threads > busy) {
      threads = busy;
      why = format_text("at most a thread per %zu particles in %s step, as threads %s at barriers%s", per,
                        elastic ? "an elastic" : "a frictional or noisy",
                        wait == BarrierWait::Spin ? "spin" : "sleep",
                        wait == BarrierWait::Spin ? "" : " (OMP_WAIT_POLICY=passive or GOMP_SPINCOUNT=0)");
    } else if (threads > 1) {
      why = format_text("%zu particles keep %d threads busy", particles, threads);
    }
    // Memory caps the seeds at a time, never the threads: the thread count is part of a result's
    // identity, so it must not depend on the memory free when a run starts or resumes.
    while (jobs > 1 && memory_bytes > 0.0 && seed_bytes * jobs > memory_bytes) --jobs;
  } else if (threads <= 0) {
    threads = std::max(1, cores / jobs);
    why = format_text("threads from --jobs %d on %d cores", jobs, cores);
  } else if (jobs <= 0) {
    jobs = std::max(1, cores / threads);
    why = format_text("seeds at a time from --threads %d on %d cores", threads, cores);
  }
  jobs = static_cast<int>(std::min<std::size_t>(jobs, seeds));
  return why;
}

namespace {

// A one-line marker file (FAILED, INTERRUPTED, RUNNING). Written with care but never allowed to
// hide the failure it reports: a marker that cannot be written (the disk is full) is said so.
std::string write_marker(const fs::path& dir, const char* name, const std::string& text) {
  try {
    write_file_atomically((dir / name).string(), text + "\n");
    return {};
  } catch (const IoError& e) {
    return std::string("; the ") + name + " marker could not be written either: " + e.what();
  }
}

// The directory a run writes, held for as long as the run goes on.
struct RunPlace {
  // Where the seeds write: --out itself, or for --force a new sibling swapped in at the end, so
  // that the old run survives anything that goes wrong before the new one is complete.
  std::string dir;
  bool staged = false;
  // One process at a time writes a run directory; --force does not replace one that another
  // process is writing (a directory of an older version has no lock file: nothing to ask).
  std::optional<TaskLock> lock, old_lock;
  // What the user is told about the old run when the new one does not complete.
  std::string where;
};

void take_lock(std::optional<TaskLock>& l, const std::string& run, bool writer) {
  l.emplace((fs::path(run) / kRunLock).string(), "this run directory",
            "one process at a time writes a run (wait for it to end, or stop it, then --resume)", writer);
}

// --resume continues a run directory of this scene only.
void check_resumable(const EnsembleOptions& opt, const std::string& scene_text) {
  if (!is_run_directory(opt.out) && !fs::exists(fs::path(opt.out) / "scene.toml"))
    throw InputError(opt.out + ": --resume needs a run directory of intrudermd (no scene.toml here)");
  const fs::path scene_file = fs::path(opt.out) / "scene.toml";
  std::ifstream in(scene_file);
  std::stringstream was;
  was << in.rdbuf();
  if (!in || was.str() != scene_text)
    throw InputError(scene_file.string() +
                     ": --resume needs the scene this directory was run with (it differs; "
                     "compare with `intrudermd scene`), or a new --out");
}

// Chooses, creates and locks the run's directory (see RunPlace).
void open_run_place(RunPlace& place, const Scene& s, const EnsembleOptions& opt,
                    const std::string& scene_text) {
  std::error_code ec;
  const bool exists = fs::exists(fs::symlink_status(opt.out, ec));
  place.dir = opt.out;
  if (opt.resume && exists) {
    check_resumable(opt, scene_text);
    take_lock(place.lock, opt.out, true);
  } else if (exists) {
    if (!opt.force)
      throw InputError(opt.out +
                       ": output directory exists; choose another --out, pass --force, or --resume");
    check_replaceable(opt.out, {s.source, opt.cache, opt.init});
    if (fs::exists(fs::path(opt.out) / kRunLock)) take_lock(place.old_lock, opt.out, false);
    place.dir = staging_directory(opt.out);
    place.staged = true;
    fs::remove_all(place.dir, ec);  // a staging directory of this host and pid: an earlier attempt's
  }
  const bool created = !fs::exists(place.dir, ec);
  try {
    fs::create_directories(place.dir);
  } catch (const fs::filesystem_error& e) {
    throw IoError(opt.out + ": cannot create the output directory (" + e.code().message() + ")");
  }
  try {
    if (!place.lock) take_lock(place.lock, place.dir, true);
  } catch (const std::exception&) {
    // Nothing of this run is in it yet: the directory goes again if it is ours and empty (one
    // another process is starting in holds that process's lock file, so it stays).
    if (created) fs::remove(place.dir, ec);
    throw;
  }
  place.where = place.staged ? " (partial outputs kept in " + place.dir + ", marked FAILED; " + opt.out +
                                   " is unchanged)"
                             : " (partial outputs kept in " + opt.out + ", marked FAILED)";
}

// The run's marker, its scene, no leftovers of a killed earlier session, and RUNNING.
void start_run_place(const RunPlace& place, const EnsembleOptions& opt, const std::string& scene_text,
                     const std::string& command_line) {
  const fs::path out_dir(place.dir);
  try {
    mark_run_directory(place.dir);
    write_file_atomically((out_dir / "scene.toml").string(), scene_text);
    remove_stale_temporaries(place.dir);
    if (!opt.cache.empty()) remove_stale_temporaries(opt.cache);
    fs::remove(out_dir / "INTERRUPTED");
    fs::remove(out_dir / "FAILED");
    write_file_atomically((out_dir / "RUNNING").string(), command_line + "\n");
  } catch (const std::exception& e) {
    const std::string marker = write_marker(out_dir, "FAILED", e.what());
    rethrow_with_context(std::current_exception(), "", place.where + marker);
  }
}

// What the seeds' workers bring back: the results, or the first failure, or the stops.
struct SeedsOutcome {
  std::vector<SeedResult> results;
  std::atomic<bool> failed{false}, interrupted{false};
  std::string error, stopped;
  std::exception_ptr first_failure;
  std::string failed_seed;
  std::mutex lock;  // guards the strings, the failure and stderr
};

// What seed i of the run needs: where it writes, how it starts, its checkpoints and reports.
SeedOutput seed_output(const EnsembleOptions& opt, const std::string& dir,
                       const std::shared_ptr<const System>& init_state, Progress& progress, std::size_t i,
                       std::mutex& stderr_lock) {
  SeedOutput out;
  out.dir = dir;
  out.cache = opt.cache;
  out.init = opt.init;
  out.init_state = init_state;
  out.threads = opt.threads;
  out.checkpoint_every = opt.checkpoint_every;
  out.checkpoint_wall = opt.checkpoint_wall;
  out.resume = opt.resume;
  out.progress = [&progress, i](double t) { progress.update(i, t); };
  out.warn = [&stderr_lock](const std::string& m) {
    std::lock_guard<std::mutex> lock(stderr_lock);
    std::fprintf(stderr, "[intrudermd] %s\n", m.c_str());
  };
  if (!opt.quiet) out.log = out.warn;
  return out;
}

// Runs the seeds, opt.jobs at a time, each taking the next seed not started until none is left,
// one fails or a stop is asked for.
void run_seeds(const Scene& s, const EnsembleOptions& opt, const std::string& dir,
               const std::shared_ptr<const System>& init_state, Progress& progress, SeedsOutcome& o) {
  const std::size_t seeds = o.results.size();
  std::atomic<std::size_t> next{0};
  auto worker = [&]() {
    while (!o.failed && !o.interrupted) {
      // A stop request is honoured between seeds too: the seeds not started stay to do. With
      // none left to start, a stop changes nothing: the ensemble files take milliseconds.
      if (next >= seeds) return;
      if (stop_requested()) {
        o.interrupted = true;
        return;
      }
      const std::size_t i = next++;
      if (i >= seeds) return;
      try {
        o.results[i] = run_seed(s, i, seed_output(opt, dir, init_state, progress, i, o.lock));
        progress.done(i);
      } catch (const Interrupted& e) {
        std::lock_guard<std::mutex> lock(o.lock);
        o.stopped += std::string(o.stopped.empty() ? "" : "; ") + e.what();
        o.interrupted = true;
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(o.lock);
        if (!o.failed) {
          o.failed_seed = "seed " + std::to_string(i) + ": ";
          o.error = o.failed_seed + e.what();
          o.first_failure = std::current_exception();
        }
        o.failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(opt.jobs);
  for (int j = 0; j < opt.jobs; ++j) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
}

// A run that did not complete: a failure rethrown with its class, the directory marked FAILED; a
// stop as Interrupted, the directory marked INTERRUPTED. Returns when the run completed.
void end_if_incomplete(SeedsOutcome& o, const RunPlace& place, const EnsembleOptions& opt) {
  const fs::path out_dir(place.dir);
  if (o.failed) {
    const std::string marker = write_marker(out_dir, "FAILED", o.error);
    rethrow_with_context(o.first_failure, o.failed_seed, place.where + marker);
  }
  if (!o.interrupted) return;
  if (o.stopped.empty()) o.stopped = "stopped by signal " + std::to_string(stop_signal()) + " between seeds";
  // The user asked for the old run to be replaced: the stopped new run takes its place, so that
  // --resume continues it where --out says.
  if (place.staged) replace_directory(opt.out, place.dir);
  const std::string marker = write_marker(opt.out, "INTERRUPTED", o.stopped);
  throw Interrupted(o.stopped + ". Continue with the same command plus --resume (outputs in " + opt.out +
                    ")" + marker);
}

}  // namespace

EnsembleSummary run_ensemble(const Scene& s, EnsembleOptions opt, const std::string& command_line) {
  validate(s);
  // Every input is read and checked before anything is created or removed.
  std::shared_ptr<const System> init_state;
  if (!opt.init.empty()) init_state = std::make_shared<const System>(read_initial_state(s, opt.init));
  check_cache_directory(opt.cache);
  // Threads and memory are checked before anything is written or allocated.
  const std::size_t seeds = static_cast<std::size_t>(s.seeds);
  const std::size_t particles = s.grain_count() + (s.k > 0.0 ? 1 : 0);
  const int cores = available_cores();
  const MemoryLimit limit = memory_limit();
  // A resume that chooses its threads takes those its checkpoints were written with: the choice
  // depends on the cores and the wait policy, which may differ where and when it resumes.
  bool from_checkpoints = false;
  if (opt.resume && opt.threads <= 0) {
    std::vector<std::string> ckpts;
    ckpts.reserve(seeds);
    for (std::size_t i = 0; i < seeds; ++i) ckpts.push_back(seed_path(opt.out, i, ".ckpt"));
    opt.threads = first_checkpoint_threads(ckpts);
    from_checkpoints = opt.threads > 0;
  }
  const bool chosen = opt.threads <= 0 || opt.jobs <= 0;
  std::string why = choose_parallelism(particles, seeds, cores, seed_memory_bytes(s, 1), limit.bytes,
                                       barrier_wait(), s.mu == 0.0 && s.xi == 0.0, opt.threads, opt.jobs);
  if (from_checkpoints) why = "the threads its checkpoints were written with";
  check_resources({s}, opt.threads, opt.jobs, cores, opt.oversubscribe, limit);
  if (!opt.quiet)
    std::fprintf(
        stderr, "[intrudermd] %zu seed%s, %d at a time with %d thread%s each (%s)\n", seeds,
        seeds == 1 ? "" : "s", opt.jobs, opt.threads, opt.threads == 1 ? "" : "s",
        chosen ? ("chosen for throughput: " + why + "; --jobs/--threads to set").c_str() : "as asked");
  const std::string scene_text = to_toml(s);
  RunPlace place;
  open_run_place(place, s, opt, scene_text);
  start_run_place(place, opt, scene_text, command_line);

  const auto t0 = std::chrono::steady_clock::now();
  // Progress counts the elastic phase too (simulated time from -preparation.duration).
  const double offset = opt.init.empty() ? s.prep_duration : 0.0;
  const ProgressUnit unit{-offset, s.duration, s.dt, static_cast<double>(particles)};
  Progress progress("seeds", std::vector<ProgressUnit>(seeds, unit), opt.progress_every, opt.quiet);
  SeedsOutcome outcome;
  outcome.results.resize(seeds);
  run_seeds(s, opt, place.dir, init_state, progress, outcome);
  progress.finish();
  std::error_code ec;
  fs::remove(fs::path(place.dir) / "RUNNING", ec);
  end_if_incomplete(outcome, place, opt);

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EnsembleSummary sum;
  try {
    sum = write_ensemble_outputs(s, place.dir, outcome.results, opt.threads, opt.jobs, wall, command_line);
  } catch (const std::exception& e) {
    const std::string marker = write_marker(fs::path(place.dir), "FAILED", e.what());
    rethrow_with_context(std::current_exception(), "", place.where + marker);
  }
  if (place.staged) replace_directory(opt.out, place.dir);
  return sum;
}

namespace {

// What the seeds add up to: costs, guard and neighbour-list counts, the books' worst residuals.
struct SeedTotals {
  std::vector<double> vs, Ts, a2;
  double psteps = 0.0, seed_wall = 0.0;  // seed_wall: wall seconds times threads (core seconds)
  std::int64_t builds = 0, dangerous = 0, substeps = 0, guarded = 0;
  double books_max = 0.0, books_ratio = 0.0, books_final_max = 0.0;
  int max_sub = 1;
  double max_rate_dt = 0.0;
  PhaseTimers phases;
  bool all_fluid = true;
};

SeedTotals seed_totals(const std::vector<SeedResult>& results, int threads) {
  SeedTotals t;
  for (const auto& r : results) {
    for (std::size_t ph = 0; ph < t.phases.seconds.size(); ++ph) t.phases.seconds[ph] += r.timers.seconds[ph];
    t.substeps += r.guard.substeps;
    t.guarded += r.guard.guarded_steps;
    t.max_sub = std::max(t.max_sub, r.guard.max_substeps);
    t.max_rate_dt = std::max(t.max_rate_dt, r.guard.max_rate_dt);
    t.books_max = std::max(t.books_max, r.books.max_abs_residual);
    t.books_ratio = std::max(t.books_ratio, r.books.max_ratio);
    t.books_final_max = std::max(t.books_final_max, std::abs(r.books.final_residual));
    t.vs.push_back(r.vs);
    t.Ts.push_back(r.T_s);
    t.a2.push_back(r.a2);
    t.psteps += r.particle_steps;
    t.seed_wall += r.wall * threads;
    t.builds += r.builds;
    t.dangerous += r.dangerous;
    t.all_fluid = t.all_fluid && r.prep.fluid;
  }
  return t;
}

// seeds.csv: one row per seed. Without books (integration.books = 0) the residuals are empty.
std::string seeds_csv_text(const std::vector<SeedResult>& results, bool booked) {
  std::string text = std::string(
      "index,seed,V_s,T_s,a2,prep_T,prep_a2,prep_ks,prep_msd,prep_fluid,prep_q6,prep_solid,prep_cached,wall_"
      "s,builds,dangerous,"
      "books_residual,books_residual_max,books_scale,books_ratio_max\n");
  for (const auto& r : results) {
    text += format_text("%zu,%u,%.9g,%.9g,%.6g,%.9g,%.6g,%.6g,%.6g,%d,%.4f,%.4f,%d,%.3f,%lld,%lld,", r.index,
                        r.seed, r.vs, r.T_s, r.a2, r.prep.temperature, r.prep.a2, r.prep.ks, r.prep.msd,
                        r.prep.fluid ? 1 : 0, r.prep.q6, r.prep.solid_fraction, r.prep.from_cache ? 1 : 0,
                        r.wall, static_cast<long long>(r.builds), static_cast<long long>(r.dangerous));
    if (booked)
      text += format_text("%.6g,%.6g,%.6g,%.4g\n", r.books.final_residual, r.books.max_abs_residual,
                          r.books.final_scale, r.books.max_ratio);
    else
      text += ",,,\n";
  }
  return text;
}

// Without books (integration.books = 0) the residuals are null.
Json booked_value(bool booked, double v) { return booked ? Json(v) : Json(nullptr); }

// run.json: how the run was made (code, flags, command, threads) and what it cost.
Json run_record(const Scene& s, const std::vector<SeedResult>& results, const SeedTotals& t,
                const EnsembleSummary& sum, int threads, int jobs, const std::string& command_line) {
  const bool booked = s.books != 0;
  Json run = {{"code", "IntruderMD"},
              {"git", git_version()},
              {"compiler", std::string("g++ ") + __VERSION__},
              {"flags", INTRUDERMD_CXX_FLAGS},
              {"command", command_line},
              {"threads_per_seed", threads},
              {"jobs", jobs},
              {"seeds", results.size()},
              {"wall_s", sum.wall},
              {"ns_per_particle_step_per_core", sum.ns_per_particle_step},
              {"neighbour_builds", t.builds},
              {"dangerous_builds", t.dangerous},
              {"guard", s.guard},
              {"guard_substeps", t.substeps},
              {"guarded_steps", t.guarded},
              {"guard_max_substeps", t.max_sub},
              {"guard_max_rate_dt", t.max_rate_dt},
              {"energy_books", booked},
              {"energy_residual_max", booked_value(booked, t.books_max)},
              {"energy_residual_ratio_max", booked_value(booked, t.books_ratio)},
              {"energy_books_tolerance", s.books_tolerance}};
  // Where the production steps spent their wall time, summed over seeds (phase timers).
  Json& ph = run["phase_seconds"] = Json::object();
  for (std::size_t i = 0; i < t.phases.seconds.size(); ++i)
    ph[std::string(kPhaseNames[i])] = t.phases.seconds[i];
  run["units"] = run_units();
  run["files"] = run_file_notes(s, results);
  return run;
}

// summary.json: the scene's parameters and the ensemble's results.
Json summary_record(const Scene& s, const SeedTotals& t, const EnsembleSummary& sum) {
  const bool booked = s.books != 0;
  return {{"scene", s.name},
          {"grains", s.grain_count()},
          {"intruder_k", s.k},
          {"phi_given", s.phi_given() ? Json(s.phi) : Json(nullptr)},
          {"phi", s.actual_phi()},
          {"phi_note", s.phi_given() ? "phi as given" : "phi that the given grain count really gives"},
          {"box", {s.box[0], s.box[1], s.box[2]}},
          {"force", s.force},
          {"seeds", sum.seeds},
          {"steady_window", {s.steady_start, s.duration}},
          {"V_s", sum.vs},
          {"V_s_se", sum.vs_se},
          {"T_s", sum.T_s},
          {"T_s_se", sum.T_s_se},
          {"a2", sum.a2},
          {"prepared_state",
           t.all_fluid ? "fluid"
                       : "glassy (grain msd over the elastic phase below one diameter^2 in some seeds)"},
          {"energy_books", booked},
          {"energy_residual_max", booked_value(booked, t.books_max)},
          {"energy_residual_final_max", booked_value(booked, t.books_final_max)},
          {"energy_residual_ratio_max", booked_value(booked, t.books_ratio)},
          {"energy_books_tolerance", s.books_tolerance}};
}

}  // namespace

EnsembleSummary write_ensemble_outputs(const Scene& s, const std::string& dir,
                                       const std::vector<SeedResult>& results, int threads, int jobs,
                                       double wall, const std::string& command_line) {
  if (results.empty()) throw InputError(dir + ": no seed results to write the ensemble outputs from");
  const SeedTotals t = seed_totals(results, threads);
  EnsembleSummary sum;
  sum.seeds = results.size();
  sum.wall = wall;
  const MeanSe mv = mean_se(t.vs), mT = mean_se(t.Ts), ma = mean_se(t.a2);
  sum.vs = mv.mean, sum.vs_se = mv.se, sum.T_s = mT.mean, sum.T_s_se = mT.se, sum.a2 = ma.mean;
  // Cost per particle-step per core (production phase only).
  sum.ns_per_particle_step = t.psteps > 0 ? t.seed_wall / t.psteps * 1e9 : 0.0;

  // A summary.json marks a complete result: the old one goes before any output is rewritten.
  const fs::path out(dir);
  std::error_code gone;
  fs::remove(out / "summary.json", gone);
  if (gone) throw IoError((out / "summary.json").string() + ": cannot remove: " + gone.message());
  write_ensemble_csv((out / "ensemble.csv").string(), results);
  write_file_atomically((out / "seeds.csv").string(), seeds_csv_text(results, s.books != 0));
  write_structure_ensemble(s, dir, results);
  if (s.cloud_interval > 0.0) write_ensemble_cloud(s, (out / "ensemble_cloud.csv").string(), results);
  write_json_file((out / "run.json").string(), run_record(s, results, t, sum, threads, jobs, command_line));
  // Last: a summary.json means the run is complete, its run.json beside it.
  write_json_file((out / "summary.json").string(), summary_record(s, t, sum));
  return sum;
}

}  // namespace imd
