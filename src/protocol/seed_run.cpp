#include "intrudermd/protocol/seed_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <utility>
#include <vector>

#include "intrudermd/engine/books_check.hpp"
#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/protocol/preparation.hpp"
#include "intrudermd/protocol/run_inputs.hpp"

namespace imd {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

SeedRun::SeedRun(const Scene& s, std::size_t index, const SeedOutput& out)
    : scene_(s),
      index_(index),
      out_(out),
      booked_(s.books != 0),
      per_row_(std::llround(s.series_interval / s.dt)),
      total_(std::llround(s.duration / s.dt)),
      // Frames every snapshot_interval exactly (the scene check makes it a whole number of steps).
      per_frame_(s.snapshot_interval > 0.0
                     ? std::max<std::int64_t>(1, std::llround(s.snapshot_interval / s.dt))
                     : 0) {
  result_.index = index;
  result_.seed = derive_seed(static_cast<std::uint64_t>(s.base_seed), index);
  ck_.path = path(".ckpt");
  ck_.index = index;
  ck_.fingerprint = to_toml(s) + "\nindex=" + std::to_string(index) +
                    " threads=" + std::to_string(out.threads) + " init=" + out.init;
  ck_.every_steps =
      out.checkpoint_every > 0.0 ? std::max<std::int64_t>(1, std::llround(out.checkpoint_every / s.dt)) : 0;
  ck_.every_wall = out.checkpoint_wall;
  ck_.stop_prep = out.stop_after_prep_steps;
  ck_.stop_run = out.stop_after_run_steps;
}

SeedResult SeedRun::run() {
  if (std::optional<SeedResult> done = finished_result()) return std::move(*done);
  start();
  try {
    if (!resumed_run_) record_time_zero();
    while (state_.done < total_) {
      advance_chunk();
      if (state_.done == total_) break;
      poll();
    }
  } catch (const Interrupted&) { throw; } catch (...) {
    series_->abandon();
    if (structure_) structure_->abandon();
    write_failed_state(path("_failed.xyz"), sim_->system(), sim_->time());
    throw;
  }
  return finish();
}

// --resume of a seed that finished: its result is read back, not run again.
std::optional<SeedResult> SeedRun::finished_result() const {
  const std::string file = path(".result");
  if (!out_.resume || !std::filesystem::exists(file)) return std::nullopt;
  SeedResult done = read_seed_result(file);
  if (done.index != index_ || done.seed != result_.seed)
    throw CheckpointError(file + ": the result of another seed (index " + std::to_string(done.index) + ")");
  return done;
}

void SeedRun::start() {
  ByteReader saved;
  const std::uint32_t phase = open_checkpoint(saved);
  if (phase == SeedCheckpointing::Run) {
    restore_run(saved);
    return;
  }
  System sys = phase == SeedCheckpointing::Prep ? resume_elastic_phase(saved) : initial_state();
  wall_start_ = std::chrono::steady_clock::now();
  switch_on(std::move(sys));
  ck_.last_step = 0;  // production steps count from here
  series_.emplace(path(".csv"));
  if (StructureRecorder::wanted(scene_)) structure_.emplace(scene_, total_, out_.dir, index_, sim_->system());
  trajectory_.emplace(SeedTrajectory::create(path("_traj.xyz"), per_frame_, result_.seed));
  if (scene_.cloud_interval > 0.0) cloud_.emplace(scene_);
}

// The phase of the seed's newest usable checkpoint, its payload in `saved` read past the phase and
// the fingerprint; 0 when there is none to resume from.
std::uint32_t SeedRun::open_checkpoint(ByteReader& saved) const {
  std::string refused;
  if (!out_.resume || !read_latest_checkpoint(ck_.path, "seed", saved, refused)) return 0;
  if (!refused.empty()) warn("seed " + std::to_string(index_) + ": " + refused);
  const auto phase = saved.get<std::uint32_t>();
  std::string fingerprint;
  saved.get(fingerprint);
  if (fingerprint != ck_.fingerprint)
    saved.fail(
        "it belongs to another scene, seed or thread count; remove it or resume with the scene, "
        "--threads and --init it was made with");
  if (phase != SeedCheckpointing::Prep && phase != SeedCheckpointing::Run) saved.fail("unknown phase");
  return phase;
}

PreparationSetup SeedRun::preparation_setup() {
  return {result_.seed, out_.threads, out_.cache, out_.progress, &ck_, out_.warn};
}

// The t = 0 state of a seed started afresh: prepared (or found in the cache), or the --init state.
System SeedRun::initial_state() {
  if (out_.init.empty()) {
    started_at(-scene_.prep_duration);
    return prepare_seed(scene_, preparation_setup(), result_.prep);
  }
  System sys = out_.init_state ? *out_.init_state : read_initial_state(scene_, out_.init);
  fill_report(result_.prep, sys);
  started_at(0.0);
  return sys;
}

System SeedRun::resume_elastic_phase(ByteReader& saved) {
  return resume_preparation(scene_, preparation_setup(), saved, result_.prep, [this](double t) {
    started_at(t);
    if (!out_.log) return;
    // A kill after this checkpoint: the production rows already written are redone.
    const std::string reached = last_series_time(path(".csv"));
    const std::string lost = reached.empty()
                                 ? std::string()
                                 : "; the production run had reached t = " + reached + " and is redone";
    out_.log("seed " + std::to_string(index_) + ": resumed the elastic phase at t = " + std::to_string(t) +
             lost);
  });
}

// The production run continued from its checkpoint: the simulation, the sums of the steady
// window, the series (cut back to the checkpoint) and the trajectory (likewise).
void SeedRun::restore_run(ByteReader& saved) {
  resumed_run_ = true;
  load_report(saved, result_.prep);
  saved.get(state_);
  std::vector<SeriesRow> rows;
  saved.get(rows);
  saved.get(result_.books);
  const auto csv_bytes = saved.get<std::uint64_t>();
  if (StructureRecorder::wanted(scene_)) structure_.emplace(scene_, total_, out_.dir, index_, saved);
  if (scene_.cloud_interval > 0.0) {
    cloud_.emplace(scene_);
    cloud_->load(saved);
  }
  sim_.emplace(Simulation::restore(saved, step_params(scene_, result_.seed, out_.threads, true)));
  started_at(sim_->time());
  std::string redone;
  series_.emplace(path(".csv"), std::move(rows), csv_bytes, sim_->time(), redone);
  note("seed " + std::to_string(index_) + ": " + redone);
  ck_.last_step = state_.done;
  wall_start_ = std::chrono::steady_clock::now();
  std::string cut;
  trajectory_.emplace(SeedTrajectory::resume(path("_traj.xyz"), per_frame_, result_.seed, state_.done, cut));
  if (!cut.empty()) note("seed " + std::to_string(index_) + ": " + cut);
}

void SeedRun::switch_on(System sys) {
  // t = 0: Maxwellian spins at the current translational temperature, then friction, noise and
  // force on (docs/model.md, step 4).
  sys.grain_law.mu = scene_.mu;
  sys.intruder_law.mu = sys.intruder.present ? scene_.mu : 0.0;
  sys.external_force = sys.intruder.present ? scene_.force : 0.0;
  if (out_.init.empty()) assign_maxwell_spins(sys, result_.prep.temperature, result_.seed);
  sim_.emplace(std::move(sys), step_params(scene_, result_.seed, out_.threads, true));
  // Transverse displacement in the grains' centre-of-mass frame: the kicks make the grains'
  // total momentum random-walk, and the whole packing (intruder with it) drifts sideways;
  // measured in the lab frame that drift grows as t^(3/2) and swamps the intruder's own diffusion.
  const System& y = sim_->system();
  state_.com0 = grain_com_position(y);
  state_.start = y.intruder.present ? y.intruder.unwrapped(y.box.L) : Vec3{};
}

// t = 0: the first row and frame. It is a boundary too: a stop that came during the preparation
// (or its cache read) is honoured before the run's first chunk of steps.
void SeedRun::record_time_zero() {
  record_row();
  if (structure_) structure_->record(sim_->system(), sim_->time(), state_.done);
  trajectory_->record(sim_->system(), sim_->time(), state_.done);
  if (cloud_) cloud_->record(*sim_, state_.done);
  if (ck_.stop_now(SeedCheckpointing::Run, 0) && total_ > 0) stop_with_checkpoint();
}

// One chunk of steps (SeedCheckpointing::until_poll), cut at the next series row, structure
// sample, frame and cloud sample.
void SeedRun::advance_chunk() {
  std::int64_t to_row = per_row_ - state_.done % per_row_;
  if (structure_) to_row = structure_->steps_to_sample(state_.done, to_row);  // the nearer of the two
  const std::int64_t to_frame = trajectory_->steps_to_frame(state_.done, to_row);
  const std::int64_t to_sample = cloud_ ? cloud_->steps_to_sample(state_.done) : to_row;
  const std::int64_t n = ck_.until_poll(SeedCheckpointing::Run, state_.done,
                                        std::min({to_row, to_frame, to_sample, total_ - state_.done}));
  sim_->advance(n);
  state_.done += n;
  const bool row_due = state_.done % per_row_ == 0 || state_.done == total_;
  if (row_due) record_row();
  if (structure_) structure_->record(sim_->system(), sim_->time(), state_.done);
  trajectory_->record(sim_->system(), sim_->time(), state_.done);
  if (cloud_) cloud_->record(*sim_, state_.done);
  if (row_due && out_.progress) out_.progress(sim_->time());
}

// The series row of the state now; the books checked (the row that fails them is written first,
// for the diagnosis); the steady window's sums.
void SeedRun::record_row() {
  const SeriesRow row = measure_series_row(*sim_, state_.com0, state_.start, booked_);
  if (!std::isfinite(row.energy))
    throw SimulationError("seed " + std::to_string(index_) +
                          ": total energy is not finite at t = " + std::to_string(row.t));
  BooksCheck books;
  if (booked_) {
    books = check_books(*sim_, row.energy, scene_.books_tolerance);
    result_.books.add(books);
  }
  series_->append(row);
  if (booked_) enforce_books(*sim_, books, "seed " + std::to_string(index_));
  if (row.t >= scene_.steady_start - 1e-9) {
    state_.vs_sum += row.vx;
    state_.T_sum += row.T_trans;
    state_.a2_sum += sonine_a2(sim_->system());
    ++state_.n_steady;
  }
}

// Between chunks: a stop asked for checkpoints and ends the seed; otherwise a checkpoint is
// written when one is due.
void SeedRun::poll() {
  if (ck_.stop_now(SeedCheckpointing::Run, state_.done)) stop_with_checkpoint();
  if (ck_.due(state_.done)) checkpoint();
}

void SeedRun::checkpoint() {
  ByteWriter w = ck_.begin(SeedCheckpointing::Run);
  save_report(w, result_.prep);
  RunState now = state_;
  now.wall_before += seconds_since(wall_start_);
  w.put(now);
  w.put(series_->rows());
  w.put(result_.books);
  w.put<std::uint64_t>(series_->bytes());
  if (structure_) structure_->save(w);
  if (cloud_) cloud_->save(w);
  sim_->save(w);
  ck_.write(w, state_.done);
}

void SeedRun::stop_with_checkpoint() {
  checkpoint();
  series_->close();
  if (structure_) structure_->close();
  ck_.interrupted(sim_->time());
}

// The end of the run: the files closed, the result summed up and written with the final state and
// the field; the checkpoint goes last, once the result file stands.
SeedResult SeedRun::finish() {
  series_->close();
  if (structure_) structure_->close();
  trajectory_->close();
  SeedResult& r = result_;
  const System& cur = sim_->system();
  r.rows = series_->take_rows();
  r.wall = state_.wall_before + seconds_since(wall_start_);
  r.particle_steps = static_cast<double>(total_) * (cur.grains.size() + (cur.intruder.present ? 1 : 0));
  r.guard = sim_->guard_stats();
  r.timers = sim_->timers();
  r.builds = sim_->neighbours().builds;
  r.dangerous = sim_->neighbours().dangerous;
  r.vs = state_.n_steady ? state_.vs_sum / state_.n_steady : 0.0;
  r.T_s = state_.n_steady ? state_.T_sum / state_.n_steady : 0.0;
  r.a2 = state_.n_steady ? state_.a2_sum / state_.n_steady : 0.0;

  write_final_state(path("_final.xyz"), cur, sim_->time(), r.seed);
  // The velocity field around the intruder (the paper's Fig. 1) in the grains' centre-of-mass
  // frame: the lab frame drifts with the momentum F t the force has fed in, which at large F
  // exceeds the thermal speed and would make every grain look aligned with +x.
  if (cur.intruder.present && scene_.field_radius > 0.0) {
    const Vec3 c = grain_com_velocity(cur);
    r.field = {true, sim_->time(), scene_.field_radius, c};
    write_field_file(path("_field.csv"), cur, scene_.field_radius, c);
  }
  if (cloud_) {
    cloud_->write(path("_cloud.csv"));
    r.cloud = cloud_->record();
  }
  write_seed_result(path(".result"), r);
  remove_checkpoint(ck_.path);
  return std::move(r);
}

// Progress counts from where this session starts (a resumed seed: its checkpoint).
void SeedRun::started_at(double t) const {
  if (out_.progress) out_.progress(t);
}

void SeedRun::note(const std::string& line) const {
  if (out_.log) out_.log(line);
}

void SeedRun::warn(const std::string& line) const {
  if (out_.warn)
    out_.warn(line);
  else
    std::fprintf(stderr, "[intrudermd] %s\n", line.c_str());
}

}  // namespace imd
