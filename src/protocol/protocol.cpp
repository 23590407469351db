#include "intrudermd/protocol/protocol.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <cerrno>
#include <filesystem>
#include <numbers>
#include <fstream>
#include <iterator>
#include <optional>
#include <limits>
#include <sstream>

#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/protocol/preparation.hpp"
#include "intrudermd/protocol/prepared_cache.hpp"
#include "intrudermd/io/output_file.hpp"
#include "intrudermd/base/rng.hpp"
#include "intrudermd/protocol/run_inputs.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "intrudermd/io/state_file.hpp"
#include "intrudermd/io/trajectory.hpp"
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
  p.books = s.books != 0;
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

}  // namespace

std::uint32_t derive_seed(std::uint64_t base, std::size_t index) {
  return philox_words(static_cast<std::uint32_t>(base), static_cast<std::uint32_t>(base >> 32),
                      RngPurpose::Seed, index, 0)[0];
}

std::string preparation_key(const Scene& s, std::uint32_t seed, int threads) {
  std::ostringstream o;
  o.precision(17);
  o << "v1 box=" << s.box[0] << "," << s.box[1] << "," << s.box[2] << " N=" << s.grain_count()
    << " core=" << s.core << " shell=" << s.shell << " v0=" << s.v0 << " mass=" << s.mass
    << " k=" << s.k << " dt=" << s.dt << " skin=" << s.skin << " sort=" << s.sort_every
    << " prep=" << s.prep_duration << " speed=" << s.initial_speed
    << " place=" << s.placement_distance << " seed=" << seed << " threads=" << threads;
  return o.str();
}

// Checkpoints of one seed: when they are due (simulated and wall time), stop requests, and the
// file. The payload starts with the phase and the run's fingerprint; the caller adds its state.
struct SeedCheckpointing {
  std::string path;
  std::string fingerprint;  // scene, seed index and threads: a checkpoint of another run is refused
  std::int64_t every_steps = 0;
  double every_wall = 0.0;
  std::int64_t stop_prep = -1, stop_run = -1;
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();
  std::int64_t last_step = 0;
  std::size_t index = 0;

  enum Phase : std::uint32_t { Prep = 1, Run = 2 };

  // Steps to advance before the next poll from `step` of `phase`, at most `limit`: about
  // kPollSeconds of wall time at the rate the chunks before ran, so that a stop request waits
  // that long (or one step, when a step takes longer) whatever a step costs. Every step boundary
  // is a checkpoint boundary, so the chunks' lengths do not change the trajectory.
  std::int64_t until_poll(Phase phase, std::int64_t step, std::int64_t limit) {
    const auto now = std::chrono::steady_clock::now();
    if (chunk_steps > 0) {
      const double per_step = std::chrono::duration<double>(now - chunk_start).count() / chunk_steps;
      const double fit = per_step > 0.0 ? kPollSeconds / per_step : 2.0 * pace;
      // Grows at most twofold per chunk: one fast chunk (a cache-warm step) cannot make the next
      // one long.
      pace = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::min(fit, 2.0 * pace)), 1, kMaxChunk);
    }
    std::int64_t n = std::min(limit, pace);
    const std::int64_t stop = phase == Prep ? stop_prep : stop_run;
    if (stop > step) n = std::min(n, stop - step);
    n = std::max<std::int64_t>(1, n);
    chunk_start = now;
    chunk_steps = n;
    return n;
  }
  bool stop_now(Phase phase, std::int64_t step) const {
    return stop_requested() || step == (phase == Prep ? stop_prep : stop_run);
  }
  bool due(std::int64_t step) const {
    if (every_steps > 0 && step - last_step >= every_steps) return true;
    return every_wall > 0.0 && seconds_since(last) >= every_wall;
  }
  ByteWriter begin(Phase phase) const {
    ByteWriter w;
    w.put<std::uint32_t>(phase);
    w.put(fingerprint);
    return w;
  }
  void write(const ByteWriter& w, std::int64_t step) {
    write_checkpoint(path, "seed", w.bytes());
    last = std::chrono::steady_clock::now();
    last_step = step;
  }
  [[noreturn]] void interrupted(double t) const {
    const int sig = stop_signal();
    throw Interrupted("seed " + std::to_string(index) + " stopped " +
                      (sig ? "by signal " + std::to_string(sig) : std::string("as asked")) + " at t = " +
                      std::to_string(t) + "; checkpoint " + path + " written");
  }
  static constexpr double kPollSeconds = 0.25;
  static constexpr std::int64_t kMaxChunk = std::int64_t{1} << 20;
  std::int64_t pace = 1;         // steps per chunk; the first chunk measures the rate
  std::int64_t chunk_steps = 0;  // the chunk being run (0: none yet)
  std::chrono::steady_clock::time_point chunk_start;
};

namespace {

void save_report(ByteWriter& w, const PreparationReport& r) {
  w.put(r.from_cache), w.put(r.key), w.put(r.temperature), w.put(r.a2), w.put(r.ks), w.put(r.msd);
  w.put(r.fluid), w.put(r.q6), w.put(r.solid_fraction), w.put(r.phi), w.put(r.wall);
}

void load_report(ByteReader& in, PreparationReport& r) {
  in.get(r.from_cache), in.get(r.key), in.get(r.temperature), in.get(r.a2), in.get(r.ks), in.get(r.msd);
  in.get(r.fluid), in.get(r.q6), in.get(r.solid_fraction), in.get(r.phi), in.get(r.wall);
}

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
                      {{"prep_key", report.key}, {"Time", "0"}, {"msd", exact(report.msd)},
                       {"fluid", report.fluid ? "T" : "F"}});
  }
  report.wall += seconds_since(t0);
  return out;
}

System prepare_seed(const Scene& s, std::uint32_t seed, int threads, const std::string& cache_dir,
                    PreparationReport& report, const std::function<void(double)>& progress,
                    SeedCheckpointing* ck, const std::function<void(const std::string&)>& warn) {
  const auto t0 = std::chrono::steady_clock::now();
  report.key = preparation_key(s, seed, threads);
  System sys = make_system(s);
  sys.grain_law.mu = sys.intruder_law.mu = 0.0;  // the elastic phase
  sys.external_force = 0.0;
  const std::string cached = cache_entry_path(cache_dir, report.key);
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
    if (warn) warn(line);
    else std::fprintf(stderr, "[intrudermd] %s\n", line.c_str());
  }
  if (ck) {
    // A large placement takes seconds: a stop during it leaves nothing worth a checkpoint (the
    // placement is a function of the seed), so the seed starts afresh on --resume.
    try {
      place_random(sys, s.grain_count(), seed, s.placement_distance, [] { return stop_requested(); });
    } catch (const Interrupted& e) {
      const int sig = stop_signal();
      throw Interrupted("seed " + std::to_string(ck->index) + " " + e.what() +
                        (sig ? " (signal " + std::to_string(sig) + ")" : std::string()) +
                        "; nothing to checkpoint: it starts afresh on --resume");
    }
  } else {
    place_random(sys, s.grain_count(), seed, s.placement_distance);
  }
  assign_equal_speeds(sys, s.initial_speed, seed);
  const Grains start = sys.grains;
  Simulation sim(std::move(sys), step_params(s, seed, threads, false));
  sim.set_time_origin(-s.prep_duration);
  return finish_preparation(s, sim, start, 0, cache_dir, report, progress, ck, t0);
}

// Where a resumed run stands relative to what its CSV already holds: cuts the rows written after
// the checkpoint (they are redone) and says how much simulated time that is.
std::string rewind_series(const std::string& csv, std::uint64_t bytes, double t_checkpoint) {
  const std::uint64_t size = std::filesystem::exists(csv) ? std::filesystem::file_size(csv) : 0;
  if (size < bytes)
    throw CheckpointError(csv + ": shorter (" + std::to_string(size) + " bytes) than its checkpoint says (" +
                          std::to_string(bytes) + "): the series was truncated or replaced; rerun this seed");
  std::string tail;
  {
    std::ifstream in(csv, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(bytes));
    tail.assign(std::istreambuf_iterator<char>(in), {});
  }
  std::filesystem::resize_file(csv, bytes);
  std::size_t rows = 0;
  double t_last = t_checkpoint;
  std::size_t line = 0;
  while (line < tail.size()) {
    const std::size_t end = tail.find('\n', line);
    if (end == std::string::npos) break;  // a torn last line: also cut
    t_last = std::strtod(tail.c_str() + line, nullptr);
    ++rows;
    line = end + 1;
  }
  std::ostringstream o;
  o << "resumed from its checkpoint at t = " << t_checkpoint << "; " << rows
    << " series rows written after it (up to t = " << t_last << ", " << std::max(0.0, t_last - t_checkpoint)
    << " time units) are redone";
  return o.str();
}

// The production run's own state, beyond the Simulation, for checkpoints.
struct RunState {
  std::int64_t done = 0;
  double vs_sum = 0.0, T_sum = 0.0, a2_sum = 0.0;
  long n_steady = 0;
  Vec3 com0{}, start{};
  double wall_before = 0.0;  // production wall seconds of earlier sessions
};

}  // namespace

System prepare(const Scene& s, std::uint32_t seed, int threads, const std::string& cache_dir,
               PreparationReport& report, const std::function<void(double)>& progress) {
  return prepare_seed(s, seed, threads, cache_dir, report, progress, nullptr, {});
}

std::string seed_path(const std::string& dir, std::size_t index, const std::string& suffix) {
  char name[64];
  std::snprintf(name, sizeof name, "seed_%03zu", index);
  return (std::filesystem::path(dir) / name).string() + suffix;
}

void write_seed_result(const std::string& path, const SeedResult& r) {
  ByteWriter w;
  w.put<std::uint64_t>(r.index), w.put(r.seed);
  save_report(w, r.prep);
  w.put(r.rows);
  w.put(r.vs), w.put(r.T_s), w.put(r.a2), w.put(r.wall), w.put(r.particle_steps);
  w.put(r.builds), w.put(r.dangerous), w.put(r.guard), w.put(r.timers), w.put(r.books);
  w.put(r.field.written), w.put(r.field.t), w.put(r.field.radius), w.put(r.field.lab_com_velocity);
  write_checkpoint(path, "seed-result", w.bytes());
  std::filesystem::remove(path + ".prev");
}

SeedResult read_seed_result(const std::string& path) {
  ByteReader in = read_checkpoint(path, "seed-result");
  SeedResult r;
  r.index = in.get<std::uint64_t>();
  in.get(r.seed);
  load_report(in, r.prep);
  in.get(r.rows);
  in.get(r.vs), in.get(r.T_s), in.get(r.a2), in.get(r.wall), in.get(r.particle_steps);
  in.get(r.builds), in.get(r.dangerous), in.get(r.guard), in.get(r.timers), in.get(r.books);
  // A result of an earlier version ends here (its field files carry their time in a first line).
  if (!in.done()) in.get(r.field.written), in.get(r.field.t), in.get(r.field.radius), in.get(r.field.lab_com_velocity);
  if (!in.done()) in.fail("trailing bytes");
  return r;
}

SeedResult run_seed(const Scene& s, std::size_t index, const SeedOutput& out) {
  SeedResult r;
  r.index = index;
  r.seed = derive_seed(static_cast<std::uint64_t>(s.base_seed), index);
  const std::string result_file = seed_path(out.dir, index, ".result");
  if (out.resume && std::filesystem::exists(result_file)) {
    SeedResult done = read_seed_result(result_file);
    if (done.index != index || done.seed != r.seed)
      throw CheckpointError(result_file + ": the result of another seed (index " + std::to_string(done.index) + ")");
    return done;
  }
  SeedCheckpointing ck;
  ck.path = seed_path(out.dir, index, ".ckpt");
  ck.index = index;
  ck.fingerprint = to_toml(s) + "\nindex=" + std::to_string(index) + " threads=" + std::to_string(out.threads) +
                   " init=" + out.init;
  ck.every_steps = out.checkpoint_every > 0.0 ? std::max<std::int64_t>(1, std::llround(out.checkpoint_every / s.dt)) : 0;
  ck.every_wall = out.checkpoint_wall;
  ck.stop_prep = out.stop_after_prep_steps;
  ck.stop_run = out.stop_after_run_steps;

  ByteReader saved;
  std::uint32_t phase = 0;
  if (out.resume) {
    std::string note;
    if (read_latest_checkpoint(ck.path, "seed", saved, note)) {
      if (!note.empty()) {
        const std::string line = "seed " + std::to_string(index) + ": " + note;
        if (out.warn) out.warn(line);
        else std::fprintf(stderr, "[intrudermd] %s\n", line.c_str());
      }
      phase = saved.get<std::uint32_t>();
      std::string fingerprint;
      saved.get(fingerprint);
      if (fingerprint != ck.fingerprint)
        saved.fail("it belongs to another scene, seed or thread count; remove it or resume with the scene, "
                   "--threads and --init it was made with");
      if (phase != SeedCheckpointing::Prep && phase != SeedCheckpointing::Run) saved.fail("unknown phase");
    }
  }
  // Progress counts from where this session starts (a resumed seed: its checkpoint).
  const auto report_start = [&](double t) {
    if (out.progress) out.progress(t);
  };
  // The run's time series starts afresh unless it resumes from a production checkpoint.
  const std::string csv_path = seed_path(out.dir, index, ".csv");
  const std::string stem = seed_path(out.dir, index, "");
  std::optional<Simulation> resumed;
  RunState st;
  System sys;
  if (phase == SeedCheckpointing::Prep) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto done = saved.get<std::int64_t>();
    load_report(saved, r.prep);
    Grains start;
    load(saved, start);
    Simulation sim = Simulation::restore(saved, step_params(s, r.seed, out.threads, false));
    report_start(sim.time());
    if (out.log) {
      std::string lost;
      if (std::filesystem::exists(csv_path)) {
        // A kill after this checkpoint: the production rows already written are redone.
        std::ifstream in(csv_path);
        std::string line, last;
        while (std::getline(in, line))
          if (!line.empty() && line[0] != '#' && line[0] != 't') last = line;
        if (!last.empty()) lost = "; the production run had reached t = " + last.substr(0, last.find(',')) + " and is redone";
      }
      out.log("seed " + std::to_string(index) + ": resumed the elastic phase at t = " + std::to_string(sim.time()) + lost);
    }
    ck.last_step = done;
    sys = finish_preparation(s, sim, start, done, out.cache, r.prep, out.progress, &ck, t0);
  } else if (phase == SeedCheckpointing::Run) {
    load_report(saved, r.prep);
    saved.get(st);
    saved.get(r.rows);
    saved.get(r.books);
    const auto csv_bytes = saved.get<std::uint64_t>();
    resumed.emplace(Simulation::restore(saved, step_params(s, r.seed, out.threads, true)));
    report_start(resumed->time());
    const std::string what = rewind_series(csv_path, csv_bytes, resumed->time());
    if (out.log) out.log("seed " + std::to_string(index) + ": " + what);
    ck.last_step = st.done;
  } else if (out.init.empty()) {
    report_start(-s.prep_duration);
    sys = prepare_seed(s, r.seed, out.threads, out.cache, r.prep, out.progress, &ck, out.warn);
  } else {
    sys = out.init_state ? *out.init_state : read_initial_state(s, out.init);
    fill_report(r.prep, sys);
    report_start(0.0);
  }
  const auto t0 = std::chrono::steady_clock::now();
  if (!resumed) {
    // t = 0: Maxwellian spins at the current translational temperature, then friction, noise and
    // force on (docs/model.md, step 4).
    sys.grain_law.mu = s.mu;
    sys.intruder_law.mu = sys.intruder.present ? s.mu : 0.0;
    sys.external_force = sys.intruder.present ? s.force : 0.0;
    if (out.init.empty()) assign_maxwell_spins(sys, r.prep.temperature, r.seed);
    resumed.emplace(std::move(sys), step_params(s, r.seed, out.threads, true));
    // Transverse displacement in the grains' centre-of-mass frame: the kicks make the grains'
    // total momentum random-walk, and the whole packing (intruder with it) drifts sideways;
    // measured in the lab frame that drift grows as t^(3/2) and swamps the intruder's own diffusion.
    const System& y = resumed->system();
    st.com0 = grain_com_position(y);
    st.start = y.intruder.present ? y.intruder.unwrapped(y.box.L) : Vec3{};
  }
  Simulation& sim = *resumed;
  const System& cur = sim.system();
  if (phase != SeedCheckpointing::Run) ck.last_step = 0;  // production steps count from here

  std::optional<OutputStream> csv;
  csv.emplace(csv_path, phase == SeedCheckpointing::Run);
  // The header is the first line; the frame and the units are in run.json (file_notes.cpp).
  if (phase != SeedCheckpointing::Run) csv->print("t,V_x,V_y,V_z,dy,dz,T_trans,T_rot,E_total,E_residual\n");

  const std::int64_t per_row = std::llround(s.series_interval / s.dt);
  const std::int64_t total = std::llround(s.duration / s.dt);
  // Frames every snapshot_interval exactly (the scene check makes it a whole number of steps).
  const std::int64_t per_snap =
      s.snapshot_interval > 0.0 ? std::max<std::int64_t>(1, std::llround(s.snapshot_interval / s.dt)) : 0;
  std::optional<Trajectory> trajectory;
  if (per_snap > 0) {
    const std::string path = stem + "_traj.xyz";
    if (phase == SeedCheckpointing::Run) {
      std::string note;
      trajectory.emplace(Trajectory::resume(path, st.done, static_cast<std::size_t>(st.done / per_snap) + 1, note));
      if (!note.empty() && out.log) out.log("seed " + std::to_string(index) + ": " + note);
    } else {
      trajectory.emplace(Trajectory::create(path));
    }
  }
  auto record = [&]() {
    const System& y = sim.system();
    SeriesRow row{};
    row.t = sim.time();
    if (y.intruder.present) {
      const Vec3 v = intruder_relative_velocity(y);
      const Vec3 p = y.intruder.unwrapped(y.box.L);
      row.vx = v[0], row.vy = v[1], row.vz = v[2];
      const Vec3 com = grain_com_position(y);
      row.dy = (p[1] - st.start[1]) - (com[1] - st.com0[1]);
      row.dz = (p[2] - st.start[2]) - (com[2] - st.com0[2]);
    }
    const GrainTemperature T = grain_temperature(y);
    row.T_trans = T.translational, row.T_rot = T.rotational;
    row.energy = sim.total_energy();
    // Without books (integration.books = 0) there is no residual: the column says nan.
    const bool booked = s.books != 0;
    row.residual = booked ? sim.books().residual(row.energy) : std::numeric_limits<double>::quiet_NaN();
    if (!std::isfinite(row.energy))
      throw SimulationError("seed " + std::to_string(index) + ": total energy is not finite at t = " + std::to_string(row.t));
    BooksCheck books;
    if (booked) {
      books = check_books(sim, row.energy, s.books_tolerance);
      r.books.add(books);
    }
    csv->print("%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.12g,%.6g\n", exact_number(row.t).c_str(), row.vx, row.vy,
               row.vz, row.dy, row.dz, row.T_trans, row.T_rot, row.energy, row.residual);
    csv->flush();
    if (booked) enforce_books(sim, books, "seed " + std::to_string(index));
    if (row.t >= s.steady_start - 1e-9) {
      st.vs_sum += row.vx;
      st.T_sum += row.T_trans;
      st.a2_sum += sonine_a2(y);
      ++st.n_steady;
    }
    r.rows.push_back(row);
  };
  auto checkpoint = [&]() {
    ByteWriter w = ck.begin(SeedCheckpointing::Run);
    save_report(w, r.prep);
    RunState now = st;
    now.wall_before += seconds_since(t0);
    w.put(now);
    w.put(r.rows);
    w.put(r.books);
    w.put<std::uint64_t>(static_cast<std::uint64_t>(csv->tell()));
    sim.save(w);
    ck.write(w, st.done);
  };
  auto frame = [&]() {
    if (trajectory && st.done % per_snap == 0)
      trajectory->write(sim.system(), sim.time(), st.done, {{"seed", std::to_string(r.seed)}});
  };
  try {
    if (phase != SeedCheckpointing::Run) {
      record();
      frame();
      // t = 0 is a boundary: a stop that came during the preparation (or its cache read) is
      // honoured before the run's first chunk of steps.
      if (ck.stop_now(SeedCheckpointing::Run, 0) && total > 0) {
        checkpoint();
        csv->close();
        ck.interrupted(sim.time());
      }
    }
    while (st.done < total) {
      const std::int64_t to_row = per_row - st.done % per_row;
      const std::int64_t to_frame = per_snap > 0 ? per_snap - st.done % per_snap : to_row;
      const std::int64_t n =
          ck.until_poll(SeedCheckpointing::Run, st.done, std::min({to_row, to_frame, total - st.done}));
      sim.advance(n);
      st.done += n;
      const bool row_due = st.done % per_row == 0 || st.done == total;
      if (row_due) record();
      frame();
      if (row_due && out.progress) out.progress(sim.time());
      if (st.done == total) break;
      const bool stop = ck.stop_now(SeedCheckpointing::Run, st.done);
      if (stop || ck.due(st.done)) {
        checkpoint();
        if (stop) {
          csv->close();
          ck.interrupted(sim.time());
        }
      }
    }
  } catch (const Interrupted&) {
    throw;
  } catch (...) {
    csv.reset();
    // Keep what the failing run reached, for diagnosis; a failure to write it (the disk that
    // made the run fail may be full) must not hide the first failure.
    try {
      write_state(stem + "_failed.xyz", sim.system(), {{"Time", exact_number(sim.time())}});
    } catch (const std::exception&) {
    }
    throw;
  }
  csv->close();
  if (trajectory) trajectory->close();
  r.wall = st.wall_before + seconds_since(t0);
  r.particle_steps = static_cast<double>(total) * (cur.grains.size() + (cur.intruder.present ? 1 : 0));
  r.guard = sim.guard_stats();
  r.timers = sim.timers();
  r.builds = sim.neighbours().builds;
  r.dangerous = sim.neighbours().dangerous;
  r.vs = st.n_steady ? st.vs_sum / st.n_steady : 0.0;
  r.T_s = st.n_steady ? st.T_sum / st.n_steady : 0.0;
  r.a2 = st.n_steady ? st.a2_sum / st.n_steady : 0.0;

  write_state(stem + "_final.xyz", sim.system(), {{"Time", exact_number(sim.time())}, {"seed", std::to_string(r.seed)}});
  // The velocity field around the intruder (the paper's Fig. 1) in the grains' centre-of-mass
  // frame: the lab frame drifts with the momentum F t the force has fed in, which at large F
  // exceeds the thermal speed and would make every grain look aligned with +x.
  if (cur.intruder.present && s.field_radius > 0.0) {
    const Vec3 c = grain_com_velocity(cur);
    // The header is the first line; the time, the radius and the lab COM velocity subtracted go to
    // run.json through the seed's result.
    r.field = {true, sim.time(), s.field_radius, c};
    std::string text = "id,rx,ry,rz,vx,vy,vz,aligned\n";
    const Grains& g = cur.grains;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const double rx = cur.box.min_image(g.x[i] - cur.intruder.x[0], 0);
      const double ry = cur.box.min_image(g.y[i] - cur.intruder.x[1], 1);
      const double rz = cur.box.min_image(g.z[i] - cur.intruder.x[2], 2);
      if (rx * rx + ry * ry + rz * rz > s.field_radius * s.field_radius) continue;
      const double ux = g.vx[i] - c[0], uy = g.vy[i] - c[1], uz = g.vz[i] - c[2];
      const double v = std::sqrt(ux * ux + uy * uy + uz * uz);
      const bool aligned = v > 0.0 && ux / v > std::cos(0.2 * std::numbers::pi);
      text += format_text("%u,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d\n", g.id[i], rx, ry, rz, ux, uy, uz, aligned ? 1 : 0);
    }
    write_file_atomically(stem + "_field.csv", text);
  }
  write_seed_result(result_file, r);
  remove_checkpoint(ck.path);
  return r;
}

}  // namespace imd
