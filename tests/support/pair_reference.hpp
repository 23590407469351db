#pragma once
// The O(N^2) reference for the force loop: forces, torques, dissipation and potential summed
// directly over all pairs (imd::pair_contribution on every pair, minimum image by hand), with a
// round-off bound, and the check of the engine's forces against it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

#include "intrudermd/base/contact_law.hpp"
#include "intrudermd/forces/forces.hpp"
#include "intrudermd/base/system.hpp"
#include "support/periodic_scenes.hpp"

namespace imd::test {

// ---------------------------------------------------------------------------------------------
// The O(N^2) reference, keyed by particle id (the engine may re-sort its storage), with a
// first-order round-off bound carried along for every sum.
//
// Why the bound: the engine and this file call the same inline pair_contribution on the same
// operands (a pair met in the other orientation has d, dv negated exactly, which negates F and
// keeps tau bit for bit), but the compiler may contract a*b + c into an FMA differently at the
// two call sites (-march=native has FMA), and the engine sums the terms in another order (cells,
// thread slices, the two halves of Newton's third law). So each term may differ by its own
// evaluation error and each sum by the reordering error. With u = eps/2:
//  - r = sqrt(r2): relative error 2u, so gap g = r - R1 and s = R2 - r carry 2u r absolutely;
//    |F_n| = A s / g^3 (A = 2 V0 (R2 - R1)) then carries u (2 r A / g^3 + |F_n| (6 r / g + 8)).
//  - v_ij = dv - W x d / 2 carries ~3u (|dv| + |W||d|/2) per component, so its direction carries
//    4u / kappa with kappa = |v_ij| / (|dv| + |W||d|/2) (cancellation), and |F_f| = mu |F_n|.
//  - torque -d x F_f / 2: 2u |d||F_f| from the cross product plus |d| times the F_f error.
//  - reordering K terms changes a sum by at most (K - 1) eps sum|terms| (recursive summation).
// Each of the two evaluations is within sigma of the exact term, so they differ by 2 sigma; the
// final factor 2 covers the second-order terms and the operation counts rounded above. A wrong,
// missing or doubled pair is one whole term: ~1e13 times this tolerance.

struct Accumulated {
  Vec3 f{}, t{};
  int terms = 0;         // pair contributions summed into this particle
  double abs_f = 0.0;    // sum over terms of |F_n| + |F_f|
  double sigma_f = 0.0;  // sum over terms of the per-component evaluation error bound
  double abs_t = 0.0;    // sum over terms of |d||F_f|/2
  double sigma_t = 0.0;
};

inline double component_tolerance(int terms, double abs_sum, double sigma_sum) {
  return 2.0 * (2.0 * sigma_sum + (terms + 1) * kEps * abs_sum);
}

struct Reference {
  std::vector<Accumulated> grain;  // by grain id
  Accumulated intruder;
  double dissipation = 0.0, abs_power = 0.0, sigma_power = 0.0;
  double potential = 0.0, sigma_potential = 0.0;
  std::uint64_t contacts = 0;
  int overlaps = 0;
};

// |v_ij| relative to the size of the terms it is made of (1 = no cancellation).
inline double friction_conditioning(const Vec3& d, const Vec3& dv, const Vec3& W) {
  const Vec3 u{dv[0] - 0.5 * (W[1] * d[2] - W[2] * d[1]), dv[1] - 0.5 * (W[2] * d[0] - W[0] * d[2]),
               dv[2] - 0.5 * (W[0] * d[1] - W[1] * d[0])};
  return norm(u) / (norm(dv) + 0.5 * norm(W) * norm(d));
}

inline void add_term(Accumulated& a, const imd::PairContribution& p, double sign, double abs_f,
                     double sigma_f, double abs_t, double sigma_t) {
  a.f[0] += sign * p.fx;
  a.f[1] += sign * p.fy;
  a.f[2] += sign * p.fz;
  a.t[0] += p.tx;
  a.t[1] += p.ty;
  a.t[2] += p.tz;
  ++a.terms;
  a.abs_f += abs_f;
  a.sigma_f += sigma_f;
  a.abs_t += abs_t;
  a.sigma_t += sigma_t;
}

inline void pair_into(Reference& ref, const ContactLaw& law, bool friction, const Vec3& d, const Vec3& dv,
                      const Vec3& W, Accumulated& ai, Accumulated& aj) {
  const double r2 = norm2(d);
  if (r2 >= law.shell2()) return;
  if (r2 <= law.core2()) {
    ++ref.overlaps;
    return;
  }
  ++ref.contacts;
  const double u = 0.5 * kEps;
  const double r = std::sqrt(r2), g = r - law.core, sh = law.shell - r;
  const double A = 2.0 * law.v0 * (law.shell - law.core);
  const double fn = law.normal_force(r);
  const double d_fn = u * (2.0 * r * A / (g * g * g) + fn * (6.0 * r / g + 8.0));
  const double vpot = law.potential(r);
  ref.potential += vpot;
  ref.sigma_potential += 2.0 * vpot * (2.0 * u * r / g + 3.0 * u) + 4.0 * u * r * law.v0 * sh / (g * g);

  const imd::PairContribution p =
      friction
          ? imd::pair_contribution<true>(law, d[0], d[1], d[2], r2, dv[0], dv[1], dv[2], W[0], W[1], W[2])
          : imd::pair_contribution<false>(law, d[0], d[1], d[2], r2, 0, 0, 0, 0, 0, 0);
  double abs_f = fn, sigma_f = d_fn + 3.0 * u * fn, abs_t = 0.0, sigma_t = 0.0;
  if (friction) {
    const double kappa = friction_conditioning(d, dv, W);
    const double ff = law.mu * fn;
    const double d_ff = law.mu * d_fn + ff * u * (4.0 / kappa + 4.0);
    abs_f += ff;
    sigma_f += d_ff;
    abs_t = 0.5 * r * ff;
    sigma_t = 0.5 * r * (d_ff + 6.0 * u * ff);
    const double power = -p.power;  // mu |F_n| |v_ij|
    ref.dissipation += power;
    ref.abs_power += power;
    ref.sigma_power += power * (d_ff / ff + 3.0 * u / kappa + 2.0 * u);
  }
  add_term(ai, p, +1.0, abs_f, sigma_f, abs_t, sigma_t);
  add_term(aj, p, -1.0, abs_f, sigma_f, abs_t, sigma_t);  // -F on j, the same torque vector
}

inline Reference brute_force(const System& s) {
  const bool friction = s.grain_law.mu > 0.0;
  const imd::Grains& g = s.grains;
  const std::size_t n = g.size();
  Reference ref;
  ref.grain.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 vi = grain_v(s, i), vj = grain_v(s, j), wi = grain_w(s, i), wj = grain_w(s, j);
      pair_into(ref, s.grain_law, friction, separation(s.box, grain_x(s, i), grain_x(s, j)),
                {vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]}, {wi[0] + wj[0], wi[1] + wj[1], wi[2] + wj[2]},
                ref.grain[g.id[i]], ref.grain[g.id[j]]);
    }
  if (s.intruder.present) {
    const imd::Intruder& in = s.intruder;
    for (std::size_t j = 0; j < n; ++j) {
      const Vec3 vj = grain_v(s, j), wj = grain_w(s, j);
      pair_into(ref, s.intruder_law, friction, separation(s.box, in.x, grain_x(s, j)),
                {in.v[0] - vj[0], in.v[1] - vj[1], in.v[2] - vj[2]},
                {in.w[0] + wj[0], in.w[1] + wj[1], in.w[2] + wj[2]}, ref.intruder, ref.grain[g.id[j]]);
    }
    // The external force is one more (exact) term of the intruder's sum.
    ref.intruder.f[0] += s.external_force;
    ++ref.intruder.terms;
    ref.intruder.abs_f += std::abs(s.external_force);
  }
  return ref;
}

// Fills forces and torques with NaN: what compute_forces must overwrite cannot pass by luck.
inline void poison_forces(System& s, bool torques) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  imd::Grains& g = s.grains;
  for (imd::Array* a : {&g.fx, &g.fy, &g.fz}) std::fill(a->begin(), a->end(), nan);
  if (torques)
    for (imd::Array* a : {&g.tx, &g.ty, &g.tz}) std::fill(a->begin(), a->end(), nan);
  s.intruder.f = s.intruder.t = Vec3{nan, nan, nan};
}
// Engine forces (after build and compute_forces on `s`) against the reference, by id.
inline void expect_forces_match(const System& s, const Reference& ref, const imd::ForceTally& tally,
                                bool friction) {
  const imd::Grains& g = s.grains;
  ASSERT_EQ(g.size(), ref.grain.size());
  std::size_t bad = 0;
  double worst = 0.0;    // largest error in units of its tolerance, for the message
  double loosest = 0.0;  // largest force tolerance
  double scale = 0.0;    // mean over grains of sum |F| of their terms: the force scale
  for (const Accumulated& r : ref.grain) scale += r.abs_f / ref.grain.size();
  auto check = [&](const Accumulated& r, const Vec3& f, const Vec3& t, const char* who) {
    const double tf = component_tolerance(r.terms, r.abs_f, r.sigma_f);
    const double tt = component_tolerance(r.terms, r.abs_t, r.sigma_t);
    loosest = std::max(loosest, tf);
    for (int a = 0; a < 3; ++a) {
      const double ef = std::abs(f[a] - r.f[a]);
      if (!(ef <= tf)) {
        if (++bad < 5) ADD_FAILURE() << who << " force " << a << ": " << f[a] << " vs " << r.f[a];
      }
      if (tf > 0) worst = std::max(worst, ef / tf);
      if (!friction) continue;
      const double et = std::abs(t[a] - r.t[a]);
      if (!(et <= tt)) {
        if (++bad < 5) ADD_FAILURE() << who << " torque " << a << ": " << t[a] << " vs " << r.t[a];
      }
      if (tt > 0) worst = std::max(worst, et / tt);
    }
  };
  for (std::size_t i = 0; i < g.size(); ++i)
    check(ref.grain[g.id[i]], {g.fx[i], g.fy[i], g.fz[i]}, {g.tx[i], g.ty[i], g.tz[i]}, "grain");
  check(ref.intruder, s.intruder.f, s.intruder.t, "intruder");
  loosest /= scale;
  if (std::getenv("IMD_TEST_VERBOSE"))
    std::printf("force check: worst error %.3g of tolerance, loosest tolerance %.3g of scale\n", worst,
                loosest);
  EXPECT_EQ(bad, 0u) << "list-based forces differ from the O(N^2) sum (worst error " << worst
                     << " of its tolerance)";
  // The bound must stay tight, or the comparison would not see a lost pair: measured <= 8e-13 of
  // the force scale for the placed scenes, <= 2e-11 after the moves of RebuildCriterion (pairs
  // at g = 0.03, where dF/dr ~ 1/g^4); the observed errors are below 0.5% of the bound. Any
  // pair force above 1e-10 of the scale (i.e. every pair not within ~1e-11 of its shell edge)
  // would be caught if lost or doubled.
  EXPECT_LT(loosest, 1e-10) << "round-off bound is too loose to be a test";
  // Without friction the kernel writes no grain torques (it carries no torque code), but the
  // intruder's is overwritten with zero.
  if (!friction) {
    for (int a = 0; a < 3; ++a) EXPECT_EQ(s.intruder.t[a], 0.0);
  }
  EXPECT_EQ(tally.contacts, ref.contacts);
  EXPECT_FALSE(tally.overlap.found);
  if (friction) {
    EXPECT_NEAR(tally.dissipation, ref.dissipation,
                component_tolerance(static_cast<int>(ref.contacts), ref.abs_power, ref.sigma_power));
    EXPECT_GT(tally.dissipation, 0.0);
  } else {
    EXPECT_EQ(tally.dissipation, 0.0);
  }
}

}  // namespace imd::test
