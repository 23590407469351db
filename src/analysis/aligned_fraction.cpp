// The aligned fraction a drift alone gives (figures.hpp).
#include "intrudermd/analysis/figures.hpp"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace imd::analysis {

double drift_aligned_fraction(double v, double T, double cone) {
  if (!(T > 0.0) || !(cone > 0.0 && cone < 0.5 * std::numbers::pi) || !std::isfinite(v))
    throw std::invalid_argument("drift_aligned_fraction: needs T > 0, 0 < cone < pi/2 and a finite drift");
  // With s = x / sqrt(T): int_0^inf phi(s - m) exp(-tan^2 s^2 / 2) ds = cos exp(-m^2 sin^2 / 2)
  // Phi(m cos), completing the square (1 / sqrt(1 + tan^2) = cos).
  const double m = v / std::sqrt(T), c = std::cos(cone), s = std::sin(cone);
  return gsl_cdf_ugaussian_P(m) - c * std::exp(-0.5 * m * m * s * s) * gsl_cdf_ugaussian_P(m * c);
}

}  // namespace imd::analysis
