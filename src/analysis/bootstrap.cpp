// The late-time exponent of d_rms(t) with a bootstrap over seeds (analysis.hpp).
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"
#include "least_squares.hpp"

namespace imd::analysis {

namespace {

// Uniform index in [0, n) by rejection: the standard fixes mt19937_64's output but not
// uniform_int_distribution's algorithm, and the analysis must give the same bits everywhere.
std::size_t draw_index(std::mt19937_64& rng, std::size_t n) {
  const std::uint64_t range = std::mt19937_64::max();
  const std::uint64_t limit = range - (range % n + 1) % n;  // accept [0, limit]: a multiple of n values
  std::uint64_t u;
  do u = rng();
  while (u > limit);
  return static_cast<std::size_t>(u % n);
}

// Type-7 quantile (linear between order statistics) of sorted values.
double sorted_quantile(const std::vector<double>& s, double p) {
  const double h = p * static_cast<double>(s.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= s.size()) return s.back();
  return s[i] + (h - static_cast<double>(i)) * (s[i + 1] - s[i]);
}

// Slope of log <r2>^(1/2) on log t over the rows `rows`, <.> over the seeds in `pick`; rows where
// that mean is not positive are left out. NaN below 3 rows.
double late_slope(const std::vector<double>& log_t, const std::vector<std::vector<double>>& r2,
                  const std::vector<std::size_t>& rows, const std::vector<std::size_t>& pick,
                  std::vector<double>& x, std::vector<double>& y) {
  x.clear();
  y.clear();
  for (std::size_t i : rows) {
    double m = 0.0;
    for (std::size_t s : pick) m += r2[s][i];
    m /= static_cast<double>(pick.size());
    if (m > 0.0) x.push_back(log_t[i]), y.push_back(0.5 * std::log(m));
  }
  return x.size() >= 3 ? detail::ols_slope(x, y).b : kNaN;
}

}  // namespace

BootstrapExponent bootstrap_late_exponent(const std::vector<double>& t,
                                          const std::vector<std::vector<double>>& r2,
                                          std::optional<double> t_from, const BootstrapOptions& o) {
  BootstrapExponent out;
  const std::size_t n = r2.size();
  out.seeds = n;
  for (std::size_t s = 0; s < n; ++s)
    if (r2[s].size() != t.size())
      throw InputError("d_rms bootstrap: seed " + std::to_string(s) + " has " + std::to_string(r2[s].size()) +
                       " rows, t has " + std::to_string(t.size()));
  if (!(o.level > 0.0 && o.level < 1.0)) throw InputError("d_rms bootstrap: level must be in (0, 1)");
  if (n < 2 || o.resamples < 2) return out;

  // The window is chosen on the full ensemble exactly as classify_transverse chooses it.
  std::vector<std::size_t> all(n);
  for (std::size_t s = 0; s < n; ++s) all[s] = s;
  std::vector<double> pt;
  std::vector<std::size_t> positive;
  for (std::size_t i = 0; i < t.size(); ++i) {
    double m = 0.0;
    for (std::size_t s = 0; s < n; ++s) m += r2[s][i];
    if (t[i] > 0.0 && m > 0.0) pt.push_back(t[i]), positive.push_back(i);
  }
  if (pt.size() < 3) return out;
  out.t_from = t_from ? *t_from : late_window_start(pt);
  std::vector<std::size_t> rows;
  for (std::size_t i : positive)
    if (t[i] >= out.t_from) rows.push_back(i);
  if (rows.size() < 3) return out;
  out.points = rows.size();
  std::vector<double> log_t(t.size(), kNaN);
  for (std::size_t i : rows) log_t[i] = std::log(t[i]);

  std::vector<double> x, y;
  out.full = late_slope(log_t, r2, rows, all, x, y);
  std::mt19937_64 rng(o.rng_seed);
  std::vector<std::size_t> pick(n);
  std::vector<double> e;
  e.reserve(o.resamples);
  for (std::size_t b = 0; b < o.resamples; ++b) {
    for (auto& s : pick) s = draw_index(rng, n);
    const double v = late_slope(log_t, r2, rows, pick, x, y);
    if (std::isfinite(v)) e.push_back(v);
  }
  if (e.size() < 2) return out;
  std::sort(e.begin(), e.end());
  out.resamples = e.size();
  double mean = 0.0, var = 0.0;
  for (double v : e) mean += v;
  mean /= static_cast<double>(e.size());
  for (double v : e) var += (v - mean) * (v - mean);
  const double sd = std::sqrt(var / static_cast<double>(e.size() - 1));
  const double median = sorted_quantile(e, 0.5);
  const double tail = 0.5 * (1.0 - o.level);
  out.percentile = Estimate{median, sd, sorted_quantile(e, tail), sorted_quantile(e, 1.0 - tail)};
  const double dn = static_cast<double>(n);
  const double tail_x =
      gsl_cdf_ugaussian_P(-std::sqrt(dn / (dn - 1.0)) * gsl_cdf_tdist_Pinv(1.0 - tail, dn - 1.0));
  out.expanded = Estimate{median, sd, sorted_quantile(e, tail_x), sorted_quantile(e, 1.0 - tail_x)};
  out.label = classify_exponent(median);
  out.ok = true;
  return out;
}

}  // namespace imd::analysis
