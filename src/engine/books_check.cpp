#include "intrudermd/engine/books_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "intrudermd/base/system.hpp"

namespace imd {

BooksCheck check_books(const Simulation& sim, double energy, double c) {
  const EnergyBooks& k = sim.books();
  const StepParams& p = sim.params();
  BooksCheck b;
  b.residual = k.residual(energy);
  b.scale =
      std::abs(k.initial) + std::abs(k.external_work) + std::abs(k.noise_input) + std::abs(k.dissipated);
  if (p.guard != Guard::None) {
    // The guard keeps every contact's step within theta = the larger guard fraction of its gap
    // and of its period, whatever dt: the Verlet error of a contact is then about
    // (rho theta)^2 / 2 of its potential energy (rho = h x rate of the state now, at most 2 after
    // a plain step), and the sub-steps leave at most theta^2 / 2 of the kinetic energy they turn
    // over (docs/design/books.md).
    const double theta = std::max(p.omega_dt, p.gap_fraction);
    const double rho = std::min(kBooksRateCap, sim.guard_rate() * p.dt);
    const double potential = std::max(0.0, energy - kinetic_energy(sim.system()).total());
    b.guard_allowance = theta * theta * (2.0 * rho * rho * potential + 0.5 * k.guarded_turnover);
  }
  const double q = p.dt / kBooksDtRef;
  const double excess = std::max(0.0, std::abs(b.residual) - b.guard_allowance);
  b.ratio = b.scale > 0.0 ? excess / (b.scale * q * q) : 0.0;
  b.tolerance =
      c > 0.0 ? (c * q * q + 1e-10) * b.scale + b.guard_allowance : std::numeric_limits<double>::infinity();
  return b;
}

namespace {

// What the user should change, for the run's settings: never a setting that is already on.
std::string advice(const StepParams& p, bool noise) {
  const std::string smaller_dt =
      noise ? "a smaller integration.dt with drive.n_kick scaled up by the same factor (so that the "
              "kick interval n_kick x dt, and with it the physics, stays the same)"
            : "a smaller integration.dt";
  if (p.guard != Guard::Adapt)
    return "Impacts too fast for the fixed step leave exactly this signature: set integration.guard = 2 "
           "(adaptive sub-steps), or use " +
           smaller_dt;
  return "The adaptive guard is on and already resolves fast impacts (its error is in the "
         "bound), so look for energy entering outside the equations of motion; if the scene is "
         "right, use " +
         smaller_dt + ", or raise integration.books_tolerance";
}

}  // namespace

void enforce_books(const Simulation& sim, const BooksCheck& b, const std::string& who) {
  if (b.ok() && std::isfinite(b.residual)) return;
  const EnergyBooks& k = sim.books();
  std::ostringstream msg;
  msg.precision(6);
  msg << who << ": the energy books do not close at step " << sim.step() << " (t = " << sim.time()
      << "): E - (E0 + W_F + Q_noise - D) = " << b.residual << " exceeds the integrator's expected error "
      << b.tolerance << " (E0 = " << k.initial << ", W_F = " << k.external_work
      << ", Q_noise = " << k.noise_input << ", D = " << k.dissipated << ", dt = " << sim.params().dt
      << ", of it the guard's share " << b.guard_allowance
      << "); energy is being created or lost outside the equations of motion (a wrong force, an "
         "unresolved impact or a state edited mid-run). "
      << advice(sim.params(), sim.features().noise);
  throw SimulationError(msg.str());
}

void BooksRecord::add(const BooksCheck& b) {
  max_abs_residual = std::max(max_abs_residual, std::abs(b.residual));
  max_ratio = std::max(max_ratio, b.ratio);
  final_residual = b.residual;
  final_scale = b.scale;
  tolerance = b.tolerance;
}

}  // namespace imd
