#include "intrudermd/protocol/protocol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>

#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/protocol/preparation.hpp"
#include "intrudermd/protocol/prepared_cache.hpp"
#include "intrudermd/base/rng.hpp"
#include "intrudermd/protocol/seed_checkpointing.hpp"
#include "intrudermd/io/seed_outputs.hpp"
#include "intrudermd/protocol/seed_run.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "intrudermd/io/state_file.hpp"
#include "intrudermd/observables/structure.hpp"

namespace imd {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Largest distance between the empirical CDF of all velocity components and N(0, T).
double ks_distance(const System& sys, double T) {
  const Grains& g = sys.grains;
  const Vec3 c = grain_com_velocity(sys);
  std::vector<double> u;
  u.reserve(3 * g.size());
  for (std::size_t i = 0; i < g.size(); ++i) {
    u.push_back(g.vx[i] - c[0]);
    u.push_back(g.vy[i] - c[1]);
    u.push_back(g.vz[i] - c[2]);
  }
  std::sort(u.begin(), u.end());
  const double s = std::sqrt(T / g.mass);
  double d = 0.0;
  const double n = static_cast<double>(u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double F = 0.5 * std::erfc(-u[k] / (s * std::numbers::sqrt2));
    d = std::max({d, std::abs(F - k / n), std::abs(F - (k + 1) / n)});
  }
  return d;
}

double grain_msd(const System& sys, const Grains& start) {
  const Grains& g = sys.grains;
  const auto& L = sys.box.L;
  // Storage order changes with sorting: match by id.
  std::vector<std::uint32_t> at(start.size());
  for (std::size_t i = 0; i < start.size(); ++i) at[start.id[i]] = static_cast<std::uint32_t>(i);
  double s = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const std::size_t j = at[g.id[i]];
    const double dx = g.x[i] + g.ix[i] * L[0] - start.x[j] - start.ix[j] * L[0];
    const double dy = g.y[i] + g.iy[i] * L[1] - start.y[j] - start.iy[j] * L[1];
    const double dz = g.z[i] + g.iz[i] * L[2] - start.z[j] - start.iz[j] * L[2];
    s += dx * dx + dy * dy + dz * dz;
  }
  return s / std::max<std::size_t>(1, g.size());
}

}  // namespace

StepParams step_params(const Scene& s, std::uint32_t seed, int threads, bool production) {
  StepParams p;
  p.dt = s.dt;
  p.skin = s.skin;
  p.prune_skin = s.prune_skin;
  p.sort_every = static_cast<int>(s.sort_every);
  p.guard = static_cast<Guard>(s.guard);
  p.n_kick = static_cast<int>(s.n_kick);
  p.xi = production ? s.xi : 0.0;
  p.seed = seed;
  p.threads = threads;
  // The preparation's books are never checked (the production starts books of its own): kept,
  // they would cost the guard's ledger pass nearly every step of the elastic phase.
  p.books = production && s.books != 0;
  return p;
}

void fill_report(PreparationReport& r, const System& sys) {
  const BondOrder b = bond_order(sys, 1.3 * sys.grain_law.core);
  r.q6 = b.q6;
  r.solid_fraction = b.solid_fraction;
  r.temperature = grain_temperature(sys).translational;
  r.a2 = sonine_a2(sys);
  r.ks = ks_distance(sys, r.temperature);
  r.phi = sys.core_volume_fraction();
}

std::uint32_t derive_seed(std::uint64_t base, std::size_t index) {
  return philox_words(static_cast<std::uint32_t>(base), static_cast<std::uint32_t>(base >> 32),
                      RngPurpose::Seed, index, 0)[0];
}

std::string preparation_key(const Scene& s, std::uint32_t seed, int threads) {
  std::ostringstream o;
  o.precision(17);
  o << "v1 box=" << s.box[0] << "," << s.box[1] << "," << s.box[2] << " N=" << s.grain_count()
    << " core=" << s.core << " shell=" << s.shell << " v0=" << s.v0 << " mass=" << s.mass << " k=" << s.k
    << " dt=" << s.dt << " skin=" << s.skin << " sort=" << s.sort_every << " prep=" << s.prep_duration
    << " speed=" << s.initial_speed << " place=" << s.placement_distance << " seed=" << seed
    << " threads=" << threads;
  return o.str();
}

namespace {

// 17 significant digits: a value read back from the cache is the one computed (seeds.csv must
// not depend on whether a seed prepared its state or found it cached).
std::string exact(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

// The elastic phase from `done` steps on, with checkpoints when `ck` is given; then the report
// and the cache. `start` is the placed state (for the grains' msd over the phase).
System finish_preparation(const Scene& s, Simulation& sim, const Grains& start, std::int64_t done,
                          const std::string& cache_dir, PreparationReport& report,
                          const std::function<void(double)>& progress, SeedCheckpointing* ck,
                          std::chrono::steady_clock::time_point t0) {
  const std::int64_t steps = std::llround(s.prep_duration / s.dt);
  const std::int64_t per_progress = std::max<std::int64_t>(1, std::llround(1.0 / s.dt));
  while (done < steps) {
    std::int64_t n = std::min(per_progress - done % per_progress, steps - done);
    if (ck) n = ck->until_poll(SeedCheckpointing::Prep, done, n);
    sim.advance(n);
    done += n;
    if (progress && (done % per_progress == 0 || done == steps)) progress(sim.time());
    if (!ck) continue;
    // The phase's end is a boundary too: a stop there checkpoints the whole elastic phase (the
    // resumed seed then only writes the cache and starts the run), so that a short phase cannot
    // run past a stop request.
    const bool stop = ck->stop_now(SeedCheckpointing::Prep, done);
    if (stop || (done < steps && ck->due(done))) {
      ByteWriter w = ck->begin(SeedCheckpointing::Prep);
      w.put(done);
      save_report(w, report);
      save(w, start);
      sim.save(w);
      ck->write(w, done);
      if (stop) ck->interrupted(sim.time());
    }
  }
  System out = sim.system();
  report.msd = grain_msd(out, start);
  report.fluid = report.msd > s.core * s.core;
  fill_report(report, out);
  const std::string cached = cache_entry_path(cache_dir, report.key);
  if (!cached.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(cache_dir, ec);
    if (ec) throw IoError(cache_dir + ": cannot create the cache directory (" + ec.message() + ")");
    write_cache_entry(cached, out,
                      {{"prep_key", report.key},
                       {"Time", "0"},
                       {"msd", exact(report.msd)},
                       {"fluid", report.fluid ? "T" : "F"}});
  }
  report.wall += seconds_since(t0);
  return out;
}

}  // namespace

System prepare_seed(const Scene& s, const PreparationSetup& p, PreparationReport& report) {
  const auto t0 = std::chrono::steady_clock::now();
  report.key = preparation_key(s, p.seed, p.threads);
  System sys = make_system(s);
  sys.grain_law.mu = sys.intruder_law.mu = 0.0;  // the elastic phase
  sys.external_force = 0.0;
  const std::string cached = cache_entry_path(p.cache_dir, report.key);
  if (!cached.empty() && std::filesystem::exists(cached)) {
    StateInfo info;
    std::string why;
    System from_cache = sys;
    if (read_cache_entry(cached, report.key, s.grain_count(), from_cache, info, why)) {
      report.from_cache = true;
      report.msd = std::strtod(info.at("msd").c_str(), nullptr);
      report.fluid = info.at("fluid") == "T";
      fill_report(report, from_cache);
      report.wall = seconds_since(t0);
      return from_cache;
    }
    // A damaged entry (or the same hash for other parameters): recomputed and overwritten.
    const std::string line = cached + ": prepared state not used (" + why + "); recomputing it";
    if (p.warn)
      p.warn(line);
    else
      std::fprintf(stderr, "[intrudermd] %s\n", line.c_str());
  }
  if (p.checkpoints) {
    // A large placement takes seconds: a stop during it leaves nothing worth a checkpoint (the
    // placement is a function of the seed), so the seed starts afresh on --resume.
    try {
      place_random(sys, s.grain_count(), p.seed, s.placement_distance, [] { return stop_requested(); });
    } catch (const Interrupted& e) {
      const int sig = stop_signal();
      char seen[80] = "";
      if (sig)
        std::snprintf(seen, sizeof seen, " (signal %d, seen %.3f s after it)", sig,
                      seconds_since_stop_request());
      throw Interrupted("seed " + std::to_string(p.checkpoints->index) + " " + e.what() + seen +
                        "; nothing to checkpoint: it starts afresh on --resume");
    }
  } else {
    place_random(sys, s.grain_count(), p.seed, s.placement_distance);
  }
  assign_equal_speeds(sys, s.initial_speed, p.seed);
  const Grains start = sys.grains;
  Simulation sim(std::move(sys), step_params(s, p.seed, p.threads, false));
  sim.set_time_origin(-s.prep_duration);
  return finish_preparation(s, sim, start, 0, p.cache_dir, report, p.progress, p.checkpoints, t0);
}

System resume_preparation(const Scene& s, const PreparationSetup& p, ByteReader& saved,
                          PreparationReport& report, const std::function<void(double)>& restored) {
  const auto t0 = std::chrono::steady_clock::now();
  const auto done = saved.get<std::int64_t>();
  load_report(saved, report);
  Grains start;
  load(saved, start);
  Simulation sim = Simulation::restore(saved, step_params(s, p.seed, p.threads, false));
  if (restored) restored(sim.time());
  p.checkpoints->last_step = done;
  return finish_preparation(s, sim, start, done, p.cache_dir, report, p.progress, p.checkpoints, t0);
}

System prepare(const Scene& s, std::uint32_t seed, int threads, const std::string& cache_dir,
               PreparationReport& report, const std::function<void(double)>& progress) {
  return prepare_seed(s, {seed, threads, cache_dir, progress, nullptr, {}}, report);
}

std::string seed_path(const std::string& dir, std::size_t index, const std::string& suffix) {
  char name[64];
  std::snprintf(name, sizeof name, "seed_%03zu", index);
  return (std::filesystem::path(dir) / name).string() + suffix;
}

SeedResult run_seed(const Scene& s, std::size_t index, const SeedOutput& out) {
  return SeedRun(s, index, out).run();
}

}  // namespace imd
