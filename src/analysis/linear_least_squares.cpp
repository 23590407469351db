// Weighted linear least squares by QR, and the straight lines the fits use (least_squares.hpp).
#include <cmath>

#include "least_squares.hpp"

namespace imd::analysis::detail {

namespace {

Eigen::Map<const Eigen::VectorXd> column(const std::vector<double>& v) {
  return {v.data(), static_cast<Eigen::Index>(v.size())};
}

// The design matrix [1 x] of a straight line.
Eigen::MatrixXd line_design(const std::vector<double>& x) {
  Eigen::MatrixXd X(static_cast<Eigen::Index>(x.size()), 2);
  X.col(0).setOnes();
  X.col(1) = column(x);
  return X;
}

}  // namespace

LinearLsq linear_lsq(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& w) {
  LinearLsq out;
  const Eigen::Index p = X.cols();
  if (X.rows() < p || p == 0 || !X.allFinite() || !w.allFinite() || !(w.array() > 0.0).all()) return out;
  const Eigen::VectorXd sw = w.cwiseSqrt();
  const Eigen::MatrixXd A = sw.asDiagonal() * X;
  const Eigen::VectorXd b = sw.cwiseProduct(y);
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() < p) return out;
  out.c = qr.solve(b);
  // (A^T A)^-1 = P R^-1 R^-T P^T: R^-1 by a triangular solve against the identity.
  const Eigen::MatrixXd Ri =
      qr.matrixR().topLeftCorner(p, p).triangularView<Eigen::Upper>().solve(Eigen::MatrixXd::Identity(p, p));
  out.cov = qr.colsPermutation() * (Ri * Ri.transpose()) * qr.colsPermutation().transpose();
  out.chi2 = (A * out.c - b).squaredNorm();
  out.jw = A;
  out.ok = true;
  return out;
}

Line weighted_line(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& w) {
  const LinearLsq f = linear_lsq(line_design(x), column(y), column(w));
  Line l;
  if (!f.ok) return l;
  l.a = f.c(0);
  l.b = f.c(1);
  l.var_a = f.cov(0, 0);
  l.var_b = f.cov(1, 1);
  l.chi2 = f.chi2;
  return l;
}

OriginLine origin_line(const std::vector<double>& F, const std::vector<double>& V,
                       const std::vector<double>& sig, const std::vector<std::size_t>& idx, std::size_t m) {
  const auto rows = static_cast<Eigen::Index>(m);
  Eigen::MatrixXd X(rows, 1);
  Eigen::VectorXd y(rows), w(rows);
  for (Eigen::Index j = 0; j < rows; ++j) {
    const std::size_t i = idx[static_cast<std::size_t>(j)];
    X(j, 0) = F[i];
    y(j) = V[i];
    w(j) = 1.0 / (sig[i] * sig[i]);
  }
  const LinearLsq f = linear_lsq(X, y, w);
  OriginLine out;
  if (!f.ok) return out;
  out.mu = f.c(0);
  out.var_mu = f.cov(0, 0);
  out.chi2 = f.chi2;
  out.jw = f.jw;
  return out;
}

Slope ols_slope(const std::vector<double>& x, const std::vector<double>& y) {
  const std::size_t n = x.size();
  Slope s;
  if (n < 2) return s;
  const LinearLsq f =
      linear_lsq(line_design(x), column(y), Eigen::VectorXd::Ones(static_cast<Eigen::Index>(n)));
  if (!f.ok) return s;
  s.b = f.c(1);
  if (n > 2) s.se = std::sqrt(f.chi2 / static_cast<double>(n - 2) * f.cov(1, 1));
  return s;
}

}  // namespace imd::analysis::detail
