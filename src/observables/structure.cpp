#include "intrudermd/observables/structure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "intrudermd/neighbour/cell_grid.hpp"

namespace imd {

BondOrder bond_order(const System& sys, double rc) {
  constexpr int l = 6;
  using C = std::complex<double>;
  using Q = std::array<C, l + 1>;  // m = 0..l; m < 0 follow from Y_l,-m = (-1)^m Y_lm*
  const Grains& g = sys.grains;
  const Box& box = sys.box;
  const std::size_t n = g.size();
  CellGrid cells;
  cells.resize(box, rc);
  cells.bin(g);
  std::vector<Q> q(n);
  std::vector<std::vector<std::uint32_t>> adj(n);
  Q total{};
  std::size_t bonds = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = cells.cell_of[i];
    for (std::uint32_t s = cells.stencil_start[c]; s < cells.stencil_start[c + 1]; ++s) {
      const std::uint32_t cc = cells.stencil[s];
      for (std::uint32_t k = cells.start[cc]; k < cells.start[cc + 1]; ++k) {
        const std::uint32_t j = cells.order[k];
        if (j <= i) continue;
        const double dx = box.min_image(g.x[i] - g.x[j], 0);
        const double dy = box.min_image(g.y[i] - g.y[j], 1);
        const double dz = box.min_image(g.z[i] - g.z[j], 2);
        const double r = std::sqrt(dx * dx + dy * dy + dz * dz);
        if (r >= rc) continue;
        const double theta = std::acos(std::clamp(dz / r, -1.0, 1.0));
        const double phi = std::atan2(dy, dx);
        // l even: Y_lm(-n) = Y_lm(n), so one value serves both ends of the bond.
        for (int m = 0; m <= l; ++m) {
          const C y = std::sph_legendre(l, m, theta) * std::polar(1.0, m * phi);
          q[i][m] += y;
          q[j][m] += y;
          total[m] += 2.0 * y;
        }
        adj[i].push_back(j);
        adj[j].push_back(static_cast<std::uint32_t>(i));
        ++bonds;
      }
    }
  }
  auto norm2 = [](const Q& a) {
    double s = std::norm(a[0]);
    for (int m = 1; m <= l; ++m) s += 2.0 * std::norm(a[m]);
    return s;
  };
  auto dot = [](const Q& a, const Q& b) {
    double s = (a[0] * std::conj(b[0])).real();
    for (int m = 1; m <= l; ++m) s += 2.0 * (a[m] * std::conj(b[m])).real();
    return s;
  };
  BondOrder out;
  out.bonds = bonds;
  if (bonds == 0 || n == 0) return out;
  for (auto& t : total) t /= 2.0 * static_cast<double>(bonds);
  out.q6 = std::sqrt(4.0 * std::numbers::pi / (2 * l + 1) * norm2(total));
  std::size_t solid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    int links = 0;
    for (const std::uint32_t j : adj[i])
      links += dot(q[i], q[j]) / std::sqrt(norm2(q[i]) * norm2(q[j])) > 0.7;
    solid += links >= 7;
  }
  out.solid_fraction = static_cast<double>(solid) / n;
  out.neighbours = 2.0 * bonds / n;
  return out;
}

}  // namespace imd
