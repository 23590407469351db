#include "intrudermd/observables/displacement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace imd {

namespace {

// The grains' unwrapped positions indexed by id.
std::vector<Vec3> unwrapped_by_id(const System& sys) {
  const Grains& g = sys.grains;
  const auto& L = sys.box.L;
  std::vector<Vec3> r(g.size());
  for (std::size_t i = 0; i < g.size(); ++i)
    r[g.id[i]] = {g.x[i] + g.ix[i] * L[0], g.y[i] + g.iy[i] * L[1], g.z[i] + g.iz[i] * L[2]};
  return r;
}

// Their mean, summed in id order.
Vec3 mean_of(const std::vector<Vec3>& r) {
  Vec3 c{};
  for (const Vec3& p : r)
    for (int a = 0; a < 3; ++a) c[a] += p[a];
  for (double& v : c) v /= static_cast<double>(std::max<std::size_t>(1, r.size()));
  return c;
}

}  // namespace

GrainReference grain_reference(const System& sys) {
  GrainReference ref;
  ref.position = unwrapped_by_id(sys);
  ref.com = mean_of(ref.position);
  return ref;
}

std::vector<Vec3> grain_displacements(const System& sys, const GrainReference& ref) {
  std::vector<Vec3> d = unwrapped_by_id(sys);
  const Vec3 com = mean_of(d);
  for (std::size_t id = 0; id < d.size(); ++id)
    for (int a = 0; a < 3; ++a) d[id][a] -= ref.position[id][a] + (com[a] - ref.com[a]);
  return d;
}

DisplacementMoments displacement_moments(const std::vector<Vec3>& d, double k) {
  DisplacementMoments m;
  if (d.empty()) return m;
  double r2 = 0.0, r4 = 0.0, x2 = 0.0, fs = 0.0;
  for (const Vec3& v : d) {
    const double s = v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    r2 += s;
    r4 += s * s;
    x2 += v[0] * v[0];
    const double kr = k * std::sqrt(s);
    // sin(x)/x to round-off below x = 1e-4 (the next term, x^4/120, is below 1e-18).
    fs += kr < 1e-4 ? 1.0 - kr * kr / 6.0 : std::sin(kr) / kr;
  }
  const double n = static_cast<double>(d.size());
  m.msd = r2 / n;
  m.msd_x = x2 / n;
  m.alpha2 =
      m.msd > 0.0 ? 3.0 * (r4 / n) / (5.0 * m.msd * m.msd) - 1.0 : std::numeric_limits<double>::quiet_NaN();
  m.fs = fs / n;
  return m;
}

}  // namespace imd
