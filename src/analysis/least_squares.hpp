#pragma once
// Internal to src/analysis: the weighted least squares, nonlinear (GSL trust region,
// least_squares.cpp) and linear (Eigen QR, linear_least_squares.cpp), and the small pieces every
// fit shares, so that each fit (fits.cpp, critical.cpp) only states its model and its start.
#include "eigen.hpp"
#include <cstddef>
#include <functional>
#include <vector>

#include "intrudermd/analysis/analysis.hpp"

namespace imd::analysis::detail {

using Model = std::function<double(double x, const std::vector<double>& p)>;

struct Nls {
  bool ok = false;
  std::vector<double> p;
  Eigen::MatrixXd cov;  // unscaled (J^T W J)^-1
  Eigen::MatrixXd jw;   // the Jacobian of the weighted residuals (m_i - y_i) / sig_i, n x np
  double chi2 = kNaN;
  int dof = 0;
};
// Minimises sum ((f(x_i; p) - y_i) / sig_i)^2 from p0 (finite-difference Jacobian). A model value
// that is not finite counts as a large finite residual, so a model may refuse a parameter region.
Nls nls(const Model& f, const std::vector<double>& x, const std::vector<double>& y,
        const std::vector<double>& sig, const std::vector<double>& p0);

// Sigmas to use (unit if none given) and whether the covariance is to be scaled by chi2/dof.
std::vector<double> sigmas(const std::vector<double>& y, const std::vector<double>& se, bool& scaled,
                           const FitOptions& o);
FitQuality quality(double chi2, int dof);

// How a fit's intervals get their quantile (analysis.hpp, "Conventions"): scaled, the t quantile
// of the fit's dof; absolute with point dof, the Welch-Satterthwaite dof of the estimate's linear
// combination of the points; absolute without, the normal quantile.
struct IntervalRule {
  double level = 0.95;
  bool scaled = false;
  int fit_dof = 0;
  std::vector<double> point_dof;  // of the points fitted, in their order; empty: known errors
  double cap = INFINITY;
  // The dof of the estimate g . p of a fit with unscaled covariance cov and weighted Jacobian jw:
  // the estimate moves by (cov jw^T)_i . g per unit sig_i of point i.
  double dof(const Eigen::MatrixXd& cov, const Eigen::MatrixXd& jw, const Eigen::VectorXd& g) const;
  Estimate interval(double value, double se, double dof) const;
};
// The rule of a fit over the points `kept` of its arguments (all of them when kept is empty).
IntervalRule interval_rule(const FitOptions& o, bool scaled, int fit_dof,
                           const std::vector<std::size_t>& kept = {});
// The parameter j's estimate from an Nls result (covariance scaled by chi2/dof if asked).
Estimate param(const Nls& r, std::size_t j, const IntervalRule& rule);
// exp of a log-parameter estimate: interval from the log, se by the delta method.
Estimate exp_of(const Estimate& l);
void check_sizes(const std::vector<double>& x, const std::vector<double>& y, const char* what);

// The covariance scale: chi2/dof when the errors are scaled by the scatter, 1 with absolute errors.
double cov_scale(double chi2, int dof, bool scaled);

// Weighted linear least squares: the c minimising sum_i w_i (y_i - X_i c)^2, from a column-pivoting
// Householder QR of W^(1/2) X (the normal equations would square X's condition number), and its
// unscaled covariance (X^T W X)^-1 = P R^-1 R^-T P^T. Not ok when X or w is not finite, a weight is
// not positive, or X has fewer rows than columns or is rank deficient; a y that is not finite
// gives coefficients and chi2 that are not finite.
struct LinearLsq {
  bool ok = false;
  Eigen::VectorXd c;
  Eigen::MatrixXd cov;
  Eigen::MatrixXd jw;  // W^(1/2) X
  double chi2 = kNaN;
};
LinearLsq linear_lsq(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& w);

// Weighted straight line y = a + b x (weights w = 1/sigma^2); var_a, var_b unscaled.
struct Line {
  double a = kNaN, b = kNaN, chi2 = kNaN, var_a = kNaN, var_b = kNaN;
};
Line weighted_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w);

// Weighted line through the origin, V = mu F, over the points idx[0 .. m) (sigmas sig): the
// mobility's linear regime and the creep test's "is it Stokes after all" both ask this.
struct OriginLine {
  double mu = kNaN, chi2 = kNaN, var_mu = kNaN;  // var_mu = 1 / sum w F^2 (unscaled)
  Eigen::MatrixXd jw;                            // W^(1/2) F of the points used
};
OriginLine origin_line(const std::vector<double>& F, const std::vector<double>& V,
                       const std::vector<double>& sig, const std::vector<std::size_t>& idx, std::size_t m);

// Unweighted least-squares slope of y on x; its standard error is NaN below 3 points.
struct Slope {
  double b = kNaN, se = kNaN;
};
Slope ols_slope(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace imd::analysis::detail
