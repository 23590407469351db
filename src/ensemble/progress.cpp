#include "intrudermd/ensemble/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace imd {

namespace {
constexpr double kNotReported = -std::numeric_limits<double>::infinity();
}

Progress::Progress(std::string what, std::vector<ProgressUnit> units, double interval, bool quiet)
    : what_(std::move(what)),
      units_(std::move(units)),
      reached_(units_.size(), kNotReported),
      baseline_(units_.size(), kNotReported),
      done_(units_.size(), false),
      interval_(interval),
      quiet_(quiet),
      tty_(isatty(STDERR_FILENO)),
      t0_(std::chrono::steady_clock::now()) {}

void Progress::update(std::size_t unit, double t) {
  std::lock_guard<std::mutex> lock(m_);
  const ProgressUnit& u = units_[unit];
  t = std::clamp(t, u.t_begin, u.t_end);
  if (baseline_[unit] == kNotReported) baseline_[unit] = t;
  reached_[unit] = std::max(reached_[unit], t);
  print(false);
}

void Progress::done(std::size_t unit) {
  std::lock_guard<std::mutex> lock(m_);
  const ProgressUnit& u = units_[unit];
  if (baseline_[unit] == kNotReported) baseline_[unit] = u.t_end;  // done in an earlier session
  reached_[unit] = u.t_end;
  done_[unit] = true;
  print(false);
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(m_);
  print(true);
  if (tty_ && !quiet_) std::fprintf(stderr, "\n");
}

Progress::Figures Progress::figures(double wall) const {
  Figures f;
  f.units = units_.size();
  double total = 0.0, reached = 0.0, now = 0.0;
  for (std::size_t i = 0; i < units_.size(); ++i) {
    const ProgressUnit& u = units_[i];
    const double per_time = u.particles / u.dt;
    total += u.work();
    f.done += done_[i];
    if (reached_[i] == kNotReported) continue;
    reached += (reached_[i] - u.t_begin) * per_time;
    now += (reached_[i] - baseline_[i]) * per_time;
  }
  f.fraction = total > 0.0 ? reached / total : 1.0;
  f.rate = wall > 0.0 ? now / wall : 0.0;
  f.eta = f.rate > 0.0 ? (total - reached) / f.rate : -1.0;
  return f;
}

void Progress::print(bool force) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && std::chrono::duration<double>(now - last_).count() < (tty_ ? 0.5 : interval_)) return;
  last_ = now;
  const double wall = std::chrono::duration<double>(now - t0_).count();
  const Figures f = figures(wall);
  char eta[32];
  if (f.eta >= 0.0)
    std::snprintf(eta, sizeof eta, "%.0f s", f.eta);
  else
    std::snprintf(eta, sizeof eta, "unknown");
  std::fprintf(stderr,
               "%s[intrudermd] %s %zu/%zu done, %.0f%% of the simulated time, %.3g particle-steps/s, ETA %s "
               "(%.0f s so far)%s",
               tty_ ? "\r" : "", what_.c_str(), f.done, f.units, 100.0 * f.fraction, f.rate, eta, wall,
               tty_ ? "   " : "\n");
  std::fflush(stderr);
}

}  // namespace imd
