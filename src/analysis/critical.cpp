// Creep: the bracket of the critical force and the fit V = A (F - F_c)^beta (analysis.hpp).
#include <algorithm>
#include <cmath>
#include <numeric>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"
#include "least_squares.hpp"

namespace imd::analysis {

using namespace detail;

double creep_model(double F, double F_c, double A, double beta) {
  return F > F_c ? A * std::pow(F - F_c, beta) : 0.0;
}

CriticalForce fit_critical_force(const std::vector<double>& F, const std::vector<double>& V,
                                 const std::vector<double>& se, const CriticalOptions& o) {
  check_sizes(F, V, "critical-force fit");
  if (se.size() != V.size())
    throw InputError("critical-force fit: needs a standard error per point (" + std::to_string(se.size()) +
                     " for " + std::to_string(V.size()) + " points)");
  bool scaled = false;
  const std::vector<double> sig = sigmas(V, se, scaled, o);
  CriticalForce out;
  std::vector<std::size_t> idx(F.size());
  std::iota(idx.begin(), idx.end(), std::size_t{0});
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return F[a] < F[b]; });
  const std::size_t n = idx.size();
  if (n < 2) return out;
  auto stuck = [&](std::size_t i) { return std::fabs(V[i]) <= o.z * sig[i]; };
  auto moving = [&](std::size_t i) { return V[i] > o.z * sig[i]; };

  // The moving run: from the largest force down while every point moves.
  std::size_t first_moving = n;
  while (first_moving > 0 && moving(idx[first_moving - 1])) --first_moving;
  out.moving = n - first_moving;
  if (out.moving > 0) out.F_moving = F[idx[first_moving]];
  for (std::size_t j = 0; j < first_moving; ++j) {
    if (stuck(idx[j])) {
      ++out.stuck;
      out.F_stuck = F[idx[j]];
    } else {
      ++out.outliers;
    }
  }
  if (out.stuck == 0) return out;
  if (out.moving == 0) {
    out.creep = true;
    return out;
  }

  {
    const double chi2 = origin_line(F, V, sig, idx, first_moving + 1).chi2;
    out.linear = quality(chi2, static_cast<int>(first_moving));
  }
  out.creep = out.linear.p_value < o.alpha;
  if (!out.creep) return out;

  if (out.moving < 3) return out;
  std::vector<double> x, y, s;
  const std::vector<std::size_t> kept(idx.begin() + static_cast<std::ptrdiff_t>(first_moving), idx.end());
  for (std::size_t i : kept) x.push_back(F[i]), y.push_back(V[i]), s.push_back(sig[i]);
  // Start: for F_c on a grid below the smallest moving force (denser near it, down to -F_min),
  // a weighted line of ln V on ln(F - F_c); the smallest chi2 of the lines wins.
  const double Fmin = x.front();
  double best = INFINITY, Fc0 = kNaN, beta0 = kNaN, lA0 = kNaN;
  std::vector<double> lx(x.size()), ly(x.size()), lw(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    ly[i] = std::log(y[i]);
    lw[i] = std::pow(y[i] / s[i], 2);
  }
  for (int g = 1; g <= 200; ++g) {
    const double Fc = Fmin * (1.0 - 2.0 * std::pow(g / 200.0, 2));
    for (std::size_t i = 0; i < x.size(); ++i) lx[i] = std::log(x[i] - Fc);
    const Line l = weighted_line(lx, ly, lw);
    if (std::isfinite(l.chi2) && l.chi2 < best) best = l.chi2, Fc0 = Fc, beta0 = l.b, lA0 = l.a;
  }
  if (!std::isfinite(Fc0)) return out;
  const Model f = [](double xx, const std::vector<double>& p) {
    return creep_model(xx, p[0], std::exp(p[2]), p[1]);
  };
  const Nls r = nls(f, x, y, s, {Fc0, beta0, lA0});
  if (!r.ok) return out;
  const IntervalRule rule = interval_rule(o, scaled, r.dof, kept);
  out.F_c = param(r, 0, rule);
  out.beta = param(r, 1, rule);
  out.A = exp_of(param(r, 2, rule));
  out.q = quality(r.chi2, r.dof);
  out.fit_ok = std::isfinite(out.F_c.se) && std::isfinite(out.beta.se) && std::isfinite(out.A.se);
  const double lo = std::isfinite(out.F_stuck) ? out.F_stuck : -INFINITY;
  out.F_c_in_bracket = out.F_c.value >= lo && out.F_c.value <= out.F_moving;
  return out;
}

}  // namespace imd::analysis
