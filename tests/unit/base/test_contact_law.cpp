// Unit tests of the pair physics alone: imd::ContactLaw and imd::pair_contribution, checked
// against the formulas of docs/model.md written out independently here, and against the invariants a
// pair must keep (Newton's third law, angular momentum, the sign and size of the frictional power).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <utility>

#include "intrudermd/base/contact_law.hpp"
#include "intrudermd/forces/forces.hpp"
#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/base/system.hpp"
#include "support.hpp"

namespace {

using imd::ContactLaw;
using imd::PairContribution;
using V = std::array<double, 3>;

constexpr double kEps = std::numeric_limits<double>::epsilon();

V add(V a, V b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
V sub(V a, V b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
V scale(double s, V a) { return {s * a[0], s * a[1], s * a[2]}; }
double dot(V a, V b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(V a) { return std::sqrt(dot(a, a)); }
V cross(V a, V b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// The paper's grain-grain law, with friction.
ContactLaw paper_law() { return ContactLaw{1.0, 1.1, 10.0, 0.1}; }

PairContribution contribution(const ContactLaw& c, V d, V dv, V W) {
  return imd::pair_contribution<true>(c, d[0], d[1], d[2], dot(d, d), dv[0], dv[1], dv[2], W[0], W[1], W[2]);
}

// ---------------------------------------------------------------- normal force and potential

// F(r) = -dV/dr by central differences, for the grain law and both intruder laws.
TEST(ContactLaw, NormalForceIsMinusDerivativeOfPotential) {
  for (double k : {0.0, 3.0, 5.0}) {
    const ContactLaw c = k > 0.0 ? paper_law().scaled(k) : paper_law();
    const double width = c.shell - c.core;
    for (double frac : {0.02, 0.1, 0.3, 0.5, 0.7, 0.9, 0.98}) {
      const double r = c.core + frac * width;
      const double g = r - c.core;
      // Step a small fraction of the gap to the core, where V varies on the scale g.
      const double h = 1e-4 * g;
      const double numeric = -(c.potential(r + h) - c.potential(r - h)) / (2.0 * h);
      const double exact = c.normal_force(r);
      // Truncation h^2 |V'''| / 6: the 1/g^2 factor gives V''' = 12 |V'| / g^2 (the leading
      // term, 2 (h/g)^2 |V'|, met to 2% at small g), the (R2 - r)^2 factor at most a relative
      // (g/(R2-r))^2 more; round-off of the difference ~eps V / h; factor 2 for higher orders.
      const double s = c.shell - r;
      const double trunc = 2.0 * (h / g) * (h / g) * std::fabs(exact) * (1.0 + (g / s) * (g / s));
      const double round = 8.0 * kEps * c.potential(r) / h;
      EXPECT_NEAR(numeric, exact, 2.0 * (trunc + round)) << "k=" << k << " r=" << r;
      EXPECT_GT(exact, 0.0) << "repulsive inside the shell, k=" << k << " r=" << r;
    }
  }
}

// The closed form itself at one point, so that a law consistent with its own (wrong) potential
// cannot pass: F = 2 V0 (R2 - R1)(R2 - r)/(r - R1)^3, V = V0 ((R2 - r)/(r - R1))^2.
TEST(ContactLaw, ClosedFormValues) {
  const ContactLaw c = paper_law();
  const double r = 1.04;
  // 2*10*0.1*0.06/0.04^3 = 0.12/6.4e-5 = 1875 and 10*(0.06/0.04)^2 = 22.5, to round-off.
  EXPECT_NEAR(c.normal_force(r), 1875.0, 1e-11 * 1875.0);
  EXPECT_NEAR(c.potential(r), 22.5, 1e-13 * 22.5);
  const ContactLaw ci = c.scaled(3.0);  // R1 = 2, R2 = 2.2
  // 2*10*0.2*0.1/0.1^3 = 400 and 10*(0.1/0.1)^2 = 10.
  EXPECT_NEAR(ci.normal_force(2.1), 400.0, 1e-11 * 400.0);
  EXPECT_NEAR(ci.potential(2.1), 10.0, 1e-12 * 10.0);
}

TEST(ContactLaw, ZeroAtAndBeyondShellAndContinuousThere) {
  for (double k : {0.0, 3.0, 5.0}) {
    const ContactLaw c = k > 0.0 ? paper_law().scaled(k) : paper_law();
    EXPECT_EQ(c.normal_force(c.shell), 0.0);
    EXPECT_EQ(c.potential(c.shell), 0.0);
    for (double beyond : {1e-12, 1e-3, 0.5, 10.0}) {
      EXPECT_EQ(c.normal_force(c.shell + beyond), 0.0);
      EXPECT_EQ(c.potential(c.shell + beyond), 0.0);
    }
    // Just inside, F ~ K delta and V ~ K delta^2 / 2 with K = 2 V0 / (R2 - R1)^2 the stiffness
    // at the edge: both vanish continuously (factor 1.01 covers the O(delta/(R2-R1)) curvature).
    const double K = 2.0 * c.v0 / ((c.shell - c.core) * (c.shell - c.core));
    for (double delta : {1e-4, 1e-7, 1e-10}) {
      const double r = c.shell - delta;
      const double d = c.shell - r;  // the representable delta
      EXPECT_GT(c.normal_force(r), 0.0);
      EXPECT_LE(c.normal_force(r), 1.01 * K * d) << "k=" << k << " delta=" << delta;
      EXPECT_LE(c.potential(r), 1.01 * 0.5 * K * d * d) << "k=" << k << " delta=" << delta;
    }
    // The pair kernel agrees at the edge: no force step when a pair enters the shell.
    const double r = std::nextafter(c.shell, 0.0);
    const PairContribution p =
        imd::pair_contribution<true>(c, r, 0, 0, r * r, -1.0, 0.3, 0.2, 0.5, -0.1, 0.7);
    EXPECT_LE(norm({p.fx, p.fy, p.fz}), (1.0 + c.mu) * 1.01 * K * (c.shell - r) + 1e-300);
  }
}

TEST(ContactLaw, ScaledLawForIntruder) {
  for (double k : {3.0, 5.0, 1.0, 7.5}) {
    const ContactLaw base = paper_law();
    const ContactLaw c = base.scaled(k);
    EXPECT_DOUBLE_EQ(c.core, 0.5 * (1.0 + k));
    EXPECT_DOUBLE_EQ(c.shell, 1.1 * 0.5 * (1.0 + k));
    EXPECT_EQ(c.v0, base.v0);
    EXPECT_EQ(c.mu, base.mu);
  }
  // k = 1 is a grain: the scaled law must be the grain law itself.
  const ContactLaw one = paper_law().scaled(1.0);
  EXPECT_EQ(one.core, 1.0);
  EXPECT_EQ(one.shell, 1.1);
}

// ---------------------------------------------------------------- one frictional pair by hand

// A generic configuration: no symmetry, spins on both, relative velocity with normal and
// tangential parts.
struct Config {
  V ri{3.84, 4.01, 5.92};
  V rj{3.10, 4.51, 5.40};  // d = ri - rj = (0.74, -0.50, 0.52), r = 1.0335
  V vi{0.3, -1.2, 0.8}, vj{-0.4, 0.25, 1.1};
  V wi{1.5, -0.7, 2.2}, wj{-0.3, 0.9, 0.4};
  V d() const { return sub(ri, rj); }
};

struct Hand {
  V fn, ff, tau;
  V vij;
  double fn_mag;
};

// docs/model.md, "Interactions", written out directly.
Hand by_hand(const ContactLaw& c, const Config& s) {
  Hand h;
  const V rij = s.d();
  const double r = norm(rij);
  const V n = scale(1.0 / r, rij);
  h.fn_mag = 2.0 * c.v0 * (c.shell - c.core) * (c.shell - r) / std::pow(r - c.core, 3);
  h.fn = scale(h.fn_mag, n);
  h.vij = sub(sub(s.vi, s.vj), scale(0.5, cross(add(s.wi, s.wj), rij)));
  h.ff = scale(-c.mu * h.fn_mag / norm(h.vij), h.vij);
  h.tau = scale(-0.5, cross(rij, h.ff));
  return h;
}

TEST(PairContribution, MatchesHandComputation) {
  const ContactLaw c = paper_law();
  const Config s;
  const double r = norm(s.d());
  ASSERT_GT(r, c.core);
  ASSERT_LT(r, c.shell);
  const Hand h = by_hand(c, s);
  const PairContribution p = contribution(c, s.d(), sub(s.vi, s.vj), add(s.wi, s.wj));
  // Same formulas evaluated in a different order: agreement to a few ulps of the largest term.
  const double tol_f = 64.0 * kEps * h.fn_mag;
  const V f = add(h.fn, h.ff);
  EXPECT_NEAR(p.fx, f[0], tol_f);
  EXPECT_NEAR(p.fy, f[1], tol_f);
  EXPECT_NEAR(p.fz, f[2], tol_f);
  const double tol_t = 64.0 * kEps * c.mu * h.fn_mag * r;
  EXPECT_NEAR(p.tx, h.tau[0], tol_t);
  EXPECT_NEAR(p.ty, h.tau[1], tol_t);
  EXPECT_NEAR(p.tz, h.tau[2], tol_t);
  const double power = dot(h.ff, h.vij);
  EXPECT_NEAR(p.power, power, 64.0 * kEps * std::fabs(power));
  // The configuration must exercise friction for real: |F_f| = mu |F_n| and a torque.
  EXPECT_NEAR(norm(h.ff), c.mu * h.fn_mag, 1e-12 * h.fn_mag);
  EXPECT_GT(norm(h.tau), 0.05 * c.mu * h.fn_mag);
}

// Friction acts along the whole v_ij: its component along n is -mu|F_n| (v_ij.n)/|v_ij|, not
// zero (a tangential-only friction would make head-on impacts elastic).
TEST(PairContribution, FrictionHasNormalAndTangentialParts) {
  const ContactLaw c = paper_law();
  const Config s;
  const Hand h = by_hand(c, s);
  const PairContribution pf = contribution(c, s.d(), sub(s.vi, s.vj), add(s.wi, s.wj));
  const V d = s.d();
  const PairContribution pn = imd::pair_contribution<false>(c, d[0], d[1], d[2], dot(d, d), 0, 0, 0, 0, 0, 0);
  const V ff = sub({pf.fx, pf.fy, pf.fz}, {pn.fx, pn.fy, pn.fz});
  const V n = scale(1.0 / norm(d), d);
  const double along = dot(ff, n);
  const V tangential = sub(ff, scale(along, n));
  const double u = norm(h.vij);
  const double expect_along = -c.mu * h.fn_mag * dot(h.vij, n) / u;
  const double expect_tang = c.mu * h.fn_mag * norm(sub(h.vij, scale(dot(h.vij, n), n))) / u;
  // Subtracting the normal force (~1e3) from the total costs ~ulps of |F_n|.
  const double tol = 64.0 * kEps * h.fn_mag;
  EXPECT_NEAR(along, expect_along, tol);
  EXPECT_NEAR(norm(tangential), expect_tang, tol);
  // Both parts are a sizeable fraction of mu|F_n| in this configuration.
  EXPECT_GT(std::fabs(along), 0.1 * c.mu * h.fn_mag);
  EXPECT_GT(norm(tangential), 0.1 * c.mu * h.fn_mag);
}

// Power of one pair: F_f . v_ij = -mu |F_n||v_ij| <= 0, and it is the whole non-conservative
// power of the pair's forces and torques on both bodies (F on i, -F on j, tau on both).
TEST(PairContribution, FrictionalPowerIsTheTotalDissipation) {
  for (double k : {0.0, 3.0}) {
    const ContactLaw c = k > 0.0 ? paper_law().scaled(k) : paper_law();
    Config s;
    if (k > 0.0) s.ri = add(s.rj, scale(2.05 / norm(s.d()), s.d()));  // inside the k = 3 shell
    const V d = s.d();
    const V dv = sub(s.vi, s.vj), W = add(s.wi, s.wj);
    const PairContribution p = contribution(c, d, dv, W);
    const PairContribution pn =
        imd::pair_contribution<false>(c, d[0], d[1], d[2], dot(d, d), 0, 0, 0, 0, 0, 0);
    const Hand h = by_hand(c, s);
    const double expect = -c.mu * h.fn_mag * norm(h.vij);
    EXPECT_LT(p.power, 0.0);
    EXPECT_NEAR(p.power, expect, 64.0 * kEps * std::fabs(expect));
    const V F{p.fx, p.fy, p.fz}, tau{p.tx, p.ty, p.tz};
    const double total = dot(F, s.vi) + dot(scale(-1.0, F), s.vj) + dot(tau, s.wi) + dot(tau, s.wj);
    const double conservative = dot({pn.fx, pn.fy, pn.fz}, dv);  // = -dV/dt
    // Cancellation against the conservative power |F_n||dv| sets the round-off scale.
    const double tol = 64.0 * kEps * h.fn_mag * (norm(dv) + norm(W) * norm(d));
    EXPECT_NEAR(total - conservative, p.power, tol) << "k=" << k;
  }
}

// r_i x F_i + r_j x F_j + tau_i + tau_j = 0 with F_j = -F_i and tau_j = tau_i: only possible
// because tau = -r_ij x F_f / 2 exactly balances the off-centre friction.
TEST(PairContribution, ConservesAngularMomentum) {
  const ContactLaw c = paper_law();
  const Config s;
  const PairContribution p = contribution(c, s.d(), sub(s.vi, s.vj), add(s.wi, s.wj));
  const V F{p.fx, p.fy, p.fz}, tau{p.tx, p.ty, p.tz};
  const V L = add(add(cross(s.ri, F), cross(s.rj, scale(-1.0, F))), scale(2.0, tau));
  // Each term is ~|r||F| ~ 7 * 1.7e3: round-off of their sum.
  const double tol = 64.0 * kEps * norm(s.ri) * norm(F);
  EXPECT_NEAR(L[0], 0.0, tol);
  EXPECT_NEAR(L[1], 0.0, tol);
  EXPECT_NEAR(L[2], 0.0, tol);
  // Without the torque the orbital part alone would not balance: the test has teeth.
  const V orbital = add(cross(s.ri, F), cross(s.rj, scale(-1.0, F)));
  EXPECT_GT(norm(orbital), 1e6 * tol);
}

// ---------------------------------------------------------------- v_ij = 0

TEST(PairContribution, ZeroRelativeVelocityGivesNoFriction) {
  const ContactLaw c = paper_law();
  // Exactly zero two ways: at rest, and rolling (dv = W x d / 2 exactly in binary).
  const V d{1.05, 0.0, 0.0};
  const V W{0.0, 0.0, 2.0};
  const V rolling_dv{0.0, 1.05, 0.0};  // 0.5 * (2 * 1.05) == 1.05 exactly
  const PairContribution pn = imd::pair_contribution<false>(c, d[0], d[1], d[2], dot(d, d), 0, 0, 0, 0, 0, 0);
  for (const auto& [dv, w] : {std::pair<V, V>{V{0, 0, 0}, V{0, 0, 0}}, {rolling_dv, W}}) {
    const PairContribution a = contribution(c, d, dv, w);
    const PairContribution b = contribution(c, d, dv, w);
    for (double x : {a.fx, a.fy, a.fz, a.tx, a.ty, a.tz, a.power}) EXPECT_TRUE(std::isfinite(x));
    EXPECT_EQ(a.fx, pn.fx);
    EXPECT_EQ(a.fy, pn.fy);
    EXPECT_EQ(a.fz, pn.fz);
    EXPECT_EQ(a.tx, 0.0);
    EXPECT_EQ(a.ty, 0.0);
    EXPECT_EQ(a.tz, 0.0);
    EXPECT_EQ(a.power, 0.0);
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "not deterministic";
  }
  // Zero means exactly zero: a tiny but resolvable v_ij still gets the full mu |F_n|.
  const PairContribution tiny = contribution(c, d, {0.0, 1e-150, 0.0}, {0, 0, 0});
  EXPECT_NEAR(std::fabs(tiny.fy), c.mu * c.normal_force(1.05), 1e-14 * c.normal_force(1.05));
  EXPECT_LT(tiny.fy, 0.0);
}

// The step guard's rates from pair_contribution<., true>: the stiffness is -d|F_n|/dr (central
// differences of ContactLaw::normal_force, which the test above ties to the potential), the
// closing rate is the closing speed over the gap to the core, zero when the pair separates; and
// asking for the rates changes nothing else.
TEST(PairContribution, RatesAreTheStiffnessAndTheClosingRate) {
  for (double k : {0.0, 3.0}) {
    const ContactLaw c = k > 0.0 ? paper_law().scaled(k) : paper_law();
    const double width = c.shell - c.core;
    for (double frac : {0.03, 0.2, 0.5, 0.8, 0.97}) {
      const double r = c.core + frac * width;
      const V n = scale(1.0 / norm({0.3, -0.5, 0.8}), {0.3, -0.5, 0.8});
      const V d = scale(r, n);
      for (double approach : {-2.0, 0.7}) {  // dv . n < 0: closing
        const V dv = add(scale(approach, n), {0.4, 0.1, -0.2});
        const V W{0.3, -1.2, 0.5};
        const auto p = imd::pair_contribution<true, true>(c, d[0], d[1], d[2], dot(d, d), dv[0], dv[1], dv[2],
                                                          W[0], W[1], W[2]);
        const double h = 1e-5 * (r - c.core);
        const double numeric = -(c.normal_force(r + h) - c.normal_force(r - h)) / (2.0 * h);
        // Truncation ~ (h/g)^2 times the stiffness, with factors from the 1/g^4 (20 h^2/g^2 is
        // generous); round-off eps |F_n| / h.
        const double g = r - c.core;
        const double tol = 20.0 * (h / g) * (h / g) * numeric + 4.0 * kEps * c.normal_force(r) / h;
        EXPECT_NEAR(p.stiffness, numeric, tol) << "k=" << k << " r=" << r;
        // The kernel takes r from sqrt(|d|^2), off by ~2 eps r, and the gap g = r - R1 then by
        // 2 eps r / g relatively: 1/g^4 makes that 8 eps r / g; 32 eps for the operations.
        const double rel = (8.0 * r / g + 32.0) * kEps;
        EXPECT_NEAR(p.stiffness, c.stiffness(r), rel * c.stiffness(r));
        const double closing_speed = -dot(dv, n);
        const double want = closing_speed > 0.0 ? closing_speed / g : 0.0;
        EXPECT_NEAR(p.closing, want, rel * (std::fabs(want) + norm(dv) / g)) << approach;
        if (closing_speed <= 0.0) { EXPECT_EQ(p.closing, 0.0); }
        const PairContribution q = contribution(c, d, dv, W);
        EXPECT_EQ(p.fx, q.fx);
        EXPECT_EQ(p.ty, q.ty);
        EXPECT_EQ(p.power, q.power);
      }
    }
  }
}

// ---------------------------------------------------------------- the pair loop applies it

// compute_forces must put +F on i, -F on j and the same torque on both (grain pair and intruder
// pair), exactly the values of pair_contribution.
TEST(PairContribution, PairLoopAppliesThirdLawAndEqualTorques) {
  for (double k : {0.0, 3.0}) {
    for (int threads : {1, 2}) {
      imd::System sys = imd::test::make_system({20.0, 20.0, 20.0}, 0.1, k);
      const Config s;
      sys.grains.resize(k > 0.0 ? 1 : 2);
      V ri = s.ri;
      if (k > 0.0) {
        ri = add(s.rj, scale(2.05 / norm(s.d()), s.d()));
        sys.intruder.id = 1;
        sys.intruder.x = ri;
        sys.intruder.v = s.vi;
        sys.intruder.w = s.wi;
      } else {
        sys.grains.x[1] = ri[0], sys.grains.y[1] = ri[1], sys.grains.z[1] = ri[2];
        sys.grains.vx[1] = s.vi[0], sys.grains.vy[1] = s.vi[1], sys.grains.vz[1] = s.vi[2];
        sys.grains.wx[1] = s.wi[0], sys.grains.wy[1] = s.wi[1], sys.grains.wz[1] = s.wi[2];
      }
      sys.grains.x[0] = s.rj[0], sys.grains.y[0] = s.rj[1], sys.grains.z[0] = s.rj[2];
      sys.grains.vx[0] = s.vj[0], sys.grains.vy[0] = s.vj[1], sys.grains.vz[0] = s.vj[2];
      sys.grains.wx[0] = s.wj[0], sys.grains.wy[0] = s.wj[1], sys.grains.wz[0] = s.wj[2];

      imd::NeighbourList nl;
      nl.sort_every = 0;  // keep storage order = the order set above
      nl.build(sys, threads);
      imd::ForceBuffers buf;
      const imd::ForceTally tally =
          imd::compute_forces(sys, nl, buf, threads, imd::Kernel{true, true, false});
      ASSERT_EQ(tally.contacts, 1u);
      ASSERT_FALSE(tally.overlap.found);

      const ContactLaw& c = k > 0.0 ? sys.intruder_law : sys.grain_law;
      const V d = sub(ri, s.rj);
      const PairContribution p = contribution(c, d, sub(s.vi, s.vj), add(s.wi, s.wj));
      const imd::Grains& g = sys.grains;
      V Fi, Ti;
      if (k > 0.0) {
        Fi = sys.intruder.f, Ti = sys.intruder.t;
      } else {
        Fi = {g.fx[1], g.fy[1], g.fz[1]}, Ti = {g.tx[1], g.ty[1], g.tz[1]};
      }
      const V Fj{g.fx[0], g.fy[0], g.fz[0]}, Tj{g.tx[0], g.ty[0], g.tz[0]};
      // The loop and this call may contract to FMAs differently, and the grain loop's i is the
      // other grain (d -> -d): agreement to a few ulps, not bits.
      const double tol_f = 16.0 * kEps * norm({p.fx, p.fy, p.fz});
      const double tol_t = 16.0 * kEps * norm({p.tx, p.ty, p.tz});
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(Fi[a], (a == 0 ? p.fx : a == 1 ? p.fy : p.fz), tol_f) << "k=" << k;
        EXPECT_NEAR(Ti[a], (a == 0 ? p.tx : a == 1 ? p.ty : p.tz), tol_t) << "k=" << k;
      }
      // Within the loop one value is applied to both bodies: these hold bit for bit.
      EXPECT_EQ(Fj, (V{-Fi[0], -Fi[1], -Fi[2]})) << "k=" << k << " threads=" << threads;
      EXPECT_EQ(Tj, Ti) << "k=" << k << " threads=" << threads;
      EXPECT_NEAR(tally.dissipation, -p.power, 16.0 * kEps * std::fabs(p.power));
    }
  }
}

}  // namespace
