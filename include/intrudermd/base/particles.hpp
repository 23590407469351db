#pragma once
// Particle storage. Grains are a structure of arrays whose order is the storage order (re-sorted
// by cell for locality); `id` is the permanent identity that keys the noise and the output.
// The single intruder is kept apart: it has its own size, mass, neighbour search and kernel.
#include <array>
#include <cstdint>
#include <vector>

#include "intrudermd/base/aligned.hpp"

namespace imd {

struct Grains {
  Array x, y, z;                         // position, wrapped into the box
  Array vx, vy, vz;                      // velocity
  Array wx, wy, wz;                      // angular velocity
  Array fx, fy, fz;                      // force
  Array tx, ty, tz;                      // torque
  std::vector<std::int32_t> ix, iy, iz;  // periodic images crossed, for unwrapped positions
  std::vector<std::uint32_t> id;

  double mass = 1.0;
  double inertia = 0.1;  // solid sphere of unit diameter: m R1^2 / 10

  std::size_t size() const { return x.size(); }
  void resize(std::size_t n);

  // Reorders every per-particle array so that new index k holds old index order[k]; `along`, a
  // per-grain array kept outside (in storage order: the guard's ledger), goes with them.
  void permute(const std::vector<std::uint32_t>& order, Array* along = nullptr);
};

using Vec3 = std::array<double, 3>;

struct Intruder {
  bool present = false;
  Vec3 x{}, v{}, w{}, f{}, t{};
  std::array<std::int64_t, 3> image{};  // periodic images crossed
  double diameter = 3.0;                // k R1
  double mass = 27.0;                   // k^3: same mass density as the grains
  double inertia = 24.3;                // mass diameter^2 / 10
  std::uint32_t id = 0;                 // the grain count: ids 0..N-1 are grains

  static Intruder make(double k, double grain_mass, std::uint32_t id);
  Vec3 unwrapped(const std::array<double, 3>& L) const {
    return {x[0] + image[0] * L[0], x[1] + image[1] * L[1], x[2] + image[2] * L[2]};
  }
};

}  // namespace imd
