#include "intrudermd/base/particles.hpp"

#include <cmath>

namespace imd {

namespace {
template <class V>
void apply(V& v, const std::vector<std::uint32_t>& order, V& scratch) {
  scratch.resize(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
  v.swap(scratch);
}
}  // namespace

void Grains::resize(std::size_t n) {
  for (Array* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz}) a->assign(n, 0.0);
  ix.assign(n, 0);
  iy.assign(n, 0);
  iz.assign(n, 0);
  id.resize(n);
  for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::uint32_t>(i);
}

void Grains::permute(const std::vector<std::uint32_t>& order, Array* along) {
  Array scratch;
  for (Array* a : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz})
    apply(*a, order, scratch);
  if (along != nullptr) apply(*along, order, scratch);
  std::vector<std::int32_t> si;
  apply(ix, order, si);
  apply(iy, order, si);
  apply(iz, order, si);
  std::vector<std::uint32_t> su;
  apply(id, order, su);
}

Intruder Intruder::make(double k, double grain_mass, std::uint32_t id) {
  Intruder in;
  in.present = true;
  in.diameter = k;
  in.mass = grain_mass * k * k * k;
  in.inertia = in.mass * k * k / 10.0;
  in.id = id;
  return in;
}

}  // namespace imd
