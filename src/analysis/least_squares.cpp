// Weighted nonlinear least squares and the pieces the fits share (least_squares.hpp).
#include "least_squares.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <cmath>
#include <string>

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
  gsl_multifit_nlinear_covar(gsl_multifit_nlinear_jac(w), 0.0, cov);
  const gsl_vector* r = gsl_multifit_nlinear_residual(w);
  double chi2 = 0.0;
  gsl_blas_ddot(r, r, &chi2);
  out.p.resize(np);
  const auto m = static_cast<Eigen::Index>(np);
  out.cov.resize(m, m);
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

double quantile(double level, int dof, bool scaled) {
  const double p = 0.5 * (1.0 + level);
  if (scaled && dof > 0) return gsl_cdf_tdist_Pinv(p, dof);
  return gsl_cdf_ugaussian_Pinv(p);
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

Estimate param(const Nls& r, std::size_t j, double z, bool scaled) {
  const auto k = static_cast<Eigen::Index>(j);
  const double var = r.cov(k, k) * cov_scale(r.chi2, r.dof, scaled);
  Estimate e;
  e.value = r.p[j];
  e.se = std::sqrt(var);
  e.lo = e.value - z * e.se;
  e.hi = e.value + z * e.se;
  return e;
}

Estimate exp_of(const Estimate& l) {
  Estimate e;
  e.value = std::exp(l.value);
  e.se = e.value * l.se;
  e.lo = std::exp(l.lo);
  e.hi = std::exp(l.hi);
  return e;
}

void check_sizes(const std::vector<double>& x, const std::vector<double>& y, const char* what) {
  if (x.size() != y.size())
    throw InputError(std::string(what) + ": " + std::to_string(x.size()) + " x values for " +
                     std::to_string(y.size()) + " y values");
}

}  // namespace imd::analysis::detail
