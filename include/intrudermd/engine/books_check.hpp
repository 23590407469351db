#pragma once
// The run-time check of the energy books: E - (E0 + W_F + Q_noise - D) must stay within the
// integrator's expected error, or the run stops with a diagnosis. With friction booked exactly
// (integrator.hpp, half_kick) the residual is the conservative forces' Verlet error. It
// has two parts (docs/design/books.md):
//   - the fluid's ordinary contacts, second order in dt: c (dt / 0.0005)^2 S + 1e-10 S,
//     S = |E0| + |W_F| + Q_noise + D the energy that has passed through the books, c the scene
//     key integration.books_tolerance (0: no check), calibrated in data/stability/README.md;
//   - with a guard, the contacts at its limit, whose step is set by the guard, not by dt, so
//     that their error does not fall with dt: theta^2 (2 rho^2 U + L / 2), theta the larger
//     guard fraction, rho = rate x dt now (at most kBooksRateCap), U the potential energy now,
//     L the guard's ledger (EnergyBooks::guarded_turnover).
#include <cmath>
#include <cstdint>
#include <string>

namespace imd {

class Simulation;
struct System;

struct BooksCheck {
  double residual = 0.0;         // E - (E0 + W_F + Q - D)
  double scale = 0.0;            // S
  double tolerance = 0.0;        // the bound above (infinite when the check is off)
  double guard_allowance = 0.0;  // the guard's term of the bound (0 without a guard)
  // (|residual| - guard_allowance, at least 0) / (S (dt / 0.0005)^2): what c must exceed.
  double ratio = 0.0;
  bool ok() const { return !(std::abs(residual) > tolerance); }
};

constexpr double kBooksDtRef = 0.0005;
// The largest rate x dt a state reached by a guarded plain step has (the guard decides on the
// rate at a step's start; within one step it grows by less than this factor).
constexpr double kBooksRateCap = 2.0;
// Plain steps with rate x dt below this are left to the calibrated dt^2 term.
constexpr double kBooksLedgerRate = 0.25;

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
