// Time series: block averaging, steady-state detection, local exponents of d_rms(t).
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"
#include "least_squares.hpp"

namespace imd::analysis {

using detail::ols_slope;
using detail::Slope;

BlockAverage block_average(const std::vector<double>& x) {
  BlockAverage b;
  b.n = x.size();
  if (x.empty()) return b;
  double m = 0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  b.mean = m;
  auto se_of = [](const std::vector<double>& v) {
    const std::size_t n = v.size();
    double mm = 0;
    for (double a : v) mm += a;
    mm /= static_cast<double>(n);
    double s2 = 0;
    for (double a : v) s2 += (a - mm) * (a - mm);
    return std::sqrt(s2 / (static_cast<double>(n) * static_cast<double>(n - 1)));
  };
  if (x.size() < 2) return b;
  b.se_naive = se_of(x);
  b.se = b.se_naive;
  b.tau_int = 0.5;
  b.blocks = x.size();
  if (x.size() < 16 || !(b.se_naive > 0.0)) return b;
  // Reblock: level k has blocks of 2^k samples (a trailing odd sample is dropped per level).
  std::vector<double> cur = x;
  std::vector<double> se_k{b.se_naive};
  std::size_t B = 1;
  const double n = static_cast<double>(x.size());
  std::size_t chosen = 0;
  bool have = false;
  for (std::size_t k = 0;; ++k) {
    const double r = se_k[k] / se_k[0];
    if (!have && static_cast<double>(B) * B * B > 2.0 * n * r * r * r * r) {
      chosen = k;
      have = true;
    }
    if (cur.size() < 8) break;  // keep at least 4 blocks at the next level
    std::vector<double> next(cur.size() / 2);
    for (std::size_t i = 0; i < next.size(); ++i) next[i] = 0.5 * (cur[2 * i] + cur[2 * i + 1]);
    cur.swap(next);
    B *= 2;
    se_k.push_back(se_of(cur));
  }
  if (!have) chosen = se_k.size() - 1;  // no plateau reached: the largest blocks (a lower bound)
  b.se = se_k[chosen];
  b.block_size = std::size_t{1} << chosen;
  b.blocks = x.size() >> chosen;
  b.tau_int = 0.5 * (b.se / b.se_naive) * (b.se / b.se_naive);
  return b;
}

SteadyState detect_steady_state(const std::vector<double>& t, const std::vector<double>& V,
                                const SteadyOptions& o) {
  if (t.size() != V.size()) throw InputError("steady state: t and V differ in length");
  SteadyState out;
  const std::size_t n = t.size();
  if (n < 32) return out;
  const double t0 = t.front(), t1 = t.back();
  auto index_at = [&](double tc) {
    return static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), tc) - t.begin());
  };
  auto z_at = [&](std::size_t i0) {
    const std::size_t m = n - i0;
    const std::size_t na = static_cast<std::size_t>(std::floor(o.first_frac * m));
    const std::size_t nb = static_cast<std::size_t>(std::floor(o.last_frac * m));
    if (na < 8 || nb < 8) return kNaN;
    const BlockAverage a = block_average(std::vector<double>(V.begin() + i0, V.begin() + i0 + na));
    const BlockAverage b = block_average(std::vector<double>(V.end() - nb, V.end()));
    const double s = std::sqrt(a.se * a.se + b.se * b.se);
    if (!(s > 0.0)) return a.mean == b.mean ? 0.0 : INFINITY;
    // z in units of the critical value: the errors come from few blocks, so Student t.
    const double dof = static_cast<double>(std::max<std::size_t>(std::min(a.blocks, b.blocks), 2) - 1);
    const double crit = o.z_crit * gsl_cdf_tdist_Pinv(0.975, dof) / gsl_cdf_ugaussian_Pinv(0.975);
    return (a.mean - b.mean) / s * (o.z_crit / crit);
  };
  const std::size_t nc = std::max<std::size_t>(o.candidates, 2);
  std::vector<std::size_t> cand;
  for (std::size_t c = 0; c < nc; ++c) {
    const double tc = t0 + (t1 - t0) * static_cast<double>(c) / static_cast<double>(nc);
    if (tc > t0 + o.max_start_frac * (t1 - t0)) break;
    const std::size_t i = index_at(tc);
    if (cand.empty() || i > cand.back()) cand.push_back(i);
  }
  // MSER (White 1997): the truncation d <= n/2 minimising sum_{i>=d} (V_i - mean_d)^2 / (n-d)^2,
  // a per-sample rule that catches transients too short for the window test.
  {
    double best = INFINITY;
    std::size_t dbest = 0;
    double s1 = 0, s2 = 0;
    std::vector<double> m1(n + 1, 0.0), m2(n + 1, 0.0);
    for (std::size_t i = n; i-- > 0;) {
      s1 += V[i];
      s2 += V[i] * V[i];
      m1[i] = s1;
      m2[i] = s2;
    }
    for (std::size_t d = 0; d <= n / 2; ++d) {
      const double m = static_cast<double>(n - d);
      const double ss = m2[d] - m1[d] * m1[d] / m;
      const double v = ss / (m * m);
      if (v < best) best = v, dbest = d;
    }
    out.i_mser = dbest;
    out.t_mser = t[dbest];
    std::vector<std::size_t> kept{dbest};
    for (std::size_t i : cand)
      if (i > dbest) kept.push_back(i);
    cand.swap(kept);
  }
  std::vector<double> z(cand.size());
  for (std::size_t c = 0; c < cand.size(); ++c) z[c] = z_at(cand[c]);
  const std::size_t need = std::max<std::size_t>(o.passes, 1);
  for (std::size_t c = 0; c + need <= cand.size(); ++c) {
    bool pass = true;
    for (std::size_t j = c; j < c + need; ++j) pass = pass && std::abs(z[j]) < o.z_crit;
    if (!pass) continue;
    out.found = true;
    out.i_start = cand[c];
    out.t_start = t[cand[c]];
    out.z = z[c];
    out.block = block_average(std::vector<double>(V.begin() + cand[c], V.end()));
    const double q = out.block.blocks > 1 ? gsl_cdf_tdist_Pinv(0.5 * (1.0 + o.level),
                                                               static_cast<double>(out.block.blocks - 1))
                                          : kNaN;
    out.mean = Estimate{out.block.mean, out.block.se, out.block.mean - q * out.block.se,
                        out.block.mean + q * out.block.se};
    return out;
  }
  return out;
}

std::vector<LocalExponent> local_exponents(const std::vector<double>& t, const std::vector<double>& d,
                                           double windows_per_decade, std::size_t min_points) {
  if (t.size() != d.size()) throw InputError("local exponents: t and d differ in length");
  std::vector<double> lt, ld;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > 0.0 && d[i] > 0.0) lt.push_back(std::log10(t[i])), ld.push_back(std::log10(d[i]));
  std::vector<LocalExponent> out;
  if (lt.size() < std::max<std::size_t>(min_points, 2)) return out;
  const double w = 1.0 / windows_per_decade;
  const double lo = lt.front();
  std::size_t i = 0;
  for (int k = 0; i < lt.size(); ++k) {
    const double a = lo + k * w, b = a + w;
    std::vector<double> x, y;
    while (i < lt.size() && lt[i] < b) {
      if (lt[i] >= a) x.push_back(lt[i]), y.push_back(ld[i]);
      ++i;
    }
    if (x.size() < std::max<std::size_t>(min_points, 2)) continue;
    const Slope s = ols_slope(x, y);
    double mx = 0;
    for (double v : x) mx += v;
    out.push_back({std::pow(10.0, mx / x.size()), s.b, s.se, x.size()});
  }
  return out;
}

std::string classify_exponent(double e) {
  if (!std::isfinite(e)) return "undetermined";
  if (e < 0.15) return "trapped";
  if (e < 0.35) return "subdiffusive";
  if (e <= 0.65) return "diffusive";
  return "superdiffusive";
}

double late_window_start(const std::vector<double>& t_positive) {
  if (t_positive.empty()) return kNaN;
  if (t_positive.back() / t_positive.front() >= 10.0) return t_positive.back() / 10.0;
  return t_positive[t_positive.size() / 2];
}

Motion classify_transverse(const std::vector<double>& t, const std::vector<double>& d,
                           std::optional<double> t_from, double level) {
  if (t.size() != d.size()) throw InputError("transverse class: t and d differ in length");
  Motion m;
  std::vector<double> pt, pd;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] > 0.0 && d[i] > 0.0) pt.push_back(t[i]), pd.push_back(d[i]);
  if (pt.size() < 3) return m;
  const double from = t_from ? *t_from : late_window_start(pt);
  std::vector<double> x, y;
  for (std::size_t i = 0; i < pt.size(); ++i)
    if (pt[i] >= from) x.push_back(std::log(pt[i])), y.push_back(std::log(pd[i]));
  if (x.size() < 3) return m;
  const Slope s = ols_slope(x, y);
  const double z = gsl_cdf_tdist_Pinv(0.5 * (1.0 + level), static_cast<double>(x.size() - 2));
  m.exponent = Estimate{s.b, s.se, s.b - z * s.se, s.b + z * s.se};
  m.label = classify_exponent(s.b);
  return m;
}

}  // namespace imd::analysis
