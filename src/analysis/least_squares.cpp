// Weighted nonlinear least squares and the pieces the fits share (least_squares.hpp).
#include "least_squares.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "intrudermd/analysis/seed_stats.hpp"
#include "intrudermd/base/errors.hpp"

namespace imd::analysis::detail {

namespace {

struct NlsData {
  const Model* f;
  const std::vector<double>* x;
  const std::vector<double>* y;
  const std::vector<double>* sig;
  std::vector<double> p;
};

int residuals(const gsl_vector* p, void* data, gsl_vector* r) {
  auto* d = static_cast<NlsData*>(data);
  for (std::size_t j = 0; j < d->p.size(); ++j) d->p[j] = gsl_vector_get(p, j);
  for (std::size_t i = 0; i < d->x->size(); ++i) {
    double m = (*d->f)((*d->x)[i], d->p);
    if (!std::isfinite(m)) m = 1e100;  // outside the model's domain: a large, finite residual
    gsl_vector_set(r, i, (m - (*d->y)[i]) / (*d->sig)[i]);
  }
  return GSL_SUCCESS;
}

}  // namespace

Nls nls(const Model& f, const std::vector<double>& x, const std::vector<double>& y,
        const std::vector<double>& sig, const std::vector<double>& p0) {
  Nls out;
  const std::size_t n = x.size(), np = p0.size();
  if (n < np) return out;
  gsl_set_error_handler_off();
  NlsData data{&f, &x, &y, &sig, p0};
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = residuals;
  fdf.df = nullptr;  // finite-difference Jacobian
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = np;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, n, np);
  gsl_vector_const_view v0 = gsl_vector_const_view_array(p0.data(), np);
  gsl_multifit_nlinear_init(&v0.vector, &fdf, w);
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(500, 1e-12, 1e-12, 1e-12, nullptr, nullptr, &info, w);
  gsl_matrix* cov = gsl_matrix_alloc(np, np);
  const gsl_matrix* jac = gsl_multifit_nlinear_jac(w);
  gsl_multifit_nlinear_covar(jac, 0.0, cov);
  const gsl_vector* r = gsl_multifit_nlinear_residual(w);
  double chi2 = 0.0;
  gsl_blas_ddot(r, r, &chi2);
  out.p.resize(np);
  const auto m = static_cast<Eigen::Index>(np);
  out.cov.resize(m, m);
  out.jw.resize(static_cast<Eigen::Index>(n), m);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < np; ++j)
      out.jw(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = gsl_matrix_get(jac, i, j);
  for (std::size_t j = 0; j < np; ++j) {
    out.p[j] = gsl_vector_get(gsl_multifit_nlinear_position(w), j);
    for (std::size_t k = 0; k < np; ++k)
      out.cov(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(k)) = gsl_matrix_get(cov, j, k);
  }
  out.chi2 = chi2;
  out.dof = static_cast<int>(n) - static_cast<int>(np);
  // GSL_ENOPROG: no further reduction possible, as at a minimum reached within round-off.
  out.ok = (status == GSL_SUCCESS || status == GSL_EMAXITER || status == GSL_ENOPROG) &&
           std::isfinite(chi2) && chi2 < 1e150;
  out.ok = out.ok && out.cov.allFinite();
  gsl_matrix_free(cov);
  gsl_multifit_nlinear_free(w);
  return out;
}

std::vector<double> sigmas(const std::vector<double>& y, const std::vector<double>& se, bool& scaled,
                           const FitOptions& o) {
  scaled = !o.absolute_sigma || se.empty();
  if (se.empty()) return std::vector<double>(y.size(), 1.0);
  if (se.size() != y.size())
    throw InputError("fit: se has " + std::to_string(se.size()) + " entries for " + std::to_string(y.size()) +
                     " points");
  for (double s : se)
    if (!(s > 0.0)) throw InputError("fit: standard errors must be positive");
  return se;
}

double IntervalRule::dof(const Eigen::MatrixXd& cov, const Eigen::MatrixXd& jw,
                         const Eigen::VectorXd& g) const {
  if (scaled) return fit_dof > 0 ? static_cast<double>(fit_dof) : kNaN;
  if (point_dof.empty()) return INFINITY;
  if (static_cast<std::size_t>(jw.rows()) != point_dof.size())
    throw std::logic_error("interval rule: " + std::to_string(point_dof.size()) + " point dof for " +
                           std::to_string(jw.rows()) + " points");
  // Point i's part of the variance of g . p: ((jw cov g)_i)^2, since d(g . p)/d y_i = (jw cov g)_i / sig_i.
  const Eigen::VectorXd d = jw * (cov * g);
  std::vector<double> v(point_dof.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    v[i] = d(static_cast<Eigen::Index>(i)) * d(static_cast<Eigen::Index>(i));
  return std::min(satterthwaite_dof(v, point_dof), cap);
}

Estimate IntervalRule::interval(double value, double se, double nu) const {
  return t_interval_dof(value, se, nu, level);
}

IntervalRule interval_rule(const FitOptions& o, bool scaled, int fit_dof,
                           const std::vector<std::size_t>& kept) {
  IntervalRule r;
  r.level = o.level;
  r.scaled = scaled;
  r.fit_dof = fit_dof;
  r.cap = o.dof_cap;
  if (o.point_dof.empty()) return r;
  if (kept.empty()) {
    r.point_dof = o.point_dof;
    return r;
  }
  for (std::size_t i : kept) {
    if (i >= o.point_dof.size())
      throw InputError("fit: point_dof has " + std::to_string(o.point_dof.size()) + " entries, point " +
                       std::to_string(i) + " asked");
    r.point_dof.push_back(o.point_dof[i]);
  }
  return r;
}

FitQuality quality(double chi2, int dof) {
  FitQuality q;
  q.chi2 = chi2;
  q.dof = dof;
  q.p_value = dof > 0 ? gsl_cdf_chisq_Q(chi2, dof) : kNaN;
  return q;
}

double cov_scale(double chi2, int dof, bool scaled) {
  if (!scaled) return 1.0;
  return dof > 0 ? chi2 / dof : kNaN;
}

Estimate param(const Nls& r, std::size_t j, const IntervalRule& rule) {
  const auto k = static_cast<Eigen::Index>(j);
  const double var = r.cov(k, k) * cov_scale(r.chi2, r.dof, rule.scaled);
  const Eigen::VectorXd g = Eigen::VectorXd::Unit(r.cov.rows(), k);
  return rule.interval(r.p[j], std::sqrt(var), rule.dof(r.cov, r.jw, g));
}

Estimate exp_of(const Estimate& l) {
  Estimate e;
  e.value = std::exp(l.value);
  e.se = e.value * l.se;
  e.lo = std::exp(l.lo);
  e.hi = std::exp(l.hi);
  e.dof = l.dof;
  return e;
}

void check_sizes(const std::vector<double>& x, const std::vector<double>& y, const char* what) {
  if (x.size() != y.size())
    throw InputError(std::string(what) + ": " + std::to_string(x.size()) + " x values for " +
                     std::to_string(y.size()) + " y values");
}

}  // namespace imd::analysis::detail
