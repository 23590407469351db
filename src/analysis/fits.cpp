// Weighted fits with standard errors and confidence intervals: line, mean, power law, crossover,
// mobility, divergence. The least squares machinery is in least_squares.cpp (nonlinear) and
// linear_least_squares.cpp.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <utility>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"
#include "least_squares.hpp"

namespace imd::analysis {

using namespace detail;

// ------------------------------------------------------------------------------------------------

namespace {

Eigen::Map<const Eigen::VectorXd> column(const std::vector<double>& v) {
  return {v.data(), static_cast<Eigen::Index>(v.size())};
}

// Coefficient j of a linear fit f with dof degrees of freedom, interval by `rule`.
Estimate coefficient(const LinearLsq& f, Eigen::Index j, int dof, const IntervalRule& rule) {
  const double se = std::sqrt(cov_scale(f.chi2, dof, rule.scaled) * f.cov(j, j));
  return rule.interval(f.c(j), se, rule.dof(f.cov, f.jw, Eigen::VectorXd::Unit(f.cov.rows(), j)));
}

}  // namespace

LineFit fit_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& se,
                 const FitOptions& o) {
  check_sizes(x, y, "line fit");
  bool scaled = false;
  const std::vector<double> sig = sigmas(y, se, scaled, o);
  LineFit out;
  if (x.size() < 2) return out;
  const auto n = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd X(n, 2);
  X.col(0).setOnes();
  X.col(1) = column(x);
  const LinearLsq f = linear_lsq(X, column(y), column(sig).array().square().inverse().matrix());
  if (!f.ok || !std::isfinite(f.c(1))) return out;
  const int dof = static_cast<int>(x.size()) - 2;
  const IntervalRule rule = interval_rule(o, scaled, dof);
  out.intercept = coefficient(f, 0, dof, rule);
  out.slope = coefficient(f, 1, dof, rule);
  out.q = quality(f.chi2, dof);
  out.ok = std::isfinite(out.intercept.se) && std::isfinite(out.slope.se);
  return out;
}

MeanFit weighted_mean(const std::vector<double>& y, const std::vector<double>& se, const FitOptions& o) {
  bool scaled = false;
  const std::vector<double> sig = sigmas(y, se, scaled, o);
  MeanFit out;
  if (y.empty()) return out;
  const auto n = static_cast<Eigen::Index>(y.size());
  const LinearLsq f =
      linear_lsq(Eigen::MatrixXd::Ones(n, 1), column(y), column(sig).array().square().inverse().matrix());
  if (!f.ok) return out;
  const int dof = static_cast<int>(y.size()) - 1;
  out.mean = coefficient(f, 0, dof, interval_rule(o, scaled, dof));
  out.q = quality(f.chi2, dof);
  out.ok = std::isfinite(out.mean.se);
  return out;
}

PowerLawFit fit_power_law(const std::vector<double>& x, const std::vector<double>& y,
                          const std::vector<double>& se, const FitOptions& o) {
  check_sizes(x, y, "power-law fit");
  bool scaled = false;
  const std::vector<double> sig = sigmas(y, se, scaled, o);
  PowerLawFit out;
  // Start: weighted line through the logs of the positive points.
  std::vector<double> lx, ly, lw;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i] > 0.0 && y[i] > 0.0) {
      lx.push_back(std::log(x[i]));
      ly.push_back(std::log(y[i]));
      const double s = sig[i] / y[i];
      lw.push_back(1.0 / (s * s));
    }
  if (lx.size() < 2) return out;
  const Line l = weighted_line(lx, ly, lw);
  if (!std::isfinite(l.b)) return out;
  const Model f = [](double xx, const std::vector<double>& p) { return p[0] * std::pow(xx, p[1]); };
  const Nls r = nls(f, x, y, sig, {std::exp(l.a), l.b});
  if (!r.ok) return out;
  const IntervalRule rule = interval_rule(o, scaled, r.dof);
  out.A = param(r, 0, rule);
  out.beta = param(r, 1, rule);
  out.q = quality(r.chi2, r.dof);
  out.ok = std::isfinite(out.A.se) && std::isfinite(out.beta.se);
  return out;
}

namespace {

// Start of the crossover fit, (ln Fc, ln Vc): Fc on a grid over the data's range, exponents at
// their nominal values, Vc from the weighted mean of the log ratio; the best chi2 wins.
std::pair<double, double> crossover_start(const std::vector<double>& x, const std::vector<double>& y,
                                          const std::vector<double>& s, const CrossoverOptions& o) {
  const double sh = o.sharpness, a1f = o.small_exp, a2f = o.large_exp;
  const double Fmin = *std::min_element(x.begin(), x.end()), Fmax = *std::max_element(x.begin(), x.end());
  double best = INFINITY, lFc0 = 0.5 * (std::log(Fmin) + std::log(Fmax)), lVc0 = 0.0;
  for (int g = 0; g <= 40; ++g) {
    const double lFc = std::log(Fmin) - 1.0 + (std::log(Fmax) - std::log(Fmin) + 2.0) * g / 40.0;
    double sw = 0, swr = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!(y[i] > 0.0)) continue;
      const double m = crossover_model(x[i], std::exp(lFc), 1.0, a1f, a2f, sh);
      const double w = (y[i] / s[i]) * (y[i] / s[i]);
      sw += w;
      swr += w * std::log(y[i] / m);
    }
    if (!(sw > 0)) continue;
    const double lVc = swr / sw;
    double c2 = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double r = (crossover_model(x[i], std::exp(lFc), std::exp(lVc), a1f, a2f, sh) - y[i]) / s[i];
      c2 += r * r;
    }
    if (c2 < best) best = c2, lFc0 = lFc, lVc0 = lVc;
  }
  return {lFc0, lVc0};
}

// A prefactor c = Vc Fc^(-a) of the crossover fit r in (ln Fc, ln Vc[, a1, a2]), a its exponent
// (index ia among the parameters when they are free): ln c = p1 - a p0, its error by the delta
// method over the covariance, var ln c = g^T C g with g its gradient in the parameters.
Estimate prefactor(const Nls& r, Eigen::Index ia, double a, bool fixed_exponents, const IntervalRule& rule) {
  Eigen::VectorXd gr = Eigen::VectorXd::Zero(r.cov.rows());
  gr(0) = -a;
  gr(1) = 1.0;
  if (!fixed_exponents) gr(ia) = -r.p[0];
  const double var = gr.dot(r.cov * gr);
  return exp_of(rule.interval(r.p[1] - a * r.p[0], std::sqrt(var * cov_scale(r.chi2, r.dof, rule.scaled)),
                              rule.dof(r.cov, r.jw, gr)));
}

}  // namespace

double crossover_model(double F, double Fc, double Vc, double a1, double a2, double s) {
  const double u = std::log(F / Fc);
  // log of (e^{-s a1 u} + e^{-s a2 u}), stable for large |u|
  const double e1 = -s * a1 * u, e2 = -s * a2 * u;
  const double m = std::max(e1, e2);
  const double lse = m + std::log(std::exp(e1 - m) + std::exp(e2 - m));
  return Vc * std::exp(-lse / s);
}

CrossoverFit fit_crossover(const std::vector<double>& F, const std::vector<double>& V,
                           const std::vector<double>& se, const CrossoverOptions& o) {
  check_sizes(F, V, "crossover fit");
  bool scaled = false;
  const std::vector<double> sig = sigmas(V, se, scaled, o);
  CrossoverFit out;
  out.sharpness = o.sharpness;
  std::vector<double> x, y, s;
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < F.size(); ++i)
    if (F[i] > 0.0) {
      kept.push_back(i);
      x.push_back(F[i]);
      y.push_back(V[i]);
      s.push_back(sig[i]);
    }
  const std::size_t np = o.fix_exponents ? 2 : 4;
  if (x.size() < np + (o.fix_exponents ? 0 : 1)) return out;
  const double sh = o.sharpness, a1f = o.small_exp, a2f = o.large_exp;
  const double Fmin = *std::min_element(x.begin(), x.end()), Fmax = *std::max_element(x.begin(), x.end());
  const auto [lFc0, lVc0] = crossover_start(x, y, s, o);
  Model f;
  std::vector<double> p0;
  if (o.fix_exponents) {
    f = [=](double xx, const std::vector<double>& p) {
      return crossover_model(xx, std::exp(p[0]), std::exp(p[1]), a1f, a2f, sh);
    };
    p0 = {lFc0, lVc0};
  } else {
    f = [=](double xx, const std::vector<double>& p) {
      return crossover_model(xx, std::exp(p[0]), std::exp(p[1]), p[2], p[3], sh);
    };
    p0 = {lFc0, lVc0, a1f, a2f};
  }
  const Nls r = nls(f, x, y, s, p0);
  if (!r.ok) return out;
  const IntervalRule rule = interval_rule(o, scaled, r.dof, kept);
  out.F_cross = exp_of(param(r, 0, rule));
  out.V_cross = exp_of(param(r, 1, rule));
  if (o.fix_exponents) {
    out.small_exponent = Estimate{a1f, 0.0, a1f, a1f};
    out.large_exponent = Estimate{a2f, 0.0, a2f, a2f};
  } else {
    out.small_exponent = param(r, 2, rule);
    out.large_exponent = param(r, 3, rule);
  }
  out.small_prefactor = prefactor(r, 2, out.small_exponent.value, o.fix_exponents, rule);
  out.large_prefactor = prefactor(r, 3, out.large_exponent.value, o.fix_exponents, rule);
  out.cross_in_range = out.F_cross.value >= Fmin && out.F_cross.value <= Fmax;
  out.q = quality(r.chi2, r.dof);
  out.ok = std::isfinite(out.F_cross.se) && std::isfinite(out.small_exponent.se) &&
           std::isfinite(out.large_exponent.se);
  return out;
}

MobilityFit fit_mobility(const std::vector<double>& F, const std::vector<double>& V,
                         const std::vector<double>& se, const MobilityOptions& o) {
  check_sizes(F, V, "mobility fit");
  bool scaled = false;
  const std::vector<double> sig = sigmas(V, se, scaled, o);
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < F.size(); ++i)
    if (F[i] > 0.0) idx.push_back(i);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return F[a] < F[b]; });
  MobilityFit out;
  const std::size_t mmin = std::max<std::size_t>(o.min_points, 1);
  for (std::size_t m = idx.size(); m >= mmin && m > 0; --m) {
    const OriginLine line = origin_line(F, V, sig, idx, m);
    const double mu = line.mu, chi2 = line.chi2;
    const int dof = static_cast<int>(m) - 1;
    const FitQuality q = quality(chi2, dof);
    bool linear = scaled ? true : (dof == 0 || q.p_value >= o.alpha);
    Estimate slope;
    const std::vector<std::size_t> kept(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(m));
    if (linear && m >= 3) {
      std::vector<double> x, y, s;
      for (std::size_t i : kept) {
        x.push_back(F[i]);
        y.push_back(V[i]);
        s.push_back(sig[i]);
      }
      // The linear set is chosen with the errors taken as known (normal quantile): a test that
      // only fails to reject admits more forces as its interval widens, and with few seeds the t
      // interval would take in forces at the crossover, whose small relative errors then set mu.
      // The slope and mu quoted for the chosen set take the t quantile of their seeds.
      FitOptions test = o;
      test.point_dof.clear();
      const std::vector<double> s_fit = se.empty() ? std::vector<double>{} : s;
      const PowerLawFit chosen = fit_power_law(x, y, s_fit, test);
      linear = chosen.ok && chosen.beta.contains(1.0);
      if (linear) {
        FitOptions sub = o;
        sub.point_dof = interval_rule(o, scaled, 0, kept).point_dof;
        slope = fit_power_law(x, y, s_fit, sub).beta;
      }
    }
    if (!linear) continue;
    out.found = true;
    out.n_linear = m;
    out.F_max_linear = F[idx[m - 1]];
    out.slope = slope;
    out.q = q;
    const double var = line.var_mu * cov_scale(chi2, dof, scaled);
    const IntervalRule rule = interval_rule(o, scaled, dof, kept);
    const Eigen::MatrixXd cov = Eigen::MatrixXd::Constant(1, 1, line.var_mu);
    out.mu = rule.interval(mu, std::sqrt(var), rule.dof(cov, line.jw, Eigen::VectorXd::Ones(1)));
    return out;
  }
  return out;
}

DivergenceFit fit_divergence(const std::vector<double>& phi, const std::vector<double>& inv_mu,
                             const std::vector<double>& se, std::optional<double> phi_J_fixed,
                             const FitOptions& o) {
  check_sizes(phi, inv_mu, "divergence fit");
  bool scaled = false;
  const std::vector<double> sig = sigmas(inv_mu, se, scaled, o);
  DivergenceFit out;
  out.phi_J_fixed = phi_J_fixed.has_value();
  std::vector<double> x, y, s;
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < phi.size(); ++i)
    if (inv_mu[i] > 0.0) {
      kept.push_back(i);
      x.push_back(phi[i]);
      y.push_back(inv_mu[i]);
      s.push_back(sig[i]);
    }
  const std::size_t np = out.phi_J_fixed ? 2 : 3;
  if (x.size() < np + 1) return out;
  const double pmax = *std::max_element(x.begin(), x.end());
  if (out.phi_J_fixed && !(*phi_J_fixed > pmax))
    throw InputError("divergence fit: fixed phi_J " + std::to_string(*phi_J_fixed) +
                     " is not above the largest phi " + std::to_string(pmax));
  // Start: log(1/mu) = log C - gamma log(phi_J - phi), a weighted line for each phi_J on a grid.
  auto line_at = [&](double pj) {
    std::vector<double> lx, ly, lw;
    for (std::size_t i = 0; i < x.size(); ++i) {
      lx.push_back(std::log(pj - x[i]));
      ly.push_back(std::log(y[i]));
      const double r = s[i] / y[i];
      lw.push_back(1.0 / (r * r));
    }
    return weighted_line(lx, ly, lw);
  };
  double pj0 = out.phi_J_fixed ? *phi_J_fixed : kNaN;
  if (!out.phi_J_fixed) {
    double best = INFINITY;
    for (int g = 1; g <= 400; ++g) {
      const double pj = pmax + 1.0 * std::pow(g / 400.0, 3.0);
      const Line l = line_at(pj);
      if (std::isfinite(l.chi2) && l.chi2 < best) best = l.chi2, pj0 = pj;
    }
  }
  const Line l0 = line_at(pj0);
  if (!std::isfinite(l0.b)) return out;
  Nls r;
  if (out.phi_J_fixed) {
    const double pj = pj0;
    r = nls(
        [pj](double xx, const std::vector<double>& p) { return std::exp(p[0]) * std::pow(pj - xx, -p[1]); },
        x, y, s, {l0.a, -l0.b});
  } else {
    r = nls(
        [](double xx, const std::vector<double>& p) {
          const double d = p[2] - xx;
          return d > 0.0 ? std::exp(p[0]) * std::pow(d, -p[1]) : 1e100;
        },
        x, y, s, {l0.a, -l0.b, pj0});
  }
  if (!r.ok) return out;
  const IntervalRule rule = interval_rule(o, scaled, r.dof, kept);
  out.C = exp_of(param(r, 0, rule));
  out.gamma = param(r, 1, rule);
  if (out.phi_J_fixed)
    out.phi_J = Estimate{pj0, 0.0, pj0, pj0};
  else {
    out.phi_J = param(r, 2, rule);
    out.cov_gamma_phi_J = r.cov(1, 2) * cov_scale(r.chi2, r.dof, scaled);
  }
  out.q = quality(r.chi2, r.dof);
  out.ok = std::isfinite(out.gamma.se) && std::isfinite(out.phi_J.se);
  return out;
}

}  // namespace imd::analysis
