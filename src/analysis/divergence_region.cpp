// The joint (phi_J, gamma) confidence region of the divergence fit and its dependence on the
// fitted phi range (seed_stats.hpp).
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <numeric>

#include "eigen.hpp"
#include "intrudermd/analysis/seed_stats.hpp"

namespace imd::analysis {

JointRegion joint_region(const DivergenceFit& f, double level) {
  JointRegion j;
  if (!f.ok || f.phi_J_fixed || !std::isfinite(f.cov_gamma_phi_J)) return j;
  j.phi_J = f.phi_J.value;
  j.gamma = f.gamma.value;
  j.var_phi_J = f.phi_J.se * f.phi_J.se;
  j.var_gamma = f.gamma.se * f.gamma.se;
  j.cov = f.cov_gamma_phi_J;
  j.corr = j.cov / (f.phi_J.se * f.gamma.se);
  // With seed errors of nu dof, the region of two parameters is 2 F_{2,nu} wide in delta chi2 (as
  // a t quantile is for one); known errors (nu infinite): the chi2_2 quantile.
  j.dof = std::min(f.phi_J.dof, f.gamma.dof);
  j.delta_chi2 = std::isfinite(j.dof) && j.dof > 0.0 ? 2.0 * gsl_cdf_fdist_Pinv(level, 2.0, j.dof)
                                                     : gsl_cdf_chisq_Pinv(level, 2.0);
  Eigen::Matrix2d c;
  c << j.var_phi_J, j.cov, j.cov, j.var_gamma;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(c);
  if (es.info() != Eigen::Success || !(es.eigenvalues()(0) >= 0.0)) return j;
  j.axis_minor = std::sqrt(j.delta_chi2 * es.eigenvalues()(0));
  j.axis_major = std::sqrt(j.delta_chi2 * es.eigenvalues()(1));
  j.angle = std::atan2(es.eigenvectors()(1, 1), es.eigenvectors()(0, 1));
  // The region's extent along each axis: the projection of the ellipse, sqrt(delta chi2 var).
  const double hp = std::sqrt(j.delta_chi2 * j.var_phi_J), hg = std::sqrt(j.delta_chi2 * j.var_gamma);
  j.phi_J_lo = j.phi_J - hp, j.phi_J_hi = j.phi_J + hp;
  j.gamma_lo = j.gamma - hg, j.gamma_hi = j.gamma + hg;
  j.ok = true;
  return j;
}

std::vector<RangeFit> divergence_by_range(const DivergenceSet& d, std::size_t min_points, double level) {
  std::vector<std::size_t> idx(d.phi.size());
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return d.phi[a] < d.phi[b]; });
  std::vector<RangeFit> out;
  const bool dof_known =
      std::all_of(d.inv_mu_dof.begin(), d.inv_mu_dof.end(), [](double v) { return v > 0.0; });
  for (std::size_t lo = 0; lo < idx.size(); ++lo)
    for (std::size_t hi = lo + min_points; hi <= idx.size(); ++hi) {
      std::vector<double> p, y, s;
      FitOptions fo;
      fo.level = level;
      for (std::size_t k = lo; k < hi; ++k) {
        p.push_back(d.phi[idx[k]]);
        y.push_back(d.inv_mu[idx[k]]);
        s.push_back(d.inv_mu_se[idx[k]]);
        if (dof_known && idx[k] < d.inv_mu_dof.size()) fo.point_dof.push_back(d.inv_mu_dof[idx[k]]);
      }
      if (fo.point_dof.size() != p.size()) fo.point_dof.clear();
      RangeFit r;
      r.phi_lo = p.front(), r.phi_hi = p.back(), r.points = p.size();
      r.fit = fit_divergence(p, y, s, std::nullopt, fo);
      r.region = joint_region(r.fit, level);
      out.push_back(r);
    }
  return out;
}

}  // namespace imd::analysis
