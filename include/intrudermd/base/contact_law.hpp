#pragma once
// The pair physics of one contact, as a small value function the pair loops call (and the unit
// tests call alone). Core-shell repulsion plus Coulomb-like friction along the whole relative
// velocity at the midpoint, exactly as in docs/model.md:
//   V(r)  = V0 ((R2 - r)/(r - R1))^2            for R1 <= r < R2
//   F_n   = 2 V0 (R2 - R1)(R2 - r)/(r - R1)^3 n  (on i, n = r_ij / r)
//   v_ij  = v_i - v_j - (w_i + w_j) x r_ij / 2
//   F_f   = -mu |F_n| v_ij / |v_ij|              (on i; zero when v_ij = 0 exactly)
//   tau   = -r_ij x F_f / 2                       (on i and, the same vector, on j)
// At v_ij = 0 the direction is undefined; we take F_f = 0 there, which is the limit of the
// dissipated power -mu |F_n| |v_ij| and keeps the force finite and deterministic.
#include <cmath>

namespace imd {

struct ContactLaw {
  double core = 1.0;   // R1: hard-core contact distance
  double shell = 1.1;  // R2: outer edge of the repulsive shell
  double v0 = 10.0;    // potential amplitude
  double mu = 0.1;     // friction coefficient

  double core2() const { return core * core; }
  double shell2() const { return shell * shell; }

  // Intruder of diameter k (in units of R1) against a grain: R1 -> (1 + k)/2 R1, R2 -> (1 + k)/2 R2.
  ContactLaw scaled(double k) const {
    ContactLaw c = *this;
    c.core = 0.5 * (1.0 + k) * core;
    c.shell = 0.5 * (1.0 + k) * shell;
    return c;
  }

  double potential(double r) const {
    if (r >= shell) return 0.0;
    const double q = (shell - r) / (r - core);
    return v0 * q * q;
  }
  // |F_n| at distance r (the radial force, positive = repulsive).
  double normal_force(double r) const {
    if (r >= shell) return 0.0;
    const double g = r - core;
    return 2.0 * v0 * (shell - core) * (shell - r) / (g * g * g);
  }
  // Stiffness -d|F_n|/dr = 2 V0 (R2 - R1)(g + 3 (R2 - r)) / g^4, g = r - R1: what sets the
  // collision's time scale near closest approach.
  double stiffness(double r) const {
    if (r >= shell) return 0.0;
    const double g = r - core;
    return 2.0 * v0 * (shell - core) * (g + 3.0 * (shell - r)) / (g * g * g * g);
  }
};

// What one pair contributes: the force on i (minus it on j), its frictional part, the torque on
// each of i and j (the same vector) and the frictional power F_f . v_ij (<= 0); Guarded, also
// what the step guard needs: how fast the pair closes its gap to the core, and how stiff the
// contact is, from the same reciprocals.
struct PairContribution {
  double fx, fy, fz;
  double ffx, ffy, ffz;
  double tx, ty, tz;
  double power;
  double closing;    // Guarded: closing speed / (r - R1), 1/time (0 when separating)
  double stiffness;  // Guarded: -d|F_n|/dr
};

// d = r_i - r_j (minimum image) with core2 < r2 < shell2; dv = v_i - v_j; W = w_i + w_j.
// (One division for the three reciprocals, 1/(r g |v_ij|) then products, measures no faster,
// 0.94-1.07x of this form in the forces benchmark: the loop waits on its gathers, not on the
// divider.)
template <bool Friction, bool Guarded = false>
inline PairContribution pair_contribution(const ContactLaw& c, double dx, double dy, double dz, double r2,
                                          double dvx, double dvy, double dvz, double Wx, double Wy,
                                          double Wz) {
  PairContribution p{};
  const double r = std::sqrt(r2);
  const double gap = r - c.core;
  const double s = c.shell - r;
  const double inv_r = 1.0 / r;
  const double inv_gap = 1.0 / gap;
  const double a = 2.0 * c.v0 * (c.shell - c.core);
  const double fmag = a * s * inv_gap * inv_gap * inv_gap;
  const double fn = fmag * inv_r;
  p.fx = fn * dx;
  p.fy = fn * dy;
  p.fz = fn * dz;
  if constexpr (Friction) {
    // Relative velocity at the midpoint: dv - (W x d)/2.
    const double ux = dvx - 0.5 * (Wy * dz - Wz * dy);
    const double uy = dvy - 0.5 * (Wz * dx - Wx * dz);
    const double uz = dvz - 0.5 * (Wx * dy - Wy * dx);
    const double u2 = ux * ux + uy * uy + uz * uz;
    const double scale = u2 > 0.0 ? -c.mu * fmag / std::sqrt(u2) : 0.0;
    const double ffx = scale * ux, ffy = scale * uy, ffz = scale * uz;
    p.ffx = ffx, p.ffy = ffy, p.ffz = ffz;
    p.fx += ffx;
    p.fy += ffy;
    p.fz += ffz;
    // tau = -(d x F_f)/2
    p.tx = -0.5 * (dy * ffz - dz * ffy);
    p.ty = -0.5 * (dz * ffx - dx * ffz);
    p.tz = -0.5 * (dx * ffy - dy * ffx);
    p.power = scale * u2;  // F_f . v_ij = -mu |F_n| |v_ij|
  }
  if constexpr (Guarded) {
    // -d|F_n|/dr = a (g + 3 s) / g^4 (ContactLaw::stiffness).
    const double closing = -(dvx * dx + dvy * dy + dvz * dz) * inv_r * inv_gap;
    p.closing = closing > 0.0 ? closing : 0.0;
    const double inv_gap2 = inv_gap * inv_gap;
    p.stiffness = a * (gap + 3.0 * s) * inv_gap2 * inv_gap2;
  }
  return p;
}

}  // namespace imd
