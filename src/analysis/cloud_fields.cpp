#include "intrudermd/analysis/cloud_fields.hpp"

#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_bessel.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "intrudermd/base/errors.hpp"

namespace imd {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Gauss-Legendre nodes and weights on [0, 1] (GSL's fixed table), for the radial shares.
struct Legendre {
  static constexpr int n = 6;
  double x[n], w[n];
  Legendre() {
    gsl_integration_glfixed_table* t = gsl_integration_glfixed_table_alloc(n);
    for (int k = 0; k < n; ++k) gsl_integration_glfixed_point(0.0, 1.0, k, &x[k], &w[k], t);
    gsl_integration_glfixed_table_free(t);
  }
};

const Legendre& legendre() {
  static const Legendre table;
  return table;
}

// The local cylindrical basis at transverse offset (y, z) from the axis: e_r, e_theta (their y, z
// components). On the axis e_r is taken along +y.
struct Radial {
  double rho, cy, cz;  // distance from the axis; e_r = (0, cy, cz), e_theta = (0, -cz, cy)
};

Radial radial(double y, double z) {
  const double rho = std::sqrt(y * y + z * z);
  if (rho == 0.0) return {0.0, 1.0, 0.0};
  return {rho, y / rho, z / rho};
}

// What one point (a grain, or a point of a contact's segment) adds to a cell, per unit weight.
using CloudValues = std::array<double, kCloudSums>;

// The weight of a point at (x, rho) in each cell: one bin, or the Gaussian's shares over the
// cells within its reach (the axial images x - L, x + L included, so that a grid as long as the
// box wraps like the box).
template <class F>
void for_each_weight(const CloudGrid& g, CloudMethod m, double x, double rho, double Lx, F&& add) {
  const double bx = g.bin_x(), br = g.bin_r();
  if (m == CloudMethod::Bins) {
    const int i = static_cast<int>(std::floor((x + g.behind) / bx));
    const int j = static_cast<int>(std::floor(rho / br));
    if (i >= 0 && i < g.nx && j >= 0 && j < g.nr) add(g.cell(i, j), 1.0);
    return;
  }
  const double w = g.width, reach = kCloudReach * w;
  const double xs[3] = {x - Lx, x, x + Lx};
  bool near = false;
  for (const double xi : xs) near = near || (xi + reach > -g.behind && xi - reach < g.ahead);
  const int j0 = std::max(0, static_cast<int>(std::floor((rho - reach) / br)));
  const int j1 = std::min(g.nr - 1, static_cast<int>(std::floor((rho + reach) / br)));
  if (!near || j0 > j1) return;
  thread_local std::vector<double> rw;
  rw.resize(j1 - j0 + 1);
  for (int j = j0; j <= j1; ++j) rw[j - j0] = gaussian_annulus_share(j * br, (j + 1) * br, rho, w);
  for (const double xi : xs) {
    const int i0 = std::max(0, static_cast<int>(std::floor((xi - reach + g.behind) / bx)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::floor((xi + reach + g.behind) / bx)));
    for (int i = i0; i <= i1; ++i) {
      const double xw = gaussian_share(-g.behind + i * bx, -g.behind + (i + 1) * bx, xi, w);
      for (int j = j0; j <= j1; ++j) add(g.cell(i, j), xw * rw[j - j0]);
    }
  }
}

// Adds a point's values (those in [first, last) of CloudSum; the others are 0) with its weights.
void add_point(CloudSums& s, const System& sys, double x, double y, double z, double share,
               const CloudValues& v, int first, int last) {
  const Radial p = radial(y, z);
  for (int m = 0; m < s.grid.methods(); ++m)
    for_each_weight(s.grid, static_cast<CloudMethod>(m), x, p.rho, sys.box.L[0],
                    [&](std::size_t c, double wgt) {
                      for (int q = first; q < last; ++q)
                        s.at(static_cast<CloudMethod>(m), q, c) += share * wgt * v[q];
                    });
}

CloudValues grain_values(const Radial& p, double m, const Vec3& v, bool touching) {
  const double vr = v[1] * p.cy + v[2] * p.cz, vt = -v[1] * p.cz + v[2] * p.cy;
  CloudValues q{};
  q[kWeight] = 1.0;
  q[kTouching] = touching ? 1.0 : 0.0;
  q[kPx] = m * v[0], q[kPr] = m * vr, q[kPt] = m * vt;
  q[kKxx] = m * v[0] * v[0], q[kKrr] = m * vr * vr, q[kKtt] = m * vt * vt, q[kKxr] = m * v[0] * vr;
  return q;
}

CloudValues contact_values(const Radial& p, const Vec3& f, const Vec3& d) {
  const double fr = f[1] * p.cy + f[2] * p.cz, ft = -f[1] * p.cz + f[2] * p.cy;
  const double dr = d[1] * p.cy + d[2] * p.cz, dt = -d[1] * p.cz + d[2] * p.cy;
  CloudValues q{};
  q[kCxx] = f[0] * d[0], q[kCrr] = fr * dr, q[kCtt] = ft * dt, q[kCxr] = 0.5 * (f[0] * dr + fr * d[0]);
  return q;
}

}  // namespace

const char* cloud_method_name(CloudMethod m) { return m == CloudMethod::Bins ? "bins" : "gaussian"; }

CloudGrid CloudGrid::make(double behind, double ahead, double radius, double dx, double dr, double width) {
  CloudGrid g;
  g.behind = behind, g.ahead = ahead, g.radius = radius, g.dx = dx, g.dr = dr, g.width = width;
  g.nx = std::max(1, static_cast<int>(std::lround((ahead + behind) / dx)));
  g.nr = std::max(1, static_cast<int>(std::lround(radius / dr)));
  return g;
}

double CloudGrid::cell_volume(int j) const {
  const double r0 = j * bin_r(), r1 = (j + 1) * bin_r();
  return std::numbers::pi * (r1 * r1 - r0 * r0) * bin_x();
}

double gaussian_share(double a, double b, double c, double w) {
  const double s = 1.0 / (std::numbers::sqrt2 * w);
  return 0.5 * (std::erf((b - c) * s) - std::erf((a - c) * s));
}

double gaussian_annulus_share(double r0, double r1, double rho, double w) {
  const Legendre& gl = legendre();
  const int pieces = std::max(1, static_cast<int>(std::ceil((r1 - r0) / (0.5 * w))));
  const double h = (r1 - r0) / pieces, inv_w2 = 1.0 / (w * w);
  double total = 0.0;
  for (int p = 0; p < pieces; ++p)
    for (int k = 0; k < Legendre::n; ++k) {
      const double r = r0 + (p + gl.x[k]) * h;
      const double d = r - rho;
      // exp(-(r^2 + rho^2)/2w^2) I0(r rho/w^2) = exp(-(r - rho)^2/2w^2) e^(-a) I0(a), a = r rho/w^2:
      // the scaled Bessel function keeps it finite far from the axis.
      total += gl.w[k] * h * r * inv_w2 * std::exp(-0.5 * d * d * inv_w2) *
               gsl_sf_bessel_I0_scaled(r * rho * inv_w2);
    }
  return total;
}

double gaussian_kernel(double d, double w) {
  const double norm = std::pow(2.0 * std::numbers::pi * w * w, -1.5);
  return norm * std::exp(-0.5 * d * d / (w * w));
}

std::vector<CloudContact> touching_pairs(const System& sys, const NeighbourList& nl,
                                         std::vector<std::uint8_t>& touching) {
  const Grains& g = sys.grains;
  touching.assign(g.size(), 0);
  std::vector<CloudContact> out;
  const Box::Image image = sys.box.image();
  const ContactLaw& law = sys.grain_law;
  for (std::size_t i = 0; i + 1 < nl.offset.size(); ++i)
    nl.for_each_partner(i, [&](std::uint32_t j, std::uint32_t) {
      const double dx = image(g.x[i] - g.x[j], 0), dy = image(g.y[i] - g.y[j], 1),
                   dz = image(g.z[i] - g.z[j], 2);
      const double r2 = dx * dx + dy * dy + dz * dz;
      if (!(r2 < law.shell2())) return;
      const PairContribution p =
          pair_contribution<true>(law, dx, dy, dz, r2, g.vx[i] - g.vx[j], g.vy[i] - g.vy[j],
                                  g.vz[i] - g.vz[j], g.wx[i] + g.wx[j], g.wy[i] + g.wy[j], g.wz[i] + g.wz[j]);
      out.push_back({{g.x[j], g.y[j], g.z[j]}, {dx, dy, dz}, {p.fx, p.fy, p.fz}});
      touching[i] = touching[j] = 1;
    });
  const Intruder& in = sys.intruder;
  if (!in.present) return out;
  const ContactLaw& il = sys.intruder_law;
  for (const std::uint32_t j : nl.intruder) {
    const double dx = image(g.x[j] - in.x[0], 0), dy = image(g.y[j] - in.x[1], 1),
                 dz = image(g.z[j] - in.x[2], 2);
    const double r2 = dx * dx + dy * dy + dz * dz;
    if (!(r2 < il.shell2())) continue;
    const PairContribution p =
        pair_contribution<true>(il, dx, dy, dz, r2, g.vx[j] - in.v[0], g.vy[j] - in.v[1], g.vz[j] - in.v[2],
                                g.wx[j] + in.w[0], g.wy[j] + in.w[1], g.wz[j] + in.w[2]);
    out.push_back({in.x, {dx, dy, dz}, {p.fx, p.fy, p.fz}});
    touching[j] = 1;
  }
  return out;
}

CloudSums::CloudSums(const CloudGrid& g)
    : grid(g), sum(std::size_t{kCloudMethods} * kCloudSums * g.cells(), 0.0) {}

void CloudSums::save(ByteWriter& w) const {
  w.put(samples);
  w.put(sum);
}

void CloudSums::load(ByteReader& in) {
  in.get(samples);
  const std::size_t n = sum.size();
  in.get(sum);
  if (sum.size() != n) in.fail("cloud sums of another grid");
}

void add_cloud_sample(const System& sys, const std::vector<CloudContact>& contacts,
                      const std::vector<std::uint8_t>& touching, const Vec3& com_velocity, CloudSums& sums) {
  const Grains& g = sys.grains;
  const Box& box = sys.box;
  const Vec3 c = sys.intruder.present ? sys.intruder.x : Vec3{};
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double x = box.min_image(g.x[i] - c[0], 0), y = box.min_image(g.y[i] - c[1], 1),
                 z = box.min_image(g.z[i] - c[2], 2);
    const Vec3 v{g.vx[i] - com_velocity[0], g.vy[i] - com_velocity[1], g.vz[i] - com_velocity[2]};
    add_point(sums, sys, x, y, z, 1.0, grain_values(radial(y, z), g.mass, v, touching[i] != 0), kWeight,
              kCxx);
  }
  constexpr double share = 1.0 / kCloudSegmentPoints;
  for (const CloudContact& k : contacts)
    for (int p = 0; p < kCloudSegmentPoints; ++p) {
      const double s = (p + 0.5) * share;
      const double x = box.min_image(k.from[0] + s * k.branch[0] - c[0], 0);
      const double y = box.min_image(k.from[1] + s * k.branch[1] - c[1], 1);
      const double z = box.min_image(k.from[2] + s * k.branch[2] - c[2], 2);
      add_point(sums, sys, x, y, z, share, contact_values(radial(y, z), k.force, k.branch), kCxx, kCloudSums);
    }
  ++sums.samples;
}

CloudCell cloud_cell(const CloudSums& s, CloudMethod m, int i, int j, double grain_mass, double core) {
  const std::size_t c = s.grid.cell(i, j);
  auto q = [&](int k) { return s.at(m, k, c); };
  CloudCell o{};
  o.x = s.grid.x_centre(i), o.r = s.grid.r_centre(j), o.volume = s.grid.cell_volume(j);
  o.samples = static_cast<double>(s.samples);
  const double per = s.samples > 0 ? 1.0 / (o.samples * o.volume) : kNaN;  // 1 / (samples V)
  const double W = q(kWeight), M = grain_mass * W;
  o.grains = s.samples > 0 ? W / o.samples : kNaN;
  o.n = W * per;
  o.phi = o.n * std::numbers::pi / 6.0 * core * core * core;
  o.mass_density = M * per;
  o.px = q(kPx) * per;
  const double u[3] = {M > 0.0 ? q(kPx) / M : kNaN, M > 0.0 ? q(kPr) / M : kNaN, M > 0.0 ? q(kPt) / M : kNaN};
  o.ux = u[0], o.ur = u[1];
  // Fluctuations about the local mean: sum W m (v - u)^2 = sum W m v^2 - M u^2.
  const double K = q(kKxx) + q(kKrr) + q(kKtt);
  const double P2 = q(kPx) * q(kPx) + q(kPr) * q(kPr) + q(kPt) * q(kPt);
  o.T = W > 0.0 ? (K - P2 / M) / (3.0 * W) : kNaN;
  o.touching = W > 0.0 ? q(kTouching) / W : kNaN;
  // sum W m (v_a - u_a)(v_b - u_b) = K_ab - P_a P_b / M.
  const double Pa[4][2] = {{q(kPx), q(kPx)}, {q(kPr), q(kPr)}, {q(kPt), q(kPt)}, {q(kPx), q(kPr)}};
  const int K_of[4] = {kKxx, kKrr, kKtt, kKxr}, C_of[4] = {kCxx, kCrr, kCtt, kCxr};
  for (int a = 0; a < 4; ++a) {
    o.kin[a] = (q(K_of[a]) - (M > 0.0 ? Pa[a][0] * Pa[a][1] / M : 0.0)) * per;
    o.con[a] = q(C_of[a]) * per;
  }
  return o;
}

}  // namespace imd
