#include "intrudermd/simulation.hpp"

#include <omp.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "intrudermd/errors.hpp"
#include "intrudermd/integrator.hpp"
#include "intrudermd/noise.hpp"
#include "intrudermd/observables.hpp"

namespace imd {

namespace {

Features features_of(const System& sys, const StepParams& p) {
  Features f;
  f.intruder = sys.intruder.present;
  f.friction = sys.grain_law.mu > 0.0 || (f.intruder && sys.intruder_law.mu > 0.0);
  f.noise = p.xi > 0.0 && p.n_kick > 0;
  return f;
}

}  // namespace

Simulation::Simulation(System sys, const StepParams& p) : sys_(std::move(sys)) { reconfigure(p); }

void Simulation::reconfigure(const StepParams& p) {
  if (!(p.dt > 0.0)) throw InputError("time step dt must be > 0");
  p_ = p;
  threads_ = p.threads > 0 ? p.threads : omp_get_max_threads();
  features_ = features_of(sys_, p_);
  nl_.skin = p.skin;
  nl_.sort_every = p.sort_every;
  nl_.build(sys_, threads_);
  if (features_.friction)
    evaluate_forces<true>();
  else
    evaluate_forces<false>();
  check_tally();
  books_ = EnergyBooks{};
  books_.initial = total_energy();
}

template <bool Friction>
void Simulation::evaluate_forces() {
  ScopedPhase timer(timers_, Phase::Force);
  tally_ = compute_forces<Friction>(sys_, nl_, buf_, threads_);
}

void Simulation::check_tally() const {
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
  msg << "core overlap at step " << step_ << " (t = " << time() << "): grain " << g.id[i]
      << " and " << (with_intruder ? "the intruder (id " + std::to_string(sys_.intruder.id) + ")"
                                   : "grain " + std::to_string(g.id[o.j]))
      << " at distance " << o.r << " < core " << o.core << ", relative speed " << speed
      << " (closing " << approach << "); the time step " << p_.dt
      << " is too large for this impact";
  throw SimulationError(msg.str());
}

template <bool Friction, bool Noise, bool HasIntruder>
void Simulation::run(std::int64_t steps) {
  const double dt = p_.dt;
  const double F = HasIntruder ? sys_.external_force : 0.0;
  const double amplitude = Noise ? kick_amplitude(p_.xi, p_.n_kick * dt) : 0.0;
  for (std::int64_t s = 0; s < steps; ++s) {
    double dx_intruder;
    {
      ScopedPhase timer(timers_, Phase::Integrate);
      half_kick<Friction>(sys_, dt, threads_);
      dx_intruder = drift(sys_, dt, threads_);
    }
    if constexpr (HasIntruder) books_.external_work += F * dx_intruder;
    {
      ScopedPhase timer(timers_, Phase::Neighbour);
      if (nl_.needs_rebuild(sys_, threads_)) nl_.build(sys_, threads_);
    }
    evaluate_forces<Friction>();
    ++step_;
    check_tally();
    if constexpr (Friction) books_.dissipated += tally_.dissipation * dt;
    {
      ScopedPhase timer(timers_, Phase::Integrate);
      half_kick<Friction>(sys_, dt, threads_);
    }
    if constexpr (Noise) {
      if (step_ % p_.n_kick == 0) {
        ScopedPhase timer(timers_, Phase::Noise);
        const KickEnergy e = apply_kick(sys_.grains, p_.seed,
                                        static_cast<std::uint64_t>(step_ / p_.n_kick), amplitude,
                                        threads_);
        books_.noise_input += e.translational + e.rotational;
      }
    }
  }
}

void Simulation::advance(std::int64_t steps) {
  // One dispatch per call: the time loop below carries only the scene's features.
  const Features f = features_;
  const int key = (f.friction ? 4 : 0) | (f.noise ? 2 : 0) | (f.intruder ? 1 : 0);
  switch (key) {
    case 0: run<false, false, false>(steps); break;
    case 1: run<false, false, true>(steps); break;
    case 2: run<false, true, false>(steps); break;
    case 3: run<false, true, true>(steps); break;
    case 4: run<true, false, false>(steps); break;
    case 5: run<true, false, true>(steps); break;
    case 6: run<true, true, false>(steps); break;
    default: run<true, true, true>(steps); break;
  }
}

double Simulation::potential_energy() { return imd::potential_energy(sys_, nl_, threads_); }

double Simulation::total_energy() { return kinetic_energy(sys_).total() + potential_energy(); }

}  // namespace imd
