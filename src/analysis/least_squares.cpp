// Weighted nonlinear least squares and the pieces the fits share (least_squares.hpp).
#include "least_squares.hpp"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>

#include <cmath>
#include <string>

#include "intrudermd/errors.hpp"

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
  gsl_multifit_nlinear_workspace* w =
      gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, n, np);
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
  out.cov.resize(np * np);
  for (std::size_t j = 0; j < np; ++j) {
    out.p[j] = gsl_vector_get(gsl_multifit_nlinear_position(w), j);
    for (std::size_t k = 0; k < np; ++k) out.cov[j * np + k] = gsl_matrix_get(cov, j, k);
  }
  out.chi2 = chi2;
  out.dof = static_cast<int>(n) - static_cast<int>(np);
  // GSL_ENOPROG: no further reduction possible, as at a minimum reached within round-off.
  out.ok = (status == GSL_SUCCESS || status == GSL_EMAXITER || status == GSL_ENOPROG) &&
           std::isfinite(chi2) && chi2 < 1e150;
  for (double c : out.cov) out.ok = out.ok && std::isfinite(c);
  gsl_matrix_free(cov);
  gsl_multifit_nlinear_free(w);
  return out;
}

std::vector<double> sigmas(const std::vector<double>& y, const std::vector<double>& se, bool& scaled,
                           const FitOptions& o) {
  scaled = !o.absolute_sigma || se.empty();
  if (se.empty()) return std::vector<double>(y.size(), 1.0);
  if (se.size() != y.size()) throw InputError("fit: se has " + std::to_string(se.size()) +
                                              " entries for " + std::to_string(y.size()) + " points");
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

Estimate param(const Nls& r, std::size_t j, double z, bool scaled) {
  const std::size_t np = r.p.size();
  double var = r.cov[j * np + j];
  if (scaled) var *= r.dof > 0 ? r.chi2 / r.dof : kNaN;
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

Line weighted_line(const std::vector<double>& x, const std::vector<double>& y,
                   const std::vector<double>& w) {
  double S = 0, Sx = 0, Sy = 0, Sxx = 0, Sxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    S += w[i];
    Sx += w[i] * x[i];
    Sy += w[i] * y[i];
    Sxx += w[i] * x[i] * x[i];
    Sxy += w[i] * x[i] * y[i];
  }
  Line l;
  const double D = S * Sxx - Sx * Sx;
  if (!(D > 0.0)) return l;
  l.b = (S * Sxy - Sx * Sy) / D;
  l.a = (Sy - l.b * Sx) / S;
  l.var_b = S / D;
  l.chi2 = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double r = y[i] - l.a - l.b * x[i];
    l.chi2 += w[i] * r * r;
  }
  return l;
}

OriginLine origin_line(const std::vector<double>& F, const std::vector<double>& V, const std::vector<double>& sig,
                       const std::vector<std::size_t>& idx, std::size_t m) {
  double sFF = 0, sFV = 0;
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t i = idx[j];
    const double w = 1.0 / (sig[i] * sig[i]);
    sFF += w * F[i] * F[i];
    sFV += w * F[i] * V[i];
  }
  OriginLine out;
  out.mu = sFV / sFF;
  out.var_mu = 1.0 / sFF;
  out.chi2 = 0.0;
  for (std::size_t j = 0; j < m; ++j) {
    const std::size_t i = idx[j];
    const double r = (V[i] - out.mu * F[i]) / sig[i];
    out.chi2 += r * r;
  }
  return out;
}

Slope ols_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  Slope s;
  if (n < 2) return s;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) mx += x[i], my += y[i];
  mx /= n;
  my /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) sxx += (x[i] - mx) * (x[i] - mx), sxy += (x[i] - mx) * (y[i] - my);
  if (!(sxx > 0)) return s;
  s.b = sxy / sxx;
  if (n > 2) {
    double rss = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double r = y[i] - my - s.b * (x[i] - mx);
      rss += r * r;
    }
    s.se = std::sqrt(rss / (n - 2) / sxx);
  }
  return s;
}

}  // namespace imd::analysis::detail
