// The grains' velocity distribution against the Gaussian: Sonine a2 per state, the pooled
// unit-variance components, their histogram and Kolmogorov-Smirnov distance from N(0,1).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <gsl/gsl_cdf.h>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/state_file.hpp"

namespace imd::analysis {

double kolmogorov_p(double D, std::size_t n) {
  if (n == 0 || !std::isfinite(D)) return kNaN;
  const double sn = std::sqrt(static_cast<double>(n));
  const double lambda = (sn + 0.12 + 0.11 / sn) * D;
  if (lambda < 0.2) return 1.0;  // the series converges slowly there and Q is 1 to 1e-10
  double q = 0.0;
  for (int j = 1; j <= 100; ++j) {
    const double term = std::exp(-2.0 * j * j * lambda * lambda);
    q += (j % 2 ? 2.0 : -2.0) * term;
    if (term < 1e-16) break;
  }
  return std::clamp(q, 0.0, 1.0);
}

VelocityDistribution velocity_distribution(const std::vector<Velocities>& states, double bin_width,
                                           double c_max, double level) {
  VelocityDistribution out;
  if (!(bin_width > 0.0) || !(c_max > bin_width))
    throw InputError("velocity_distribution: need 0 < bin_width < c_max");
  std::vector<double> pooled, a2s;
  std::size_t grains = 0;
  for (const auto& v : states) {
    if (v.size() < 2) continue;
    double c[3] = {0, 0, 0};
    for (const auto& u : v)
      for (int a = 0; a < 3; ++a) c[a] += u[a];
    for (double& x : c) x /= static_cast<double>(v.size());
    double s2 = 0.0, s4 = 0.0;
    for (const auto& u : v) {
      const double q =
          (u[0] - c[0]) * (u[0] - c[0]) + (u[1] - c[1]) * (u[1] - c[1]) + (u[2] - c[2]) * (u[2] - c[2]);
      s2 += q;
      s4 += q * q;
    }
    const double n = static_cast<double>(v.size());
    s2 /= n;
    s4 /= n;
    a2s.push_back(3.0 * s4 / (5.0 * s2 * s2) - 1.0);
    const double scale = 1.0 / std::sqrt(s2 / 3.0);
    for (const auto& u : v)
      for (int a = 0; a < 3; ++a) pooled.push_back((u[a] - c[a]) * scale);
    grains += v.size();
  }
  if (a2s.empty()) return out;
  out.ok = true;
  out.states = a2s.size();
  out.samples = pooled.size();

  // a2: the spread between states when there are several (it includes any state-to-state
  // variation); for one state the Gaussian sampling error of the estimator, Var(a2) = 8/(3N).
  const double m = static_cast<double>(a2s.size());
  double mean = 0.0;
  for (double a : a2s) mean += a;
  mean /= m;
  double q;
  if (a2s.size() > 1) {
    double var = 0.0;
    for (double a : a2s) var += (a - mean) * (a - mean);
    out.a2.se = std::sqrt(var / (m - 1.0) / m);
    q = gsl_cdf_tdist_Pinv(0.5 + level / 2.0, m - 1.0);
  } else {
    out.a2.se = std::sqrt(8.0 / (3.0 * static_cast<double>(grains)));
    q = gsl_cdf_ugaussian_Pinv(0.5 + level / 2.0);
  }
  out.a2.value = mean;
  out.a2.lo = mean - q * out.a2.se;
  out.a2.hi = mean + q * out.a2.se;

  std::sort(pooled.begin(), pooled.end());
  const double N = static_cast<double>(pooled.size());
  double D = 0.0;
  for (std::size_t i = 0; i < pooled.size(); ++i) {
    const double F = gsl_cdf_ugaussian_P(pooled[i]);
    D = std::max({D, std::abs(static_cast<double>(i + 1) / N - F), std::abs(F - static_cast<double>(i) / N)});
  }
  out.ks_D = D;
  out.ks_p = kolmogorov_p(D, pooled.size());

  const auto bins = static_cast<std::size_t>(std::lround(2.0 * c_max / bin_width));
  std::vector<double> counts(bins, 0.0);
  for (double x : pooled) {
    const double b = std::floor((x + c_max) / bin_width);
    if (b >= 0.0 && b < static_cast<double>(bins)) counts[static_cast<std::size_t>(b)] += 1.0;
  }
  for (std::size_t b = 0; b < bins; ++b) {
    out.c.push_back(-c_max + (static_cast<double>(b) + 0.5) * bin_width);
    out.density.push_back(counts[b] / (N * bin_width));
    out.density_se.push_back(std::sqrt(counts[b]) / (N * bin_width));
  }
  return out;
}

Velocities read_grain_velocities(const std::string& path) {
  const StateFrame frame = read_state_frame(path);
  Velocities out;
  out.reserve(frame.rows.size());
  for (const StateRow& p : frame.rows)
    if (!p.intruder) out.push_back({p.v[0], p.v[1], p.v[2]});
  return out;
}

}  // namespace imd::analysis
