#include "intrudermd/observables/observables.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "intrudermd/neighbour/cell_grid.hpp"

namespace imd {

KineticEnergy kinetic_energy(const System& sys) {
  const Grains& g = sys.grains;
  KineticEnergy e;
  double t = 0.0, r = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    t += g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i];
    r += g.wx[i] * g.wx[i] + g.wy[i] * g.wy[i] + g.wz[i] * g.wz[i];
  }
  e.translational = 0.5 * g.mass * t;
  e.rotational = 0.5 * g.inertia * r;
  const Intruder& in = sys.intruder;
  if (in.present) {
    for (int c = 0; c < 3; ++c) {
      e.translational += 0.5 * in.mass * in.v[c] * in.v[c];
      e.rotational += 0.5 * in.inertia * in.w[c] * in.w[c];
    }
  }
  return e;
}

Vec3 total_momentum(const System& sys) {
  const Grains& g = sys.grains;
  Vec3 p{};
  for (std::size_t i = 0; i < g.size(); ++i) {
    p[0] += g.vx[i];
    p[1] += g.vy[i];
    p[2] += g.vz[i];
  }
  for (double& c : p) c *= g.mass;
  if (sys.intruder.present)
    for (int c = 0; c < 3; ++c) p[c] += sys.intruder.mass * sys.intruder.v[c];
  return p;
}

Vec3 total_angular_momentum(const System& sys) {
  const Grains& g = sys.grains;
  const auto& L = sys.box.L;
  Vec3 l{};
  auto add = [&](double m, double I, const Vec3& r, const Vec3& v, const Vec3& w) {
    l[0] += m * (r[1] * v[2] - r[2] * v[1]) + I * w[0];
    l[1] += m * (r[2] * v[0] - r[0] * v[2]) + I * w[1];
    l[2] += m * (r[0] * v[1] - r[1] * v[0]) + I * w[2];
  };
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Vec3 r{g.x[i] + g.ix[i] * L[0], g.y[i] + g.iy[i] * L[1], g.z[i] + g.iz[i] * L[2]};
    add(g.mass, g.inertia, r, {g.vx[i], g.vy[i], g.vz[i]}, {g.wx[i], g.wy[i], g.wz[i]});
  }
  const Intruder& in = sys.intruder;
  if (in.present) add(in.mass, in.inertia, in.unwrapped(L), in.v, in.w);
  return l;
}

Vec3 grain_com_velocity(const System& sys) {
  const Grains& g = sys.grains;
  Vec3 v{};
  for (std::size_t i = 0; i < g.size(); ++i) {
    v[0] += g.vx[i];
    v[1] += g.vy[i];
    v[2] += g.vz[i];
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, g.size()));
  for (double& c : v) c /= n;
  return v;
}

Vec3 grain_com_position(const System& sys) {
  const Grains& g = sys.grains;
  const auto& L = sys.box.L;
  Vec3 c{};
  for (std::size_t i = 0; i < g.size(); ++i) {
    c[0] += g.x[i] + g.ix[i] * L[0];
    c[1] += g.y[i] + g.iy[i] * L[1];
    c[2] += g.z[i] + g.iz[i] * L[2];
  }
  const double n = static_cast<double>(std::max<std::size_t>(1, g.size()));
  for (double& v : c) v /= n;
  return c;
}

Vec3 intruder_relative_velocity(const System& sys) {
  const Vec3 c = grain_com_velocity(sys);
  const Vec3& v = sys.intruder.v;
  return {v[0] - c[0], v[1] - c[1], v[2] - c[2]};
}

GrainTemperature grain_temperature(const System& sys) {
  const Grains& g = sys.grains;
  GrainTemperature T;
  if (g.size() < 2) return T;
  const Vec3 c = grain_com_velocity(sys);
  double t = 0.0, r = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double ux = g.vx[i] - c[0], uy = g.vy[i] - c[1], uz = g.vz[i] - c[2];
    t += ux * ux + uy * uy + uz * uz;
    r += g.wx[i] * g.wx[i] + g.wy[i] * g.wy[i] + g.wz[i] * g.wz[i];
  }
  // 3(N - 1) translational degrees of freedom remain in the COM frame.
  T.translational = g.mass * t / (3.0 * (g.size() - 1));
  T.rotational = g.inertia * r / (3.0 * g.size());
  return T;
}

double sonine_a2(const System& sys) {
  const Grains& g = sys.grains;
  const Vec3 c = grain_com_velocity(sys);
  double s2 = 0.0, s4 = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double ux = g.vx[i] - c[0], uy = g.vy[i] - c[1], uz = g.vz[i] - c[2];
    const double u2 = ux * ux + uy * uy + uz * uz;
    s2 += u2;
    s4 += u2 * u2;
  }
  const double n = static_cast<double>(g.size());
  s2 /= n;
  s4 /= n;
  return 3.0 * s4 / (5.0 * s2 * s2) - 1.0;
}

double min_core_gap(const System& sys) {
  const Grains& g = sys.grains;
  const Box& box = sys.box;
  double gap = std::numeric_limits<double>::infinity();
  auto r_of = [&](double ax, double ay, double az, double bx, double by, double bz) {
    const double dx = box.min_image(ax - bx, 0), dy = box.min_image(ay - by, 1),
                 dz = box.min_image(az - bz, 2);
    return std::sqrt(dx * dx + dy * dy + dz * dz);
  };
  // Cells one core wide: any overlapping pair sits in adjacent cells.
  CellGrid cells;
  cells.resize(box, sys.grain_law.core);
  cells.bin(g);
  for (std::size_t i = 0; i < g.size(); ++i) {
    const std::uint32_t c = cells.cell_of[i];
    for (std::uint32_t s = cells.stencil_start[c]; s < cells.stencil_start[c + 1]; ++s) {
      const std::uint32_t cc = cells.stencil[s];
      for (std::uint32_t k = cells.start[cc]; k < cells.start[cc + 1]; ++k) {
        const std::uint32_t j = cells.order[k];
        if (j <= i) continue;
        gap = std::min(gap, r_of(g.x[i], g.y[i], g.z[i], g.x[j], g.y[j], g.z[j]) - sys.grain_law.core);
      }
    }
  }
  if (sys.intruder.present) {
    const Vec3& p = sys.intruder.x;
    for (std::size_t j = 0; j < g.size(); ++j)
      gap = std::min(gap, r_of(p[0], p[1], p[2], g.x[j], g.y[j], g.z[j]) - sys.intruder_law.core);
  }
  return gap;
}

}  // namespace imd
