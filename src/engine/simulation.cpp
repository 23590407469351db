#include "intrudermd/engine/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/base/parallel.hpp"
#include "intrudermd/integrate/integrator.hpp"
#include "intrudermd/noise/noise.hpp"
#include "intrudermd/observables/observables.hpp"

namespace imd {

namespace {

// The guard sub-steps (Adapt) or stops (Check) a step whose rate x dt is above this.
bool guard_takes_up(const StepParams& p, double rate_dt) {
  return rate_dt > (p.guard == Guard::Adapt ? 1.0 : 1.5);
}

}  // namespace

Features features_of(const System& sys, const StepParams& p) {
  Features f;
  f.intruder = sys.intruder.present;
  f.friction = kernel_for(sys).friction;
  f.noise = p.xi > 0.0 && p.n_kick > 0;
  f.guard = p.guard != Guard::None;
  f.books = p.books;
  return f;
}

Simulation::Simulation(System sys, const StepParams& p) : sys_(std::move(sys)) { reconfigure(p); }

void Simulation::reconfigure(const StepParams& p) {
  if (!(p.dt > 0.0)) throw InputError("time step dt must be > 0");
  p_ = p;
  threads_ = p.threads > 0 ? p.threads : omp_get_max_threads();
  features_ = features_of(sys_, p_);
  nl_.skin = p.skin;
  nl_.sort_every = p.sort_every;
  nl_.build(sys_, threads_);
  pruned_.skin = p.prune_skin;
  pruned_.invalidate();
  // The guard's rates whatever the guard: the first step's guard reads them.
  Kernel first = features_.kernel();
  first.guarded = true;
  evaluate_forces(first);
  check_tally(step_);
  vmax2_ = 0.0;
  for (std::size_t i = 0; i < sys_.grains.size(); ++i) {
    const Grains& g = sys_.grains;
    vmax2_ = std::max(vmax2_, g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i]);
  }
  books_ = EnergyBooks{};
  books_.initial = total_energy();
}

void Simulation::evaluate_forces(Kernel k) {
  ScopedPhase timer(timers_, Phase::Force);
  tally_ = compute_forces(sys_, nl_, buf_, threads_, k, &pruned_);
}

double Simulation::guard_rate() const { return guard_rate(vmax2_, sys_.intruder.v); }

double Simulation::guard_rate(double vmax2, const Vec3& v) const {
  // Contacts: their closing rate and stiffness. Pairs not yet in contact: their gap to the core
  // is at least the shell's thickness, closed at no more than twice the fastest grain's speed
  // (the intruder's speed plus it, for its pairs).
  const double vmax = std::sqrt(vmax2);
  double enter = 2.0 * vmax / (sys_.grain_law.shell - sys_.grain_law.core);
  if (sys_.intruder.present) {
    const double vi = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    enter = std::max(enter, (vi + vmax) / (sys_.intruder_law.shell - sys_.intruder_law.core));
  }
  return std::max(
      {tally_.closing / p_.gap_fraction, enter / p_.entry_fraction, std::sqrt(tally_.omega2) / p_.omega_dt});
}

void Simulation::check_rate(double rate_dt) const {
  if (rate_dt <= 1.5) return;
  std::ostringstream msg;
  msg.precision(4);
  msg << "at step " << step_ << " (t = " << time()
      << ") a contact is too fast or too stiff for the fixed time step " << p_.dt
      << ": it needs dt <= " << p_.dt / rate_dt << " (closing rate " << tally_.closing
      << ", contact frequency " << std::sqrt(tally_.omega2) << ", fastest grain " << std::sqrt(vmax2_)
      << "); impacts this fast leave with wrong speeds without crossing a core. "
      << "Use integration.guard = 2 (adaptive sub-steps) or a smaller dt";
  throw SimulationError(msg.str());
}

void Simulation::check_tally(std::int64_t step) const {
  const Overlap& o = tally_.overlap;
  if (!o.found) return;
  const Grains& g = sys_.grains;
  const bool with_intruder = o.j == std::numeric_limits<std::uint32_t>::max();
  const std::uint32_t i = o.i;
  Vec3 vj{}, xj{};
  if (with_intruder) {
    vj = sys_.intruder.v;
    xj = sys_.intruder.x;
  } else {
    vj = {g.vx[o.j], g.vy[o.j], g.vz[o.j]};
    xj = {g.x[o.j], g.y[o.j], g.z[o.j]};
  }
  const Vec3 dv{g.vx[i] - vj[0], g.vy[i] - vj[1], g.vz[i] - vj[2]};
  const Vec3 dx{sys_.box.min_image(g.x[i] - xj[0], 0), sys_.box.min_image(g.y[i] - xj[1], 1),
                sys_.box.min_image(g.z[i] - xj[2], 2)};
  const double speed = std::sqrt(dv[0] * dv[0] + dv[1] * dv[1] + dv[2] * dv[2]);
  const double approach = -(dv[0] * dx[0] + dv[1] * dx[1] + dv[2] * dx[2]) / o.r;
  std::ostringstream msg;
  msg.precision(6);
  msg << "core overlap at step " << step << " (t = " << time_origin_ + step * p_.dt << "): grain " << g.id[i]
      << " and "
      << (with_intruder ? "the intruder (id " + std::to_string(sys_.intruder.id) + ")"
                        : "grain " + std::to_string(g.id[o.j]))
      << " at distance " << o.r << " < core " << o.core << ", relative speed " << speed << " (closing "
      << approach << "); the time step " << p_.dt << " is too large for this impact";
  throw SimulationError(msg.str());
}

double Simulation::kick_and_drift(double h, NeighbourList::Displacement& moved) {
  // Each grain's drift needs only its own velocity, so each thread kicks and drifts its own
  // grains with no barrier between: one region, the bits of half_kick and then drift.
  const Kernel kernel = features_.kernel();
  Grains& g = sys_.grains;
  double* ledger = ledger_array();
  if (parts_.size() < static_cast<std::size_t>(threads_)) parts_.resize(threads_);
  int team = 1;
  on_threads(threads_, [&](const int t, const int nt) {
    const Range r = static_chunk(g.size(), t, nt);
    parts_[t].kick = half_kick_chunk(g, buf_, kernel, h, r, LedgerPart::Open, ledger);
    parts_[t].moved = drift_chunk(g, h, nl_, r);
    if (t == 0) team = nt;
  });
  double power = combined_kicks(parts_, team).power_close;
  intruder_half_kick(sys_, buf_, kernel, h, power);  // as half_kick books it
  if (books_friction()) books_.dissipated -= 0.5 * h * power;
  moved = combined_moves(parts_, team);
  if (ledger != nullptr) snapshot_intruder(sys_, ledger_);
  return drift_intruder(sys_, h);
}

void Simulation::open_step(double h, bool kicked) {
  double dx_intruder;
  NeighbourList::Displacement moved;
  {
    ScopedPhase timer(timers_, Phase::Integrate);
    if (!kicked && nl_.x0.size() == sys_.grains.size()) {
      dx_intruder = kick_and_drift(h, moved);
    } else if (!kicked) {  // no build yet for these grains: the drift asks for one
      const BookedKick k =
          half_kick(sys_, buf_, features_.kernel(), h, threads_, LedgerPart::Open, ledger_array());
      if (books_friction()) books_.dissipated -= k.friction_work;
      if (ledger_on()) snapshot_intruder(sys_, ledger_);
      dx_intruder = drift(sys_, h, threads_, nl_, moved);
    } else if (drifted_) {  // close_and_open drifted this step already
      moved = drifted_moved_;
      dx_intruder = drifted_dx_;
      drifted_ = false;
    } else {
      if (ledger_on()) snapshot_intruder(sys_, ledger_);
      dx_intruder = drift(sys_, h, threads_, nl_, moved);  // measures the rebuild criterion too
    }
  }
  if (features_.intruder) books_.external_work += sys_.external_force * dx_intruder;
  {
    ScopedPhase timer(timers_, Phase::Neighbour);
    if (nl_.needs_rebuild(sys_, moved)) {
      // The ledger's opening terms are in storage order: a re-sort of the grains carries them.
      nl_.build(sys_, threads_, ledger_on() ? &ledger_.opening : nullptr);
    }
    if (pruned_.skin > 0.0) {
      pruned_.moved_by(std::sqrt(moved.step2));
      if (!pruned_.usable(nl_, threads_)) pruned_.prune(sys_, nl_, threads_);
    }
  }
  evaluate_forces(features_.kernel());
  check_tally(step_ + 1);
}

double Simulation::close_step(double h, bool look) {
  ScopedPhase timer(timers_, Phase::Integrate);
  const BookedKick k = half_kick(sys_, buf_, features_.kernel(), h, threads_,
                                 look ? LedgerPart::Close : LedgerPart::None, ledger_array());
  if (books_friction()) books_.dissipated -= k.friction_work;
  vmax2_ = k.vmax2;
  return k.work_most;
}

Simulation::Next Simulation::next_after_kicks(double vmax2, const Vec3& intruder_v, double& rate_dt) const {
  if (features_.guard) {
    rate_dt = guard_rate(vmax2, intruder_v) * p_.dt;
    if (guard_takes_up(p_, rate_dt)) return Next::TakeBack;
  }
  return nl_.x0.size() == sys_.grains.size() ? Next::Drift : Next::Open;
}

bool Simulation::close_and_open(double h, double& rate_dt, double weight) {
  ScopedPhase timer(timers_, Phase::Integrate);
  const Kernel kernel = features_.kernel();
  Grains& g = sys_.grains;
  const std::size_t n = g.size();
  // The guard's verdict needs the intruder's speed after its closing kick, which comes after the
  // region (its power joins the grains' sum there): the same bits, computed ahead.
  const Vec3 intruder_v =
      sys_.intruder.present ? intruder_velocity_after_half_kick(sys_.intruder, h) : sys_.intruder.v;
  double* ledger = ledger_array();
  // The closing kick looks only on a ledger step; the opening one always leaves its terms.
  const LedgerPart look = weight > 0.0 ? LedgerPart::CloseOpen : LedgerPart::Open;
  if (parts_.size() < static_cast<std::size_t>(threads_)) parts_.resize(threads_);
  // One region: the joined kicks, with the ledger's closing and opening terms where it is kept;
  // the threads' largest speeds combined (one barrier), from which every thread reads the same
  // verdict; then the opening kick taken back, or the next step's drift with its displacement
  // check, each thread on its own grains. Each grain gets the bits of the separate passes
  // (joined_kicks_chunk, drift_chunk).
  Next next = Next::Open;
  int team = 1;
  double verdict_rate = rate_dt;
  on_threads(threads_, [&](const int t, const int nt) {
    const Range r = static_chunk(n, t, nt);
    parts_[t].kick = joined_kicks_chunk(g, buf_, kernel, h, h, r, look, ledger);
    if (nt > 1) {
#pragma omp barrier
    }
    double rate = rate_dt;
    const Next mine = next_after_kicks(combined_kicks(parts_, nt).vmax2, intruder_v, rate);
    if (mine == Next::TakeBack) unkick_chunk(g, kernel, h, r);
    if (mine == Next::Drift) parts_[t].moved = drift_chunk(g, h, nl_, r);
    if (t == 0) next = mine, team = nt, verdict_rate = rate;
  });
  const JoinedKick k = combined_kicks(parts_, team);
  if (weight > 0.0) books_.guarded_turnover += weight * turnover_of(k.work_most, sys_, ledger_);
  double close = k.power_close, open = k.power_open;
  intruder_half_kick(sys_, buf_, kernel, h, close);
  if (books_friction()) books_.dissipated -= 0.5 * h * close;
  vmax2_ = k.vmax2;
  // The velocities are those at the end of the step here (the intruder's too), as the guard reads
  // them after a plain closing kick. A next step the guard takes up (sub-steps, or stops with
  // guard 1) starts from the grains' opening kick taken back (advance() says why).
  if (features_.guard) rate_dt = verdict_rate;
  if (next == Next::TakeBack) return false;
  intruder_half_kick(sys_, buf_, kernel, h, open);
  if (books_friction()) books_.dissipated -= 0.5 * h * open;
  if (next == Next::Drift) {
    if (ledger != nullptr) snapshot_intruder(sys_, ledger_);
    drifted_moved_ = combined_moves(parts_, team);
    drifted_dx_ = drift_intruder(sys_, h);
    drifted_ = true;
  }
  return true;
}

double Simulation::substep(double h) {
  open_step(h, false);
  return close_step(h, features_.books);
}

void Simulation::guarded_step() {
  // Sub-steps that land exactly on the end of the base step; each re-reads the rate.
  double remaining = p_.dt;
  int taken = 0;
  for (;;) {
    const double n = std::ceil(remaining * guard_rate() * (1.0 - 1e-12));
    if (n <= 1.0) {
      const double most = substep(remaining);
      if (features_.books) books_.guarded_turnover += turnover_of(most, sys_, ledger_);
      ++taken;
      break;
    }
    if (taken + n > p_.max_substeps) {
      std::ostringstream msg;
      msg << "at step " << step_ << " (t = " << time() << ") the step guard needs more than "
          << p_.max_substeps << " sub-steps (closing rate " << tally_.closing << ", contact frequency "
          << std::sqrt(tally_.omega2) << "): the run has left the regime this model can integrate";
      throw SimulationError(msg.str());
    }
    const double h = remaining / n;
    const double most = substep(h);
    if (features_.books) books_.guarded_turnover += turnover_of(most, sys_, ledger_);
    remaining -= h;
    ++taken;
  }
  guard_stats_.substeps += taken - 1;
  ++guard_stats_.guarded_steps;
  guard_stats_.max_substeps = std::max(guard_stats_.max_substeps, taken);
}

void Simulation::advance(std::int64_t steps) {
  const double dt = p_.dt;
  const bool noise = features_.noise, guarded = features_.guard;
  const double amplitude = noise ? kick_amplitude(p_.xi, p_.n_kick * dt) : 0.0;
  const bool adapt = p_.guard == Guard::Adapt;
  // Between two plain steps the closing half kick of one and the opening one of the next are one
  // pass (close_and_open); `opened` says the coming step's opening kick is done. A step is closed
  // on its own before a noise kick and at the end of this call (so velocities are synchronised
  // whenever anything outside reads them). The guard's rate for the next step is read at each
  // close, with the velocities at the step's end.
  //
  // A step the guard takes up starts from the grains' velocities with the opening kick applied
  // and taken back, (u + e) - e, which differ from u in the last bits: a joined kick cannot know
  // the guard's verdict before its pass has applied the opening kick, and keeping u would cost a
  // second copy of the velocities. Where the closing kick was not joined (the first step of a call,
  // the step after a noise kick), the same round trip is applied (`taken_back` says it already
  // was), so the trajectory is a function of the state at a step boundary alone: advance(n) and n
  // calls of advance(1) give the same bits, and a checkpoint between any two steps resumes them.
  bool opened = false, taken_back = false;
  drifted_ = false;
  if (ledger_on()) size_ledger(sys_, ledger_);
  double rate_dt = guarded ? guard_rate() * dt : 0.0;
  for (std::int64_t s = 0; s < steps; ++s) {
    const bool join = s + 1 < steps && !(noise && (step_ + 1) % p_.n_kick == 0);
    bool plain = true;
    if (guarded) {
      guard_stats_.max_rate_dt = std::max(guard_stats_.max_rate_dt, rate_dt);
      if (guard_takes_up(p_, rate_dt) && !taken_back) {
        ScopedPhase timer(timers_, Phase::Integrate);
        kick_and_take_back_grains(sys_, features_.kernel(), dt, threads_);
      }
      taken_back = false;
      if (adapt && rate_dt > 1.0) {
        plain = false;
        guarded_step();
        rate_dt = guard_rate() * dt;
      } else if (!adapt) {
        check_rate(rate_dt);
      }
    }
    if (plain) {
      // A plain step near the guard's limit is booked in the guard's ledger too, weighted by
      // (rate x dt)^2, its error's share.
      const double weight =
          guarded && features_.books && rate_dt >= kBooksLedgerRate ? rate_dt * rate_dt : 0.0;
      open_step(dt, opened);
      if (join) {
        // The next step is in this call and no noise kick comes first, so its drift may join this
        // pass, as the guard's verdict read in it allows; this step's turnover is booked in it.
        opened = close_and_open(dt, rate_dt, weight);
        taken_back = guarded && !opened;
      } else {
        const double most = close_step(dt, weight > 0.0);
        opened = false;
        if (guarded) rate_dt = guard_rate() * dt;
        if (weight > 0.0) books_.guarded_turnover += weight * turnover_of(most, sys_, ledger_);
      }
    }
    ++step_;
    if (noise && step_ % p_.n_kick == 0) {
      ScopedPhase timer(timers_, Phase::Noise);
      const KickEnergy e = apply_kick(sys_.grains, p_.seed, static_cast<std::uint64_t>(step_ / p_.n_kick),
                                      amplitude, threads_);
      books_.noise_input += e.translational + e.rotational;
    }
  }
}

double Simulation::potential_energy() { return imd::potential_energy(sys_, nl_, threads_); }

double Simulation::total_energy() { return kinetic_energy(sys_).total() + potential_energy(); }

}  // namespace imd
