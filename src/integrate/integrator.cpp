#include "intrudermd/integrator.hpp"

#include <omp.h>

namespace imd {

template <bool Rotation>
double half_kick(System& sys, double dt, int threads) {
  Grains& g = sys.grains;
  const std::size_t n = g.size();
  const double a = 0.5 * dt / g.mass;
  const double b = 0.5 * dt / g.inertia;
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  double* __restrict vz = g.vz.data();
  double* __restrict wx = g.wx.data();
  double* __restrict wy = g.wy.data();
  double* __restrict wz = g.wz.data();
  const double* __restrict fx = g.fx.data();
  const double* __restrict fy = g.fy.data();
  const double* __restrict fz = g.fz.data();
  const double* __restrict tx = g.tx.data();
  const double* __restrict ty = g.ty.data();
  const double* __restrict tz = g.tz.data();
  double vmax2 = 0.0;
#pragma omp parallel for simd num_threads(threads) schedule(static) reduction(max : vmax2)
  for (std::size_t i = 0; i < n; ++i) {
    vx[i] += a * fx[i];
    vy[i] += a * fy[i];
    vz[i] += a * fz[i];
    const double v2 = vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i];
    vmax2 = v2 > vmax2 ? v2 : vmax2;
    if constexpr (Rotation) {
      wx[i] += b * tx[i];
      wy[i] += b * ty[i];
      wz[i] += b * tz[i];
    }
  }
  Intruder& in = sys.intruder;
  if (in.present) {
    for (int c = 0; c < 3; ++c) {
      in.v[c] += 0.5 * dt / in.mass * in.f[c];
      if constexpr (Rotation) in.w[c] += 0.5 * dt / in.inertia * in.t[c];
    }
  }
  return vmax2;
}

template double half_kick<true>(System&, double, int);
template double half_kick<false>(System&, double, int);

double drift(System& sys, double dt, int threads) {
  Grains& g = sys.grains;
  const Box& box = sys.box;
  const std::size_t n = g.size();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    g.x[i] += dt * g.vx[i];
    g.y[i] += dt * g.vy[i];
    g.z[i] += dt * g.vz[i];
    g.ix[i] += box.wrap(g.x[i], 0);
    g.iy[i] += box.wrap(g.y[i], 1);
    g.iz[i] += box.wrap(g.z[i], 2);
  }
  Intruder& in = sys.intruder;
  if (!in.present) return 0.0;
  const double dx = dt * in.v[0];
  for (int c = 0; c < 3; ++c) {
    in.x[c] += dt * in.v[c];
    in.image[c] += box.wrap(in.x[c], c);
  }
  return dx;
}

}  // namespace imd
