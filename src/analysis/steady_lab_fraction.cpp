// Fig. 1's steady-window estimate of the lab-frame aligned fraction (figures.hpp).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "intrudermd/analysis/figures.hpp"

namespace imd::analysis {

SteadyLabFraction steady_lab_fraction(const std::vector<std::array<double, 3>>& com,
                                      const std::vector<double>& t, const std::vector<double>& V_x,
                                      double t_from, double force, double m_int, double grains, double T,
                                      double cone) {
  if (t.size() != V_x.size()) throw std::invalid_argument("steady_lab_fraction: t and V_x differ in length");
  SteadyLabFraction out;
  if (com.empty()) return out;
  const double c = std::cos(cone);
  double aligned = 0.0, alone = 0.0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!(t[i] >= t_from)) continue;
    const double v_g = (force * t[i] - m_int * V_x[i]) / (grains + m_int);
    std::size_t n = 0;
    for (const auto& u : com) {
      const double ux = u[0] + v_g, s = std::sqrt(ux * ux + u[1] * u[1] + u[2] * u[2]);
      // Within the cone: the angle with +x below `cone`, cos(angle) = ux / s above cos(cone).
      n += s > 0.0 && ux > c * s;
    }
    aligned += static_cast<double>(n) / static_cast<double>(com.size());
    alone += drift_aligned_fraction(v_g, T, cone);
    ++out.rows;
  }
  if (out.rows == 0) return out;
  out.aligned = aligned / static_cast<double>(out.rows);
  out.drift_alone = alone / static_cast<double>(out.rows);
  return out;
}

}  // namespace imd::analysis
