#pragma once
// The run-time check of the energy books: E - (E0 + W_F + Q_noise - D) must stay within the
// integrator's expected error, or the run stops with a diagnosis. With friction booked exactly
// (integrator.hpp, half_kick_booked) the residual is the conservative forces' Verlet error,
// second order in dt, so the bound is
//     tolerance = c (dt / 0.0005)^2 S + 1e-10 S,    S = |E0| + |W_F| + Q_noise + D,
// S the energy that has passed through the books (the second term: round-off). c is the scene
// key integration.books_tolerance (0: no check), calibrated in data/stability/README.md.
#include <cmath>
#include <cstdint>
#include <string>

namespace imd {

class Simulation;

struct BooksCheck {
  double residual = 0.0;   // E - (E0 + W_F + Q - D)
  double scale = 0.0;      // S
  double tolerance = 0.0;  // the bound above (infinite when the check is off)
  // |residual| / (S (dt / 0.0005)^2): what c must exceed; the calibration's measure.
  double ratio = 0.0;
  bool ok() const { return !(std::abs(residual) > tolerance); }
};

constexpr double kBooksDtRef = 0.0005;

// The books' state now, for a total energy `energy` just computed from sim.
BooksCheck check_books(const Simulation& sim, double energy, double c);

// Throws SimulationError naming the step, the time and every book when the check fails (or the
// residual is not finite); `who` says which run (e.g. "seed 3").
void enforce_books(const Simulation& sim, const BooksCheck& b, const std::string& who);

// The worst check over a run, for summary.json / run.json.
struct BooksRecord {
  double max_abs_residual = 0.0;
  double max_ratio = 0.0;
  double final_residual = 0.0;
  double final_scale = 0.0;
  double tolerance = 0.0;  // at the end of the run
  void add(const BooksCheck& b);
};

}  // namespace imd
