#include <omp.h>

#include <vector>

#include "intrudermd/integrator.hpp"
#include "intrudermd/parallel.hpp"

namespace imd {

BookedKick half_kick_booked(System& sys, const ForceBuffers& buf, double dt, int threads) {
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
  const double* __restrict ffx = buf.ffx.data();
  const double* __restrict ffy = buf.ffy.data();
  const double* __restrict ffz = buf.ffz.data();
  // The work is summed per thread over a static chunk and combined in thread order (an OpenMP
  // reduction may combine in any order, and the books must be bit-identical on a rerun).
  constexpr int pad = 8;
  std::vector<double> part(static_cast<std::size_t>(threads) * pad, 0.0);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const Range r = static_chunk(n, t, omp_get_num_threads());
    double p = 0.0, m = 0.0;
#pragma omp simd reduction(+ : p) reduction(max : m)
    for (std::size_t i = r.begin; i < r.end; ++i) {
      // Mid-point velocities of the kick: old + half the change.
      const double dvx = a * fx[i], dvy = a * fy[i], dvz = a * fz[i];
      const double dwx = b * tx[i], dwy = b * ty[i], dwz = b * tz[i];
      p += ffx[i] * (vx[i] + 0.5 * dvx) + ffy[i] * (vy[i] + 0.5 * dvy) + ffz[i] * (vz[i] + 0.5 * dvz) +
           tx[i] * (wx[i] + 0.5 * dwx) + ty[i] * (wy[i] + 0.5 * dwy) + tz[i] * (wz[i] + 0.5 * dwz);
      vx[i] += dvx;
      vy[i] += dvy;
      vz[i] += dvz;
      wx[i] += dwx;
      wy[i] += dwy;
      wz[i] += dwz;
      const double v2 = vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i];
      m = v2 > m ? v2 : m;
    }
    part[t * pad] = p;
    part[t * pad + 1] = m;
  }
  double power = 0.0, vmax2 = 0.0;
  for (int t = 0; t < threads; ++t) {
    power += part[t * pad];
    vmax2 = part[t * pad + 1] > vmax2 ? part[t * pad + 1] : vmax2;
  }
  intruder_half_kick(sys, &buf, dt, power);
  return {vmax2, 0.5 * dt * power};
}

void intruder_half_kick(System& sys, const ForceBuffers* buf, double dt, double& power) {
  Intruder& in = sys.intruder;
  if (!in.present) return;
  for (int c = 0; c < 3; ++c) {
    const double dv = 0.5 * dt / in.mass * in.f[c];
    if (buf) {
      const double dw = 0.5 * dt / in.inertia * in.t[c];
      power += buf->intruder_ff[c] * (in.v[c] + 0.5 * dv) + in.t[c] * (in.w[c] + 0.5 * dw);
      in.w[c] += dw;
    }
    in.v[c] += dv;
  }
}

JoinedKick joined_kicks(System& sys, const ForceBuffers* buf, double h_close, double h_open, int threads) {
  Grains& g = sys.grains;
  const std::size_t n = g.size();
  const double ac = 0.5 * h_close / g.mass, ao = 0.5 * h_open / g.mass;
  const double bc = 0.5 * h_close / g.inertia, bo = 0.5 * h_open / g.inertia;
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
  constexpr int pad = 8;
  std::vector<double> part(static_cast<std::size_t>(threads) * pad, 0.0);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const Range r = static_chunk(n, t, omp_get_num_threads());
    double pc = 0.0, po = 0.0, m = 0.0;
    if (buf) {
      const double* __restrict ffx = buf->ffx.data();
      const double* __restrict ffy = buf->ffy.data();
      const double* __restrict ffz = buf->ffz.data();
#pragma omp simd reduction(+ : pc, po) reduction(max : m)
      for (std::size_t i = r.begin; i < r.end; ++i) {
        // The two kicks of half_kick_booked, one after the other, on values kept in registers.
        double ux = vx[i], uy = vy[i], uz = vz[i], sx = wx[i], sy = wy[i], sz = wz[i];
        double dvx = ac * fx[i], dvy = ac * fy[i], dvz = ac * fz[i];
        double dwx = bc * tx[i], dwy = bc * ty[i], dwz = bc * tz[i];
        pc += ffx[i] * (ux + 0.5 * dvx) + ffy[i] * (uy + 0.5 * dvy) + ffz[i] * (uz + 0.5 * dvz) +
              tx[i] * (sx + 0.5 * dwx) + ty[i] * (sy + 0.5 * dwy) + tz[i] * (sz + 0.5 * dwz);
        ux += dvx, uy += dvy, uz += dvz, sx += dwx, sy += dwy, sz += dwz;
        const double v2 = ux * ux + uy * uy + uz * uz;
        m = v2 > m ? v2 : m;
        dvx = ao * fx[i], dvy = ao * fy[i], dvz = ao * fz[i];
        dwx = bo * tx[i], dwy = bo * ty[i], dwz = bo * tz[i];
        po += ffx[i] * (ux + 0.5 * dvx) + ffy[i] * (uy + 0.5 * dvy) + ffz[i] * (uz + 0.5 * dvz) +
              tx[i] * (sx + 0.5 * dwx) + ty[i] * (sy + 0.5 * dwy) + tz[i] * (sz + 0.5 * dwz);
        vx[i] = ux + dvx, vy[i] = uy + dvy, vz[i] = uz + dvz;
        wx[i] = sx + dwx, wy[i] = sy + dwy, wz[i] = sz + dwz;
      }
    } else {
#pragma omp simd reduction(max : m)
      for (std::size_t i = r.begin; i < r.end; ++i) {
        const double ux = vx[i] + ac * fx[i], uy = vy[i] + ac * fy[i], uz = vz[i] + ac * fz[i];
        const double v2 = ux * ux + uy * uy + uz * uz;
        m = v2 > m ? v2 : m;
        vx[i] = ux + ao * fx[i], vy[i] = uy + ao * fy[i], vz[i] = uz + ao * fz[i];
      }
    }
    part[t * pad] = pc;
    part[t * pad + 1] = po;
    part[t * pad + 2] = m;
  }
  JoinedKick k;
  for (int t = 0; t < threads; ++t) {
    k.power_close += part[t * pad];
    k.power_open += part[t * pad + 1];
    k.vmax2 = part[t * pad + 2] > k.vmax2 ? part[t * pad + 2] : k.vmax2;
  }
  return k;
}

void unkick_grains(System& sys, bool spins, double h, int threads) {
  Grains& g = sys.grains;
  const std::size_t n = g.size();
  const double a = 0.5 * h / g.mass, b = 0.5 * h / g.inertia;
#pragma omp parallel for simd num_threads(threads) schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    g.vx[i] -= a * g.fx[i];
    g.vy[i] -= a * g.fy[i];
    g.vz[i] -= a * g.fz[i];
    if (spins) {
      g.wx[i] -= b * g.tx[i];
      g.wy[i] -= b * g.ty[i];
      g.wz[i] -= b * g.tz[i];
    }
  }
}

}  // namespace imd
