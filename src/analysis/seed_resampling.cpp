// Student t intervals for a number of seeds and the resampling of whole seeds (seed_stats.hpp).
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/analysis/seed_stats.hpp"

namespace imd::analysis {

double t_quantile(double level, std::size_t seeds) {
  if (seeds < 2 || !(level > 0.0 && level < 1.0)) return kNaN;
  return gsl_cdf_tdist_Pinv(0.5 * (1.0 + level), static_cast<double>(seeds - 1));
}

Estimate t_interval(double mean, double se, std::size_t seeds, double level) {
  const double q = t_quantile(level, seeds);
  return Estimate{mean, se, mean - q * se, mean + q * se, seeds >= 2 ? static_cast<double>(seeds - 1) : kNaN};
}

double t_quantile_dof(double level, double dof) {
  if (!(dof > 0.0) || !(level > 0.0 && level < 1.0)) return kNaN;
  if (std::isinf(dof)) return gsl_cdf_ugaussian_Pinv(0.5 * (1.0 + level));
  return gsl_cdf_tdist_Pinv(0.5 * (1.0 + level), dof);
}

Estimate t_interval_dof(double mean, double se, double dof, double level) {
  const double q = t_quantile_dof(level, dof);
  return Estimate{mean, se, mean - q * se, mean + q * se, dof};
}

double satterthwaite_dof(const std::vector<double>& v, const std::vector<double>& dof) {
  double sum = 0.0, den = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] > 0.0) sum += v[i], den += v[i] * v[i] / dof[i];
  if (!(sum > 0.0)) return kNaN;
  return den > 0.0 ? sum * sum / den : INFINITY;  // every part with infinitely many dof
}

Estimate exp_estimate(const Estimate& l) {
  const double v = std::exp(l.value);
  return Estimate{v, v * l.se, std::exp(l.lo), std::exp(l.hi), l.dof};
}

SeedBlocks seed_blocks(const std::vector<const RunData*>& runs) {
  SeedBlocks b;
  b.columns = runs.size();
  std::map<std::uint64_t, std::size_t> row;
  for (std::size_t j = 0; j < runs.size(); ++j) {
    const RunData& r = *runs[j];
    if (r.seed_ids.size() != r.seed_V.size())
      throw InputError(r.dir + "/seeds.csv: " + std::to_string(r.seed_ids.size()) + " seeds for " +
                       std::to_string(r.seed_V.size()) + " values");
    for (std::size_t s = 0; s < r.seed_ids.size(); ++s) {
      auto [it, fresh] = row.try_emplace(r.seed_ids[s], b.ids.size());
      if (fresh) {
        b.ids.push_back(r.seed_ids[s]);
        b.values.emplace_back(runs.size(), kNaN);
      }
      b.values[it->second][j] = r.seed_V[s];
    }
  }
  return b;
}

std::vector<double> column_means(const SeedBlocks& b, const std::vector<std::size_t>& pick) {
  std::vector<double> sum(b.columns, 0.0), n(b.columns, 0.0);
  for (std::size_t i : pick)
    for (std::size_t j = 0; j < b.columns; ++j)
      if (std::isfinite(b.values[i][j])) sum[j] += b.values[i][j], n[j] += 1.0;
  for (std::size_t j = 0; j < b.columns; ++j) sum[j] = n[j] > 0.0 ? sum[j] / n[j] : kNaN;
  return sum;
}

std::vector<double> column_se(const SeedBlocks& b, const std::vector<std::size_t>& pick) {
  std::vector<double> out(b.columns, kNaN);
  for (std::size_t j = 0; j < b.columns; ++j) {
    double s = 0.0, s2 = 0.0, n = 0.0;
    for (std::size_t i : pick) {
      const double v = b.values[i][j];
      if (std::isfinite(v)) s += v, s2 += v * v, n += 1.0;
    }
    if (n < 2.0) continue;
    const double m = s / n;
    out[j] = std::sqrt(std::max(0.0, (s2 - n * m * m) / (n - 1.0)) / n);
  }
  return out;
}

std::vector<double> column_se(const SeedBlocks& b) {
  std::vector<std::size_t> all(b.ids.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return column_se(b, all);
}

namespace {

// Uniform index in [0, n) by rejection, so that every platform draws the same resamples.
std::size_t draw_index(std::mt19937_64& rng, std::size_t n) {
  const std::uint64_t range = std::mt19937_64::max();
  const std::uint64_t limit = range - (range % n + 1) % n;
  std::uint64_t u;
  do u = rng();
  while (u > limit);
  return static_cast<std::size_t>(u % n);
}

bool all_finite(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// Standard deviations of the rows of `draws` (each a parameter vector) per parameter.
std::vector<double> spread(const std::vector<std::vector<double>>& draws, std::size_t np,
                           std::vector<double>& mean) {
  mean.assign(np, 0.0);
  for (const auto& d : draws)
    for (std::size_t k = 0; k < np; ++k) mean[k] += d[k];
  for (double& m : mean) m /= static_cast<double>(draws.size());
  std::vector<double> ss(np, 0.0);
  for (const auto& d : draws)
    for (std::size_t k = 0; k < np; ++k) ss[k] += (d[k] - mean[k]) * (d[k] - mean[k]);
  return ss;
}

}  // namespace

std::vector<double> effective_dof(const SeedBlocks& b, const SeedEstimator& estimate,
                                  const SeedSample& all_seeds, const std::vector<double>& full) {
  const std::size_t np = full.size();
  std::vector<std::vector<double>> v(np), dof(np);
  std::vector<std::vector<std::size_t>> column(np);
  for (std::size_t j = 0; j < b.columns; ++j) {
    double nj = 0.0;
    for (const auto& row : b.values) nj += std::isfinite(row[j]) ? 1.0 : 0.0;
    const double se = all_seeds.se[j];
    if (nj < 2.0 || !(se > 0.0)) continue;
    const double h = 0.1 * se;
    SeedSample up = all_seeds, down = all_seeds;
    up.mean[j] += h, down.mean[j] -= h;
    const std::vector<double> eu = estimate(up), ed = estimate(down);
    if (eu.size() != np || ed.size() != np) continue;
    for (std::size_t k = 0; k < np; ++k) {
      const double g = (eu[k] - ed[k]) / (2.0 * h);
      if (!std::isfinite(g)) continue;
      v[k].push_back(g * g * se * se);
      dof[k].push_back(nj - 1.0);
      column[k].push_back(j);
    }
  }
  std::vector<double> out(np, static_cast<double>(b.ids.size()) - 1.0);
  for (std::size_t k = 0; k < np; ++k) {
    // Differences below the estimator's own rounding are columns it does not depend on.
    double total = 0.0;
    for (double x : v[k]) total += x;
    for (double& x : v[k])
      if (x <= 1e-12 * total) x = 0.0;
    // The columns share their seeds, so the seeds present in any column used bound the dof.
    std::size_t present = 0;
    for (const auto& row : b.values) {
      bool in = false;
      for (std::size_t i = 0; i < v[k].size(); ++i)
        in = in || (v[k][i] > 0.0 && std::isfinite(row[column[k][i]]));
      present += in;
    }
    const double nu = satterthwaite_dof(v[k], dof[k]);
    if (std::isfinite(nu)) out[k] = std::min(nu, static_cast<double>(present) - 1.0);
  }
  return out;
}

Resampled resample_seeds(const SeedBlocks& b, const SeedEstimator& estimate, const ResampleOptions& o) {
  Resampled out;
  const std::size_t n = b.ids.size();
  out.seeds = n;
  if (n < 2) return out;
  std::vector<std::size_t> all(n);
  for (std::size_t i = 0; i < n; ++i) all[i] = i;
  const SeedSample all_seeds{column_means(b, all), column_se(b, all)};
  const std::vector<double> full = estimate(all_seeds);
  const std::size_t np = full.size();
  if (np == 0) return out;
  const bool boot = n >= o.min_bootstrap;
  out.method = boot ? "bootstrap" : "jackknife";
  std::vector<std::vector<double>> draws;
  if (boot) {
    std::mt19937_64 rng(o.rng_seed);
    std::vector<std::size_t> pick(n);
    for (std::size_t r = 0; r < o.resamples; ++r) {
      for (auto& i : pick) i = draw_index(rng, n);
      std::vector<double> e = estimate({column_means(b, pick), column_se(b, pick)});
      if (e.size() == np && all_finite(e)) draws.push_back(std::move(e));
    }
  } else {
    for (std::size_t drop = 0; drop < n; ++drop) {
      std::vector<std::size_t> pick;
      for (std::size_t i = 0; i < n; ++i)
        if (i != drop) pick.push_back(i);
      std::vector<double> e = estimate({column_means(b, pick), column_se(b, pick)});
      if (e.size() != np || !all_finite(e)) return out;  // a jackknife needs every leave-one-out
      draws.push_back(std::move(e));
    }
  }
  out.used = draws.size();
  if (draws.size() < 2) return out;
  std::vector<double> mean;
  const std::vector<double> ss = spread(draws, np, mean);
  const double dn = static_cast<double>(n), m = static_cast<double>(draws.size());
  out.dof = effective_dof(b, estimate, all_seeds, full);
  for (std::size_t k = 0; k < np; ++k) {
    const double var = boot ? ss[k] / (m - 1.0) * dn / (dn - 1.0) : ss[k] * (dn - 1.0) / dn;
    out.params.push_back(t_interval_dof(full[k], std::sqrt(var), out.dof[k], o.level));
  }
  out.ok = all_finite(full);
  return out;
}

}  // namespace imd::analysis
