// The crossover of V_s(F) by several definitions fixed in advance, with errors from resampling the
// seeds the forces share (seed_stats.hpp).
#include <algorithm>
#include <cmath>

#include "intrudermd/analysis/seed_stats.hpp"

namespace imd::analysis {

std::vector<double> asymptote_crossover(const std::vector<double>& F, const std::vector<double>& V,
                                        const std::vector<double>& se, std::size_t n_small,
                                        std::size_t n_large) {
  std::vector<double> none{kNaN, kNaN};
  const std::size_t n = F.size();
  if (n_small < 1 || n_large < 1 || n_small + n_large > n) return none;
  double sFF = 0.0, sFV = 0.0;  // V = mu F through the origin, weights 1/se^2
  for (std::size_t i = 0; i < n_small; ++i) {
    const double w = 1.0 / (se[i] * se[i]);
    sFF += w * F[i] * F[i];
    sFV += w * F[i] * V[i];
  }
  double sw = 0.0, swb = 0.0;  // b = V / F^(1/2), weights (F^(1/2) / se)^2
  for (std::size_t i = n - n_large; i < n; ++i) {
    const double w = F[i] / (se[i] * se[i]);
    sw += w;
    swb += w * V[i] / std::sqrt(F[i]);
  }
  const double mu = sFV / sFF, b = swb / sw;
  if (!(mu > 0.0) || !(b > 0.0)) return none;
  return {2.0 * std::log(b / mu), std::log(b * b / mu)};
}

std::vector<double> slope_crossover(const std::vector<double>& F, const std::vector<double>& V,
                                    double slope) {
  std::vector<double> none{kNaN, kNaN};
  const std::size_t n = F.size();
  if (n < 3) return none;
  std::vector<double> lF(n), lV(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!(F[i] > 0.0) || !(V[i] > 0.0)) return none;
    lF[i] = std::log(F[i]);
    lV[i] = std::log(V[i]);
  }
  for (std::size_t i = 0; i + 2 < n; ++i) {
    const double s1 = (lV[i + 1] - lV[i]) / (lF[i + 1] - lF[i]);
    const double s2 = (lV[i + 2] - lV[i + 1]) / (lF[i + 2] - lF[i + 1]);
    if (!(s1 >= slope && s2 < slope)) continue;
    const double x1 = 0.5 * (lF[i] + lF[i + 1]), x2 = 0.5 * (lF[i + 1] + lF[i + 2]);
    const double x = x1 + (s1 - slope) / (s1 - s2) * (x2 - x1);
    const std::size_t k = x < lF[i + 1] ? i : i + 1;  // the polyline segment holding x
    const double y = lV[k] + (lV[k + 1] - lV[k]) / (lF[k + 1] - lF[k]) * (x - lF[k]);
    return {x, y};
  }
  return none;
}

namespace {

bool positive(const std::vector<double>& se) {
  return std::all_of(se.begin(), se.end(), [](double e) { return e > 0.0; });
}

// A crossover definition resampled over the seeds: F, V on the log, t intervals.
// summary: the runs' V_s and se, for a group without per-seed values.
CrossoverDefinition resampled_definition(const std::string& name, const SeedBlocks& b,
                                         const SeedEstimator& est, const SeedSample& summary,
                                         const ResampleOptions& o) {
  CrossoverDefinition d;
  d.name = name;
  const Resampled r = resample_seeds(b, est, o);
  if (!r.ok || r.params.size() != 2) {
    // Defined on all seeds but not on every resample, or no per-seed values: the value without
    // an error.
    std::vector<std::size_t> all(b.ids.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    const std::vector<double> v =
        est(b.ids.size() < 2 ? summary : SeedSample{column_means(b, all), column_se(b, all)});
    if (v.size() == 2 && std::isfinite(v[0]) && std::isfinite(v[1]))
      d.F_cross.value = std::exp(v[0]), d.V_cross.value = std::exp(v[1]);
    return d;
  }
  d.F_cross = exp_estimate(r.params[0]);
  d.V_cross = exp_estimate(r.params[1]);
  d.F_dof = r.dof[0], d.V_dof = r.dof[1];
  return d;
}

// The fitted form at sharpness s: resampled when the fit stands, scaled errors when it is rejected.
CrossoverDefinition fitted_definition(double s, const std::vector<double>& F, const std::vector<double>& se,
                                      const SeedBlocks& b, const std::vector<double>& V,
                                      const ResampleOptions& o) {
  CrossoverOptions co;
  co.fix_exponents = true;
  co.sharpness = s;
  const CrossoverFit full = fit_crossover(F, V, se, co);
  char name[32];
  std::snprintf(name, sizeof name, "fit s = %g", s);
  CrossoverDefinition d;
  d.name = name;
  if (!full.ok) return d;
  if (rejected(full.q)) {
    co.absolute_sigma = false;
    const CrossoverFit sc = fit_crossover(F, V, se, co);
    // Scaled errors: the t quantile of the fit's own degrees of freedom (fit_crossover).
    d.F_cross = sc.F_cross, d.V_cross = sc.V_cross;
    d.F_dof = d.V_dof = static_cast<double>(full.q.dof);
    d.q = full.q;
    d.is_rejected = true;
    return d;
  }
  if (b.ids.size() < 2) {  // no per-seed values: the fit's own covariance
    d.F_cross = full.F_cross, d.V_cross = full.V_cross;
    d.F_dof = d.V_dof = INFINITY;
    d.q = full.q;
    return d;
  }
  d = resampled_definition(
      name, b,
      [&](const SeedSample& m) {
        if (!positive(m.se)) return std::vector<double>{kNaN, kNaN};
        const CrossoverFit c = fit_crossover(F, m.mean, m.se, co);
        if (!c.ok) return std::vector<double>{kNaN, kNaN};
        return std::vector<double>{std::log(c.F_cross.value), std::log(c.V_cross.value)};
      },
      {V, se}, o);
  d.q = full.q;
  return d;
}

void spread_of(SeedGroupStats& s) {
  for (const auto& d : s.crossovers) {
    if (!std::isfinite(d.V_cross.value) || d.is_rejected) continue;  // a rejected fit is no definition
    s.V_cross_lo = std::isfinite(s.V_cross_lo) ? std::min(s.V_cross_lo, d.V_cross.value) : d.V_cross.value;
    s.V_cross_hi = std::isfinite(s.V_cross_hi) ? std::max(s.V_cross_hi, d.V_cross.value) : d.V_cross.value;
    s.F_cross_lo = std::isfinite(s.F_cross_lo) ? std::min(s.F_cross_lo, d.F_cross.value) : d.F_cross.value;
    s.F_cross_hi = std::isfinite(s.F_cross_hi) ? std::max(s.F_cross_hi, d.F_cross.value) : d.F_cross.value;
  }
}

}  // namespace

SeedGroupStats seed_group_stats(const ForceGroup& g, const ResampleOptions& o) {
  SeedGroupStats s;
  s.group = &g;
  for (const RunData* r : g.runs) {
    const std::size_t n = r->seed_V.empty() ? r->seeds : r->seed_V.size();
    s.V.push_back(t_interval(r->V_s, r->V_s_se, n, o.level));
    s.V_seeds.push_back(n);
  }
  const SeedBlocks b = seed_blocks(g.runs);
  s.seeds = b.ids.size();
  s.shared_seeds = s.seeds > 0 && std::all_of(b.values.begin(), b.values.end(), [](const auto& row) {
                     return std::all_of(row.begin(), row.end(), [](double v) { return std::isfinite(v); });
                   });
  s.method = s.seeds < 2 ? "fit covariance" : s.seeds >= o.min_bootstrap ? "bootstrap" : "jackknife";
  const std::size_t n = g.runs.size();
  if (n < 2) return s;
  std::vector<double> F, V, se;
  for (const RunData* r : g.runs) F.push_back(r->force), V.push_back(r->V_s), se.push_back(r->V_s_se);
  if (std::any_of(se.begin(), se.end(), [](double e) { return !(e > 0.0); })) return s;
  s.top_F_lo = F[n - 2], s.top_F_hi = F[n - 1];
  const double lr = std::log(F[n - 1] / F[n - 2]);
  const Resampled top = resample_seeds(
      b,
      [&](const SeedSample& ss) {
        const std::vector<double>& m = ss.mean;
        return std::vector<double>{m[n - 1] > 0.0 && m[n - 2] > 0.0 ? std::log(m[n - 1] / m[n - 2]) / lr
                                                                    : kNaN};
      },
      o);
  if (top.ok) s.top_slope = top.params[0], s.top_slope_dof = top.dof[0];
  if (n < 3 || g.critical.creep) return s;  // a threshold curve has no Stokes-to-F^(1/2) crossover
  const MobilityFit mob = fit_mobility(F, V, se);
  const std::size_t n_small = std::min(n - 2, std::max<std::size_t>(2, mob.found ? mob.n_linear : 2));
  s.crossovers.push_back(resampled_definition(
      "asymptotes", b,
      [&](const SeedSample& m) {
        if (!positive(m.se)) return std::vector<double>{kNaN, kNaN};
        return asymptote_crossover(F, m.mean, m.se, n_small, 2);
      },
      {V, se}, o));
  s.crossovers.push_back(resampled_definition(
      "slope 3/4", b, [&](const SeedSample& m) { return slope_crossover(F, m.mean); }, {V, se}, o));
  for (double sh : {1.0, 2.0, 4.0}) s.crossovers.push_back(fitted_definition(sh, F, se, b, V, o));
  spread_of(s);
  return s;
}

std::vector<CrossoverRatio> crossover_ratios(const SeedGroupStats& a, const SeedGroupStats& b, double level) {
  std::vector<CrossoverRatio> out;
  for (const auto& da : a.crossovers)
    for (const auto& db : b.crossovers) {
      if (da.name != db.name || !(da.V_cross.value > 0.0) || !(db.V_cross.value > 0.0)) continue;
      if (da.is_rejected || db.is_rejected) continue;  // a rejected fit feeds no comparison
      // se of ln V is se(V)/V (exp_estimate's delta method, inverted).
      const double la = da.V_cross.se / da.V_cross.value, lb = db.V_cross.se / db.V_cross.value;
      const double l = std::log(db.V_cross.value / da.V_cross.value), sl = std::hypot(la, lb);
      const double dof = satterthwaite_dof({la * la, lb * lb}, {da.V_dof, db.V_dof});
      out.push_back({da.name, exp_estimate(t_interval_dof(l, sl, dof, level)), dof});
    }
  return out;
}

}  // namespace imd::analysis
