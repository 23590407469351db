#pragma once
// The heating kicks (grains only): every n_kick steps,
//   v_a += sqrt(Gamma dt_k) theta_a,  w_a += sqrt(Gamma dt_k) phi_a,  Gamma = 12 xi^2,
// theta, phi uniform in [-1/2, 1/2], so each kick adds xi^2 dt_k to the variance of every
// component of v and w. Draws keyed by (seed, particle id, kick index).
#include <cmath>
#include <cstdint>

#include "intrudermd/base/particles.hpp"

namespace imd {

struct KickEnergy {
  double translational = 0.0;  // kinetic energy the kick added
  double rotational = 0.0;
};

// amplitude = sqrt(Gamma dt_k) = sqrt(12 xi^2 n_kick dt).
KickEnergy apply_kick(Grains& g, std::uint32_t seed, std::uint64_t kick, double amplitude, int threads);

inline double kick_amplitude(double xi, double dt_kick) { return std::sqrt(12.0 * xi * xi * dt_kick); }

}  // namespace imd
