// The fits' linear algebra against independent computations: GSL's weighted linear least squares
// (gsl_multifit_wlinear, by SVD) for the line, the weighted mean and the log-log slope, and for the
// nonlinear fits the covariance (J^T W J)^-1 from a Jacobian formed here (analytic, or central
// differences), pushed through the delta method by hand.
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_fit.h>
#include <gsl/gsl_multifit.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "intrudermd/analysis/analysis.hpp"

using namespace imd::analysis;

namespace {

// Weighted linear least squares by GSL: coefficients and the unscaled covariance (X^T W X)^-1.
struct GslFit {
  std::vector<double> c;
  std::vector<std::vector<double>> cov;
  double chi2 = 0.0;
};
GslFit gsl_wlinear(const std::vector<std::vector<double>>& X, const std::vector<double>& y,
                   const std::vector<double>& w) {
  const std::size_t n = X.size(), p = X.front().size();
  gsl_matrix* A = gsl_matrix_alloc(n, p);
  gsl_vector *gy = gsl_vector_alloc(n), *gw = gsl_vector_alloc(n), *c = gsl_vector_alloc(p);
  gsl_matrix* cov = gsl_matrix_alloc(p, p);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < p; ++j) gsl_matrix_set(A, i, j, X[i][j]);
    gsl_vector_set(gy, i, y[i]);
    gsl_vector_set(gw, i, w[i]);
  }
  gsl_multifit_linear_workspace* ws = gsl_multifit_linear_alloc(n, p);
  GslFit out;
  EXPECT_EQ(gsl_multifit_wlinear(A, gw, gy, c, cov, &out.chi2, ws), 0);
  out.c.resize(p);
  out.cov.assign(p, std::vector<double>(p));
  for (std::size_t j = 0; j < p; ++j) {
    out.c[j] = gsl_vector_get(c, j);
    for (std::size_t k = 0; k < p; ++k) out.cov[j][k] = gsl_matrix_get(cov, j, k);
  }
  gsl_multifit_linear_free(ws);
  gsl_matrix_free(cov);
  gsl_vector_free(c);
  gsl_vector_free(gw);
  gsl_vector_free(gy);
  gsl_matrix_free(A);
  return out;
}

void expect_rel(double got, double want, double tol, const char* what) {
  EXPECT_LE(std::fabs(got - want), tol * std::fabs(want)) << what << ": " << got << " against " << want;
}

std::vector<double> logspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = a * std::pow(b / a, i / double(n - 1));
  return v;
}

// Synthetic y = a + b x with errors se_i = 0.5 + |x_i - x_0| / span.
struct LineData {
  std::vector<double> x, y, se, w;
};
LineData line_data(double x0, double span, int n, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  LineData d;
  for (int i = 0; i < n; ++i) {
    const double x = x0 + span * i / (n - 1), s = 0.5 + std::fabs(x - x0) / span;
    d.x.push_back(x);
    d.y.push_back(3.0 - 2.0 * (x - x0) / span + s * g(rng));
    d.se.push_back(s);
    d.w.push_back(1.0 / (s * s));
  }
  return d;
}

// The covariance (J^T W J)^-1 of the nonlinear fit f(x; p) at p, J by central differences.
std::vector<std::vector<double>> nonlinear_cov(
    const std::function<double(double, const std::vector<double>&)>& f, const std::vector<double>& x,
    const std::vector<double>& se, const std::vector<double>& p) {
  std::vector<std::vector<double>> J(x.size(), std::vector<double>(p.size()));
  for (std::size_t j = 0; j < p.size(); ++j) {
    const double h = 1e-5 * std::max(1.0, std::fabs(p[j]));
    std::vector<double> up = p, dn = p;
    up[j] += h;
    dn[j] -= h;
    for (std::size_t i = 0; i < x.size(); ++i) J[i][j] = (f(x[i], up) - f(x[i], dn)) / (2.0 * h);
  }
  std::vector<double> w, zero(x.size(), 0.0);
  for (double s : se) w.push_back(1.0 / (s * s));
  return gsl_wlinear(J, zero, w).cov;
}

}  // namespace

// The line's coefficients and errors are GSL's (SVD) to round-off, also where x's offset makes
// the normal equations lose half the digits (x in [1e5, 1e5 + 1]: X^T W X has condition ~1e21).
TEST(LeastSquaresLine, EqualsGslWeightedLinearFitWithAbsoluteAndScaledErrors) {
  std::mt19937_64 rng(41);
  for (const double x0 : {0.0, 1e5}) {
    const LineData d = line_data(x0, 1.0, 9, rng);
    std::vector<std::vector<double>> X;
    for (double x : d.x) X.push_back({1.0, x});
    const GslFit g = gsl_wlinear(X, d.y, d.w);
    const double tol = x0 == 0.0 ? 1e-13 : 1e-9;
    const LineFit a = fit_line(d.x, d.y, d.se);
    ASSERT_TRUE(a.ok);
    expect_rel(a.intercept.value, g.c[0], tol, "intercept");
    expect_rel(a.slope.value, g.c[1], tol, "slope");
    expect_rel(a.intercept.se, std::sqrt(g.cov[0][0]), tol, "intercept se");
    expect_rel(a.slope.se, std::sqrt(g.cov[1][1]), tol, "slope se");
    expect_rel(a.q.chi2, g.chi2, tol, "chi2");
    EXPECT_EQ(a.q.dof, 7);
    const double zn = gsl_cdf_ugaussian_Pinv(0.975);
    expect_rel(a.slope.hi - a.slope.lo, 2.0 * zn * std::sqrt(g.cov[1][1]), tol, "slope interval (normal)");
    // Scaled by the scatter: covariance times chi2/dof, Student t quantiles.
    FitOptions scaled;
    scaled.absolute_sigma = false;
    const LineFit s = fit_line(d.x, d.y, d.se, scaled);
    ASSERT_TRUE(s.ok);
    const double c = g.chi2 / 7.0, zt = gsl_cdf_tdist_Pinv(0.975, 7.0);
    expect_rel(s.slope.value, g.c[1], tol, "slope (scaled)");
    expect_rel(s.slope.se, std::sqrt(g.cov[1][1] * c), tol, "slope se (scaled)");
    expect_rel(s.intercept.se, std::sqrt(g.cov[0][0] * c), tol, "intercept se (scaled)");
    expect_rel(s.slope.hi - s.slope.lo, 2.0 * zt * std::sqrt(g.cov[1][1] * c), tol, "slope interval (t)");
  }
}

TEST(LeastSquaresLine, EqualAbscissaeHaveNoLine) {
  const LineFit l = fit_line({2.0, 2.0, 2.0, 2.0}, {1.0, 2.0, 3.0, 4.0}, {1.0, 1.0, 1.0, 1.0});
  EXPECT_FALSE(l.ok);
  EXPECT_TRUE(std::isnan(l.slope.value));
}

TEST(LeastSquaresMean, EqualsGslWeightedFitOfAConstant) {
  std::mt19937_64 rng(5);
  const LineData d = line_data(0.0, 1.0, 7, rng);
  std::vector<std::vector<double>> X(d.y.size(), std::vector<double>{1.0});
  const GslFit g = gsl_wlinear(X, d.y, d.w);
  const MeanFit m = weighted_mean(d.y, d.se);
  ASSERT_TRUE(m.ok);
  expect_rel(m.mean.value, g.c[0], 1e-14, "mean");
  expect_rel(m.mean.se, std::sqrt(g.cov[0][0]), 1e-14, "mean se");
  expect_rel(m.q.chi2, g.chi2, 1e-13, "chi2");
  EXPECT_EQ(m.q.dof, 6);
}

// The late log-log slope of classify_transverse is the unweighted least-squares slope with its
// error from the scatter (gsl_fit_linear).
TEST(LeastSquaresSlope, LateExponentEqualsGslUnweightedFit) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 0.05);
  const std::vector<double> t = logspace(0.1, 100.0, 40);
  std::vector<double> d, x, y;
  for (double v : t) d.push_back(0.3 * std::pow(v, 0.5) * std::exp(g(rng)));
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] >= 1.0) x.push_back(std::log(t[i])), y.push_back(std::log(d[i]));
  double c0, c1, cov00, cov01, cov11, sumsq;
  ASSERT_EQ(gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq), 0);
  const Motion m = classify_transverse(t, d, 1.0);
  expect_rel(m.exponent.value, c1, 1e-13, "slope");
  expect_rel(m.exponent.se, std::sqrt(cov11), 1e-12, "slope se");
}

// The power law's errors are those of (J^T W J)^-1 with the analytic Jacobian at the optimum;
// GSL's finite-difference Jacobian leaves a relative error of order sqrt(machine epsilon).
TEST(LeastSquaresNonlinear, PowerLawCovarianceIsTheInverseOfJtWJ) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::vector<double> x = logspace(1.0, 1000.0, 12);
  std::vector<double> y, se;
  for (double v : x) {
    const double t = 2.0 * std::pow(v, 0.7), s = 0.05 * t;
    y.push_back(t + s * g(rng));
    se.push_back(s);
  }
  const PowerLawFit f = fit_power_law(x, y, se);
  ASSERT_TRUE(f.ok);
  std::vector<std::vector<double>> J;
  std::vector<double> w, r;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double m = f.A.value * std::pow(x[i], f.beta.value);
    J.push_back({m / f.A.value, m * std::log(x[i])});
    w.push_back(1.0 / (se[i] * se[i]));
    r.push_back(y[i] - m);
  }
  // At the optimum the weighted residuals are orthogonal to the Jacobian's columns.
  for (std::size_t j = 0; j < 2; ++j) {
    double grad = 0.0, scale = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i)
      grad += J[i][j] * w[i] * r[i], scale += std::fabs(J[i][j] * w[i] * r[i]);
    EXPECT_LE(std::fabs(grad), 1e-8 * scale) << "gradient " << j;
  }
  const GslFit c = gsl_wlinear(J, std::vector<double>(x.size(), 0.0), w);
  expect_rel(f.A.se, std::sqrt(c.cov[0][0]), 1e-6, "A se");
  expect_rel(f.beta.se, std::sqrt(c.cov[1][1]), 1e-6, "beta se");
}

// The crossover's prefactor c1 = Vc Fc^(-a1) has var ln c1 = g^T C g, g = (-a1, 1, -ln Fc, 0) in
// (ln Fc, ln Vc, a1, a2); C from a Jacobian by central differences, the delta method by hand.
TEST(LeastSquaresNonlinear, CrossoverPrefactorErrorIsTheDeltaMethodOverTheCovariance) {
  std::mt19937_64 rng(29);
  std::normal_distribution<double> g(0.0, 1.0);
  const double Fc = 10.0, Vc = 2.0;
  const std::vector<double> F = logspace(0.1, 1000.0, 16);
  std::vector<double> V, se;
  for (double f : F) {
    const double t = crossover_model(f, Fc, Vc, 1.0, 0.5, 2.0), s = 0.02 * t;
    V.push_back(t + s * g(rng));
    se.push_back(s);
  }
  const CrossoverFit c = fit_crossover(F, V, se);
  ASSERT_TRUE(c.ok);
  const std::vector<double> p{std::log(c.F_cross.value), std::log(c.V_cross.value), c.small_exponent.value,
                              c.large_exponent.value};
  const auto model = [](double x, const std::vector<double>& q) {
    return crossover_model(x, std::exp(q[0]), std::exp(q[1]), q[2], q[3], 2.0);
  };
  const auto C = nonlinear_cov(model, F, se, p);
  const double tol = 1e-5;
  expect_rel(c.F_cross.se / c.F_cross.value, std::sqrt(C[0][0]), tol, "se of ln F_cross");
  expect_rel(c.V_cross.se / c.V_cross.value, std::sqrt(C[1][1]), tol, "se of ln V_cross");
  expect_rel(c.small_exponent.se, std::sqrt(C[2][2]), tol, "se of a1");
  expect_rel(c.large_exponent.se, std::sqrt(C[3][3]), tol, "se of a2");
  auto var_ln_c = [&](std::size_t ia, double a) {
    std::vector<double> gr{-a, 1.0, 0.0, 0.0};
    gr[ia] = -p[0];
    double v = 0.0;
    for (std::size_t i = 0; i < 4; ++i)
      for (std::size_t j = 0; j < 4; ++j) v += gr[i] * C[i][j] * gr[j];
    return v;
  };
  expect_rel(c.small_prefactor.se / c.small_prefactor.value, std::sqrt(var_ln_c(2, p[2])), tol,
             "se of ln c1");
  expect_rel(c.large_prefactor.se / c.large_prefactor.value, std::sqrt(var_ln_c(3, p[3])), tol,
             "se of ln c2");
  expect_rel(c.small_prefactor.value, std::exp(p[1] - p[2] * p[0]), 1e-12, "c1");
}

// The divergence fit's covariance of gamma and phi_J is the (gamma, phi_J) element of
// (J^T W J)^-1 in (ln C, gamma, phi_J).
TEST(LeastSquaresNonlinear, DivergenceCovarianceOfGammaAndPhiJ) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::vector<double> phi{0.04, 0.08, 0.12, 0.16, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45};
  std::vector<double> y, se;
  for (double p : phi) {
    const double t = 2.0 * std::pow(0.48 - p, -1.75), s = 0.03 * t;
    y.push_back(t + s * g(rng));
    se.push_back(s);
  }
  const DivergenceFit f = fit_divergence(phi, y, se);
  ASSERT_TRUE(f.ok);
  const auto model = [](double x, const std::vector<double>& q) {
    return std::exp(q[0]) * std::pow(q[2] - x, -q[1]);
  };
  const auto C = nonlinear_cov(model, phi, se, {std::log(f.C.value), f.gamma.value, f.phi_J.value});
  const double tol = 1e-5;
  expect_rel(f.gamma.se, std::sqrt(C[1][1]), tol, "se of gamma");
  expect_rel(f.phi_J.se, std::sqrt(C[2][2]), tol, "se of phi_J");
  expect_rel(f.cov_gamma_phi_J, C[1][2], tol, "cov(gamma, phi_J)");
}
