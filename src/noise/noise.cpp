#include "intrudermd/noise/noise.hpp"

#include <omp.h>

#include <vector>

#include "intrudermd/base/parallel.hpp"
#include "intrudermd/base/rng.hpp"

namespace imd {

KickEnergy apply_kick(Grains& g, std::uint32_t seed, std::uint64_t kick, double amplitude, int threads) {
  const std::size_t n = g.size();
  constexpr std::size_t pad = kThreadSlot;
  std::vector<double> part(static_cast<std::size_t>(threads) * pad, 0.0);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const Range r = static_chunk(n, t, omp_get_num_threads());
    double et = 0.0, er = 0.0;
    for (std::size_t i = r.begin; i < r.end; ++i) {
      // Six uniforms for one particle: draw 0 gives v and w_x, draw 1 gives w_y, w_z.
      const auto a = uniform_symmetric4(seed, g.id[i], RngPurpose::Kick, kick, 0);
      const auto b = uniform_symmetric4(seed, g.id[i], RngPurpose::Kick, kick, 1);
      const double dv[3] = {amplitude * a[0], amplitude * a[1], amplitude * a[2]};
      const double dw[3] = {amplitude * a[3], amplitude * b[0], amplitude * b[1]};
      et +=
          dv[0] * (g.vx[i] + 0.5 * dv[0]) + dv[1] * (g.vy[i] + 0.5 * dv[1]) + dv[2] * (g.vz[i] + 0.5 * dv[2]);
      er +=
          dw[0] * (g.wx[i] + 0.5 * dw[0]) + dw[1] * (g.wy[i] + 0.5 * dw[1]) + dw[2] * (g.wz[i] + 0.5 * dw[2]);
      g.vx[i] += dv[0];
      g.vy[i] += dv[1];
      g.vz[i] += dv[2];
      g.wx[i] += dw[0];
      g.wy[i] += dw[1];
      g.wz[i] += dw[2];
    }
    part[t * pad] = et;
    part[t * pad + 1] = er;
  }
  KickEnergy e;
  for (int t = 0; t < threads; ++t) {
    e.translational += g.mass * part[t * pad];
    e.rotational += g.inertia * part[t * pad + 1];
  }
  return e;
}

}  // namespace imd
