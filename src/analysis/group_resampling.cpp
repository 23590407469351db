// The intervals of a force group's V_s(F) fits from resampling its seeds (seed_stats.hpp): the
// fit covariance with weights from 4 seeds undercovers (the weights' own noise is left out), while
// a fit redone on every resample of whole seeds, weights and all, covers.
#include <algorithm>
#include <cmath>

#include "intrudermd/analysis/seed_stats.hpp"
#include "least_squares.hpp"

namespace imd::analysis {

namespace {

bool positive(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return x > 0.0; });
}

// The weighted runs of g (those with a standard error), in force order: the fits' points.
std::vector<const RunData*> weighted_runs(const ForceGroup& g) {
  std::vector<const RunData*> w;
  for (const RunData* r : g.runs)
    if (std::find(g.unweighted.begin(), g.unweighted.end(), r) == g.unweighted.end()) w.push_back(r);
  return w;
}

// The estimate e with the resampled error of parameter k (on the log when `log`), centred on e.
Estimate resampled(const Estimate& e, const Resampled& r, std::size_t k, bool log, double level) {
  if (!r.ok || k >= r.params.size() || !std::isfinite(r.params[k].se) || !std::isfinite(e.value)) return e;
  if (!log) return t_interval_dof(e.value, r.params[k].se, r.dof[k], level);
  if (!(e.value > 0.0)) return e;
  return exp_estimate(t_interval_dof(std::log(e.value), r.params[k].se, r.dof[k], level));
}

void resample_crossover(CrossoverFit& c, const std::vector<double>& F, const SeedBlocks& b, bool fixed,
                        const ResampleOptions& o) {
  if (!c.ok) return;
  CrossoverOptions co;
  co.fix_exponents = fixed;
  const Resampled r = resample_seeds(
      b,
      [&](const SeedSample& s) {
        if (!positive(s.se)) return std::vector<double>(fixed ? 3 : 4, kNaN);
        const CrossoverFit f = fit_crossover(F, s.mean, s.se, co);
        if (fixed)
          return std::vector<double>{std::log(f.F_cross.value), std::log(f.V_cross.value),
                                     std::log(f.small_prefactor.value)};
        return std::vector<double>{std::log(f.F_cross.value), std::log(f.V_cross.value),
                                   f.small_exponent.value, f.large_exponent.value};
      },
      o);
  c.F_cross = resampled(c.F_cross, r, 0, true, o.level);
  c.V_cross = resampled(c.V_cross, r, 1, true, o.level);
  if (fixed) {
    c.small_prefactor = resampled(c.small_prefactor, r, 2, true, o.level);
  } else {
    c.small_exponent = resampled(c.small_exponent, r, 2, false, o.level);
    c.large_exponent = resampled(c.large_exponent, r, 3, false, o.level);
  }
}

// mu of V = mu F over the mobility's linear set (the n_linear smallest forces, as chosen on all
// seeds), and its log-log slope when the set has 3 or more points.
void resample_mobility(MobilityFit& m, const std::vector<double>& F, const SeedBlocks& b,
                       const ResampleOptions& o) {
  if (!m.found || m.n_linear == 0 || m.n_linear > F.size()) return;
  const std::size_t n = m.n_linear;
  std::vector<std::size_t> idx(n);
  for (std::size_t i = 0; i < n; ++i) idx[i] = i;
  const std::vector<double> Fl(F.begin(), F.begin() + static_cast<std::ptrdiff_t>(n));
  const Resampled r = resample_seeds(
      b,
      [&](const SeedSample& s) {
        const std::vector<double> V(s.mean.begin(), s.mean.begin() + static_cast<std::ptrdiff_t>(n)),
            se(s.se.begin(), s.se.begin() + static_cast<std::ptrdiff_t>(n));
        if (!positive(se)) return std::vector<double>(2, kNaN);
        const double mu = detail::origin_line(Fl, V, se, idx, n).mu;
        return std::vector<double>{mu, n >= 3 ? fit_power_law(Fl, V, se).beta.value : 0.0};
      },
      o);
  m.mu = resampled(m.mu, r, 0, false, o.level);
  if (n >= 3) m.slope = resampled(m.slope, r, 1, false, o.level);
}

}  // namespace

bool resample_group_fits(ForceGroup& g, const ResampleOptions& o) {
  const std::vector<const RunData*> runs = weighted_runs(g);
  if (runs.size() < 2) return false;
  std::vector<double> F;
  for (const RunData* r : runs) {
    if (r->seed_V.size() < 2 || !(r->force > 0.0)) return false;  // no per-seed values: fit intervals
    F.push_back(r->force);
  }
  if (!std::is_sorted(F.begin(), F.end())) return false;
  const SeedBlocks b = seed_blocks(runs);
  if (b.ids.size() < 2) return false;
  if (F.size() >= 3) {
    resample_crossover(g.free, F, b, false, o);
    resample_crossover(g.fixed, F, b, true, o);
  }
  resample_mobility(g.mobility, F, b, o);
  g.interval_method = std::string("seed ") + (b.ids.size() >= o.min_bootstrap ? "bootstrap" : "jackknife");
  return true;
}

}  // namespace imd::analysis
