#include "intrudermd/books_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "intrudermd/errors.hpp"
#include "intrudermd/simulation.hpp"

namespace imd {

BooksCheck check_books(const Simulation& sim, double energy, double c) {
  const EnergyBooks& k = sim.books();
  BooksCheck b;
  b.residual = k.residual(energy);
  b.scale = std::abs(k.initial) + std::abs(k.external_work) + std::abs(k.noise_input) +
            std::abs(k.dissipated);
  const double q = sim.params().dt / kBooksDtRef;
  b.ratio = b.scale > 0.0 ? std::abs(b.residual) / (b.scale * q * q) : 0.0;
  b.tolerance = c > 0.0 ? (c * q * q + 1e-10) * b.scale : std::numeric_limits<double>::infinity();
  return b;
}

void enforce_books(const Simulation& sim, const BooksCheck& b, const std::string& who) {
  if (b.ok() && std::isfinite(b.residual)) return;
  const EnergyBooks& k = sim.books();
  std::ostringstream msg;
  msg.precision(6);
  msg << who << ": the energy books do not close at step " << sim.step() << " (t = " << sim.time()
      << "): E - (E0 + W_F + Q_noise - D) = " << b.residual << " exceeds the integrator's expected error "
      << b.tolerance << " (E0 = " << k.initial << ", W_F = " << k.external_work
      << ", Q_noise = " << k.noise_input << ", D = " << k.dissipated << ", dt = " << sim.params().dt
      << "); energy is being created or lost outside the equations of motion (a wrong force, an "
         "unresolved impact or a state edited mid-run). Use a smaller dt, integration.guard = 2, or "
         "raise integration.books_tolerance if the bound is too tight for this scene";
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
