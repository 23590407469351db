// The neighbour lists and the force loop against an O(N^2) reference written here: forces,
// torques, dissipation and potential from imd::NeighbourList + imd::compute_forces must equal a
// direct sum over all pairs (imd::pair_contribution on every pair, minimum image by hand) for
// dense random scenes with the intruder, with pairs built to straddle every periodic face, edge
// and the corner; with and without friction, 1 and 2 threads, re-sorted storage and not. Then
// the lists themselves (half list, intruder list, cell size) and the rebuild criterion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "intrudermd/cell_grid.hpp"
#include "intrudermd/contact_law.hpp"
#include "intrudermd/errors.hpp"
#include "intrudermd/forces.hpp"
#include "intrudermd/neighbour_list.hpp"
#include "intrudermd/parallel.hpp"
#include "intrudermd/observables.hpp"
#include "intrudermd/preparation.hpp"
#include "intrudermd/system.hpp"
#include "support.hpp"
#include "support/full_list.hpp"

namespace {

using imd::Box;
using imd::ContactLaw;
using imd::NeighbourList;
using imd::System;
using imd::Vec3;

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kSkin = 0.3;
constexpr double kExternalForce = 0.7;  // nonzero, so a lost external force shows

Vec3 separation(const Box& box, const Vec3& a, const Vec3& b) {
  return {box.min_image(a[0] - b[0], 0), box.min_image(a[1] - b[1], 1),
          box.min_image(a[2] - b[2], 2)};
}
double norm2(const Vec3& d) { return d[0] * d[0] + d[1] * d[1] + d[2] * d[2]; }
double norm(const Vec3& d) { return std::sqrt(norm2(d)); }

Vec3 grain_x(const System& s, std::size_t i) { return {s.grains.x[i], s.grains.y[i], s.grains.z[i]}; }
Vec3 grain_v(const System& s, std::size_t i) { return {s.grains.vx[i], s.grains.vy[i], s.grains.vz[i]}; }
Vec3 grain_w(const System& s, std::size_t i) { return {s.grains.wx[i], s.grains.wy[i], s.grains.wz[i]}; }

void set_mu(System& s, double mu) {
  s.grain_law.mu = mu;
  s.intruder_law.mu = mu;
}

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
  int terms = 0;             // pair contributions summed into this particle
  double abs_f = 0.0;        // sum over terms of |F_n| + |F_f|
  double sigma_f = 0.0;      // sum over terms of the per-component evaluation error bound
  double abs_t = 0.0;        // sum over terms of |d||F_f|/2
  double sigma_t = 0.0;
};

double component_tolerance(int terms, double abs_sum, double sigma_sum) {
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
double friction_conditioning(const Vec3& d, const Vec3& dv, const Vec3& W) {
  const Vec3 u{dv[0] - 0.5 * (W[1] * d[2] - W[2] * d[1]), dv[1] - 0.5 * (W[2] * d[0] - W[0] * d[2]),
               dv[2] - 0.5 * (W[0] * d[1] - W[1] * d[0])};
  return norm(u) / (norm(dv) + 0.5 * norm(W) * norm(d));
}

void add_term(Accumulated& a, const imd::PairContribution& p, double sign, double abs_f,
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

void pair_into(Reference& ref, const ContactLaw& law, bool friction, const Vec3& d, const Vec3& dv,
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
      friction ? imd::pair_contribution<true>(law, d[0], d[1], d[2], r2, dv[0], dv[1], dv[2], W[0],
                                              W[1], W[2])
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

Reference brute_force(const System& s) {
  const bool friction = s.grain_law.mu > 0.0;
  const imd::Grains& g = s.grains;
  const std::size_t n = g.size();
  Reference ref;
  ref.grain.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Vec3 vi = grain_v(s, i), vj = grain_v(s, j), wi = grain_w(s, i), wj = grain_w(s, j);
      pair_into(ref, s.grain_law, friction, separation(s.box, grain_x(s, i), grain_x(s, j)),
                {vi[0] - vj[0], vi[1] - vj[1], vi[2] - vj[2]},
                {wi[0] + wj[0], wi[1] + wj[1], wi[2] + wj[2]}, ref.grain[g.id[i]], ref.grain[g.id[j]]);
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

// ---------------------------------------------------------------------------------------------
// Scenes.

struct Scene {
  Vec3 L;
  double phi;
  double k;
  bool intruder_at_corner;  // else at the centre, with hand-built pairs across faces and edges
  std::string name() const {
    std::ostringstream s;
    s << "L" << L[0] << "x" << L[1] << "x" << L[2] << "_phi" << std::lround(100 * phi) << "_k" << k
      << (intruder_at_corner ? "_corner" : "_faces");
    return s.str();
  }
};

struct Built {
  System sys;
  // Hand-built pairs (grain ids) and the axes whose periodic face each straddles.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  std::vector<std::array<bool, 3>> straddles;
};

// Pairs straddling each face (both orientations per axis), every edge direction (both
// diagonals) and the corner (body diagonal), all at distances in (R1, R2) = (1, 1.1), placed
// away from the intruder at the centre.
void constructed_pairs(const Vec3& L, std::vector<std::pair<Vec3, Vec3>>& out,
                       std::vector<std::array<bool, 3>>& axes) {
  for (int a = 0; a < 3; ++a) {
    const int b = (a + 1) % 3, c = (a + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      // first grain inside face `side` of axis a, partner just across it; separation (1.02,
      // 0.25) in (a, b): r = 1.050.
      const double lat = side == 0 ? 0.25 : 0.75;
      Vec3 p{}, q{};
      p[b] = lat * L[b];
      p[c] = lat * L[c];
      q = p;
      q[b] += 0.25;
      p[a] = side == 0 ? 0.3 : L[a] - 0.3;
      q[a] = side == 0 ? L[a] - 0.72 : 0.72;
      out.emplace_back(p, q);
      std::array<bool, 3> s{};
      s[a] = true;
      axes.push_back(s);
    }
    // Edge along a (straddling the faces of b and c): separation 0.74 in b and c, r = 1.0465.
    for (int diag = 0; diag < 2; ++diag) {
      Vec3 p{}, q{};
      p[a] = q[a] = 0.5 * L[a] + 1.5 * diag;
      p[b] = 0.37;
      q[b] = L[b] - 0.37;
      p[c] = diag == 0 ? 0.37 : L[c] - 0.37;
      q[c] = diag == 0 ? L[c] - 0.37 : 0.37;
      out.emplace_back(p, q);
      std::array<bool, 3> s{};
      s[b] = s[c] = true;
      axes.push_back(s);
    }
  }
  // The corner: body diagonal, r = 0.6 sqrt(3) = 1.039.
  out.emplace_back(Vec3{0.3, 0.3, 0.3}, Vec3{L[0] - 0.3, L[1] - 0.3, L[2] - 0.3});
  axes.push_back({true, true, true});
}

Built make_scene(const Scene& sc, std::uint32_t seed) {
  Built b;
  System& s = b.sys;
  s = imd::test::make_system(sc.L, 0.1, sc.k);
  imd::place_random(s, imd::test::grains_for(sc.phi, sc.L, sc.k), seed);

  // Rigid periodic shift: every distance is unchanged, the intruder goes where we want it.
  const Vec3 target = sc.intruder_at_corner ? Vec3{0.4, sc.L[1] - 0.5, 0.6}
                                            : Vec3{0.5 * sc.L[0], 0.5 * sc.L[1], 0.5 * sc.L[2]};
  Vec3 shift{};
  for (int a = 0; a < 3; ++a) shift[a] = target[a] - s.intruder.x[a];
  std::vector<Vec3> pos;
  for (std::size_t i = 0; i < s.grains.size(); ++i) {
    Vec3 x = grain_x(s, i);
    for (int a = 0; a < 3; ++a) {
      x[a] += shift[a];
      s.box.wrap(x[a], a);
    }
    pos.push_back(x);
  }
  s.intruder.x = target;

  std::vector<Vec3> extra;
  if (!sc.intruder_at_corner) {
    std::vector<std::pair<Vec3, Vec3>> cp;
    constructed_pairs(sc.L, cp, b.straddles);
    // Random grains too close to a hand-built one make room (same margin as the placement).
    for (const auto& [p, q] : cp) {
      extra.push_back(p);
      extra.push_back(q);
    }
    std::vector<Vec3> kept;
    for (const Vec3& x : pos) {
      bool clash = false;
      for (const Vec3& e : extra) clash = clash || norm(separation(s.box, x, e)) < 1.05;
      if (!clash) kept.push_back(x);
    }
    pos = std::move(kept);
  }
  const std::size_t n0 = pos.size();
  for (const Vec3& e : extra) pos.push_back(e);
  for (std::size_t k = 0; k < extra.size(); k += 2)
    b.pairs.emplace_back(static_cast<std::uint32_t>(n0 + k), static_cast<std::uint32_t>(n0 + k + 1));

  s.grains.resize(pos.size());  // ids = storage index
  s.intruder.id = static_cast<std::uint32_t>(pos.size());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> vel(-1.0, 1.0), spin(-2.0, 2.0), slow(-0.5, 0.5);
  for (std::size_t i = 0; i < pos.size(); ++i) {
    s.grains.x[i] = pos[i][0];
    s.grains.y[i] = pos[i][1];
    s.grains.z[i] = pos[i][2];
    s.grains.vx[i] = vel(rng);
    s.grains.vy[i] = vel(rng);
    s.grains.vz[i] = vel(rng);
    s.grains.wx[i] = spin(rng);
    s.grains.wy[i] = spin(rng);
    s.grains.wz[i] = spin(rng);
  }
  for (int a = 0; a < 3; ++a) {
    s.intruder.v[a] = slow(rng);
    s.intruder.w[a] = slow(rng);
  }
  s.external_force = kExternalForce;
  return b;
}

// Fills forces and torques with NaN: what compute_forces must overwrite cannot pass by luck.
void poison_forces(System& s, bool torques) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  imd::Grains& g = s.grains;
  for (imd::Array* a : {&g.fx, &g.fy, &g.fz}) std::fill(a->begin(), a->end(), nan);
  if (torques)
    for (imd::Array* a : {&g.tx, &g.ty, &g.tz}) std::fill(a->begin(), a->end(), nan);
  s.intruder.f = s.intruder.t = Vec3{nan, nan, nan};
}

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;  // (smaller id, larger id)

PairSet brute_pairs(const System& s, double range) {
  PairSet out;
  const imd::Grains& g = s.grains;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t j = i + 1; j < g.size(); ++j)
      if (norm2(separation(s.box, grain_x(s, i), grain_x(s, j))) < range * range)
        out.emplace(std::min(g.id[i], g.id[j]), std::max(g.id[i], g.id[j]));
  return out;
}

std::set<std::uint32_t> brute_intruder(const System& s, double range) {
  std::set<std::uint32_t> out;
  for (std::size_t j = 0; j < s.grains.size(); ++j)
    if (norm2(separation(s.box, s.intruder.x, grain_x(s, j))) < range * range)
      out.insert(s.grains.id[j]);
  return out;
}

// The half list as id pairs; fails the test on self pairs, j <= i, a pair listed twice, an entry
// whose owner is not its row, a plain row's pair whose raw separation is not the minimum image
// or a crossing row's whose is (NeighbourList: the force loop drops the image on plain rows).
PairSet listed_pairs(const System& s, const NeighbourList& nl) {
  PairSet out;
  const std::size_t n = s.grains.size();
  EXPECT_EQ(nl.offset.size(), n + 1);
  EXPECT_EQ(nl.cross_offset.size(), n + 1);
  EXPECT_EQ(nl.offset.front(), 0u);
  EXPECT_EQ(nl.cross_offset.front(), nl.offset.back());
  EXPECT_EQ(nl.cross_offset.back(), nl.list.size());
  std::size_t repeats = 0, wrong_order = 0, wrong_owner = 0, misfiled = 0, crossing = 0;
  for (std::size_t i = 0; i < n; ++i)
    nl.for_each_partner(i, [&](std::uint32_t j, std::uint32_t k) {
      if (j <= i) ++wrong_order;
      if (nl.owner[k] != i) ++wrong_owner;
      const Vec3 raw{s.grains.x[i] - s.grains.x[j], s.grains.y[i] - s.grains.y[j], s.grains.z[i] - s.grains.z[j]};
      const Vec3 image = separation(s.box, grain_x(s, i), grain_x(s, j));
      const bool is_crossing = raw != image;
      const bool filed_crossing = k >= nl.cross_offset.front();
      misfiled += is_crossing != filed_crossing;
      crossing += filed_crossing;
      const std::uint32_t a = s.grains.id[i], b = s.grains.id[j];
      if (!out.emplace(std::min(a, b), std::max(a, b)).second) ++repeats;
    });
  EXPECT_EQ(wrong_order, 0u) << "half list must hold j > i in storage order";
  EXPECT_EQ(wrong_owner, 0u) << "an entry's owner is not its row";
  EXPECT_EQ(repeats, 0u) << "a pair is listed more than once";
  EXPECT_EQ(misfiled, 0u) << "a pair is in the wrong row (plain or crossing)";
  EXPECT_GT(crossing, 0u) << "these boxes are small: some pairs must cross a face";
  EXPECT_EQ(out.size(), nl.pair_count());
  return out;
}

std::set<std::uint32_t> listed_intruder(const System& s, const NeighbourList& nl) {
  std::set<std::uint32_t> out;
  for (const std::uint32_t j : nl.intruder) out.insert(s.grains.id[j]);
  EXPECT_EQ(out.size(), nl.intruder.size()) << "a grain is in the intruder list twice";
  return out;
}

// Engine forces (after build and compute_forces on `s`) against the reference, by id.
void expect_forces_match(const System& s, const Reference& ref, const imd::ForceTally& tally,
                         bool friction) {
  const imd::Grains& g = s.grains;
  ASSERT_EQ(g.size(), ref.grain.size());
  std::size_t bad = 0;
  double worst = 0.0;       // largest error in units of its tolerance, for the message
  double loosest = 0.0;     // largest force tolerance
  double scale = 0.0;       // mean over grains of sum |F| of their terms: the force scale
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
    std::printf("force check: worst error %.3g of tolerance, loosest tolerance %.3g of scale\n",
                worst, loosest);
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

class NeighbourForces : public ::testing::TestWithParam<Scene> {};

// The heart of it: list-based forces equal the direct sum for every thread count and storage
// order, with and without friction.
TEST_P(NeighbourForces, MatchBruteForceSum) {
  const Scene sc = GetParam();
  Built b = make_scene(sc, 4242u + static_cast<std::uint32_t>(sc.phi * 100 + sc.k));
  ASSERT_GT(imd::min_core_gap(b.sys), 0.0) << "scene has a core overlap";

  // The scene must exercise what it claims: built pairs in contact across their faces, or the
  // intruder's contacts straddling all three axes.
  const System& s0 = b.sys;
  for (std::size_t p = 0; p < b.pairs.size(); ++p) {
    const auto [i, j] = b.pairs[p];
    const Vec3 xi = grain_x(s0, i), xj = grain_x(s0, j);
    const double r = norm(separation(s0.box, xi, xj));
    ASSERT_GT(r, s0.grain_law.core);
    ASSERT_LT(r, s0.grain_law.shell) << "built pair " << p << " not in contact";
    for (int a = 0; a < 3; ++a)
      ASSERT_EQ(std::abs(xi[a] - xj[a]) > 0.5 * s0.box.L[a], b.straddles[p][a])
          << "built pair " << p << " axis " << a;
  }
  if (sc.intruder_at_corner) {
    std::array<int, 3> across{};
    for (std::size_t j = 0; j < s0.grains.size(); ++j) {
      const Vec3 xj = grain_x(s0, j);
      if (norm(separation(s0.box, s0.intruder.x, xj)) >= s0.intruder_law.shell) continue;
      for (int a = 0; a < 3; ++a) across[a] += std::abs(s0.intruder.x[a] - xj[a]) > 0.5 * s0.box.L[a];
    }
    for (int a = 0; a < 3; ++a) ASSERT_GT(across[a], 0) << "no intruder contact across axis " << a;
  }

  for (const bool friction : {false, true}) {
    System base = b.sys;
    set_mu(base, friction ? 0.1 : 0.0);
    const Reference ref = brute_force(base);
    ASSERT_EQ(ref.overlaps, 0);
    // Placement at 1.05 gives ~0.5 contacts per grain at phi = 0.3, ~1.5 at 0.45.
    ASSERT_GT(ref.contacts, base.grains.size() / 4) << "scene is not dense";
    for (const int threads : {1, 2, 3})
      for (const int sort_every : {0, 1}) {
        SCOPED_TRACE(::testing::Message() << "friction " << friction << ", threads " << threads
                                          << ", sort_every " << sort_every);
        System s = base;
        poison_forces(s, friction);
        NeighbourList nl;
        nl.skin = kSkin;
        nl.sort_every = sort_every;
        nl.build(s, threads);
        std::size_t moved = 0;
        for (std::size_t i = 0; i < s.grains.size(); ++i) moved += s.grains.id[i] != i;
        if (sort_every == 1)
          ASSERT_GT(moved, s.grains.size() / 2) << "re-sort did not permute: id test is vacuous";
        else
          ASSERT_EQ(moved, 0u);
        if (threads > 1) {
          // Each thread's imports are exactly the pairs of other threads' rows with a partner in
          // its chunk, as (own partner, foreign row grain), by source thread then list order.
          ASSERT_EQ(nl.import_threads, threads);
          const std::size_t n = s.grains.size();
          std::size_t crossing = 0;
          for (int u = 0; u < threads; ++u) {
            const imd::Range c = imd::static_chunk(n, u, threads);
            std::vector<std::pair<std::uint32_t, std::uint32_t>> expect;
            for (std::size_t k = 0; k < nl.list.size(); ++k)
              if (nl.list[k] >= c.begin && nl.list[k] < c.end && nl.owner[k] < c.begin)
                expect.emplace_back(nl.list[k], nl.owner[k]);
            std::vector<std::pair<std::uint32_t, std::uint32_t>> got;
            for (std::size_t q = nl.import_offset[u]; q < nl.import_offset[u + 1]; ++q)
              got.emplace_back(nl.import_owner[q], nl.import_list[q]);
            EXPECT_EQ(got, expect) << "thread " << u;
            crossing += got.size();
          }
          ASSERT_GT(crossing, 0u) << "no pair crosses the threads' chunks: the imports are untested";
        }
        imd::ForceBuffers buf;
        const imd::ForceTally tally = imd::compute_forces(s, nl, buf, threads, imd::kernel_for(s));
        expect_forces_match(s, ref, tally, friction);
        EXPECT_NEAR(imd::potential_energy(s, nl, threads), ref.potential,
                    component_tolerance(static_cast<int>(ref.contacts), ref.potential,
                                        ref.sigma_potential));
      }
  }
}

// The full-list alternative (tests/support/full_list.hpp): every half pair in both rows; forces
// equal to the direct sum; the same force bits at one and two threads (nothing is reduced); the
// tally as the half list's.
TEST_P(NeighbourForces, FullListMatchesBruteForceAtAnyThreadCount) {
  const Scene sc = GetParam();
  Built b = make_scene(sc, 5151u + static_cast<std::uint32_t>(sc.phi * 100 + sc.k));
  for (const bool friction : {false, true}) {
    SCOPED_TRACE(friction ? "friction" : "no friction");
    System base = b.sys;
    set_mu(base, friction ? 0.1 : 0.0);
    const Reference ref = brute_force(base);
    ASSERT_EQ(ref.overlaps, 0);
    NeighbourList nl;
    nl.skin = kSkin;
    nl.build(base, 1);
    const imd::FullList full = imd::mirror(nl, base.grains.size());
    ASSERT_EQ(full.list.size(), 2 * nl.pair_count());
    std::set<std::pair<std::uint32_t, std::uint32_t>> half_pairs, full_pairs;
    for (std::size_t i = 0; i < base.grains.size(); ++i) {
      nl.for_each_partner(i, [&](std::uint32_t j, std::uint32_t) { half_pairs.emplace(static_cast<std::uint32_t>(i), j); });
      for (std::uint32_t k = full.offset[i]; k < full.offset[i + 1]; ++k) {
        EXPECT_EQ(full.owner[k], i);
        full_pairs.emplace(static_cast<std::uint32_t>(i), full.list[k]);
      }
    }
    for (const auto& [i, j] : half_pairs) {
      EXPECT_TRUE(full_pairs.count({i, j})) << i << "-" << j;
      EXPECT_TRUE(full_pairs.count({j, i})) << j << "-" << i;
    }
    EXPECT_EQ(full_pairs.size(), 2 * half_pairs.size());

    imd::ForceBuffers half_buf;
    System h = base;
    const imd::ForceTally half_tally = imd::compute_forces(h, nl, half_buf, 1, imd::kernel_for(h));
    System one = base, two = base;
    poison_forces(one, friction);
    poison_forces(two, friction);
    imd::ForceBuffers buf1, buf2;
    const imd::ForceTally t1 = imd::compute_forces_full(one, nl, full, buf1, 1, imd::kernel_for(one));
    const imd::ForceTally t2 = imd::compute_forces_full(two, nl, full, buf2, 2, imd::kernel_for(two));
    expect_forces_match(one, ref, t1, friction);
    EXPECT_EQ(t1.contacts, half_tally.contacts);
    EXPECT_NEAR(t1.dissipation, half_tally.dissipation, 1e-12 * (1.0 + std::abs(half_tally.dissipation)));
    EXPECT_EQ(one.grains.fx, two.grains.fx);
    EXPECT_EQ(one.grains.fy, two.grains.fy);
    EXPECT_EQ(one.grains.fz, two.grains.fz);
    if (friction) {
      EXPECT_EQ(one.grains.tx, two.grains.tx);
      EXPECT_EQ(buf1.ffx, buf2.ffx);
    }
    // The dissipation is a diagnostic summed per thread: equal to round-off only.
    EXPECT_NEAR(t1.dissipation, t2.dissipation, 1e-12 * (1.0 + std::abs(t1.dissipation)));
  }
}

// The half list holds exactly the pairs within R2 + skin, each once; the intruder list exactly
// the grains within its range + skin; the cells are sized by the grain range alone.
TEST_P(NeighbourForces, ListsHoldExactlyThePairsInRange) {
  const Scene sc = GetParam();
  Built b = make_scene(sc, 777u);
  for (const imd::CellOrder curve : {imd::CellOrder::Rows, imd::CellOrder::Morton})
  for (const int threads : {1, 2})
    for (const int sort_every : {0, 1}) {
      SCOPED_TRACE(::testing::Message() << "threads " << threads << ", sort_every " << sort_every
                                        << ", Morton " << (curve == imd::CellOrder::Morton));
      System s = b.sys;
      NeighbourList nl;
      nl.cells.curve = curve;
      nl.skin = kSkin;
      nl.sort_every = sort_every;
      nl.build(s, threads);
      const PairSet want = brute_pairs(s, s.grain_law.shell + kSkin);
      EXPECT_EQ(listed_pairs(s, nl), want);
      const std::set<std::uint32_t> want_in = brute_intruder(s, s.intruder_law.shell + kSkin);
      ASSERT_GT(want_in.size(), 10u);
      EXPECT_EQ(listed_intruder(s, nl), want_in);
      for (const auto& [i, j] : b.pairs) EXPECT_TRUE(want.count({i, j})) << i << "-" << j;
      // Cells from the grain-grain range 1.1 + skin, never from the intruder's (3.6 for k = 5,
      // which would give floor(8 / 3.6) = 2 cells instead of 5).
      for (int a = 0; a < 3; ++a)
        EXPECT_EQ(nl.cells.n[a], std::max(1, static_cast<int>(std::floor(sc.L[a] / (1.1 + kSkin)))))
            << "axis " << a;
    }
}

// Either numbering of the cells is a permutation whose stencils hold the 27 cells around each
// cell (fewer where the grid is under three wide), and whose upper runs hold exactly the stencil
// cells at or above it, each once.
// A list split for one thread count, used at another: the force loop runs it on one thread
// (the imports belong to the split), which gives exactly the one-thread forces.
TEST(NeighbourForcesThreads, AListSplitForOtherThreadsRunsOnOne) {
  System base = imd::test::random_fluid(0.30, {16.0, 12.0, 12.0}, 0.1, 21, 3.0, 1.0);
  NeighbourList nl;
  nl.skin = kSkin;
  nl.build(base, 2);
  ASSERT_EQ(nl.import_threads, 2);
  System one = base, other = base;
  imd::ForceBuffers b1, b3;
  const imd::ForceTally t1 = imd::compute_forces(one, nl, b1, 1, imd::kernel_for(one));
  const imd::ForceTally t3 = imd::compute_forces(other, nl, b3, 3, imd::kernel_for(other));
  EXPECT_EQ(one.grains.fx, other.grains.fx);
  EXPECT_EQ(one.grains.ty, other.grains.ty);
  EXPECT_EQ(one.intruder.f, other.intruder.f);
  EXPECT_EQ(t1.contacts, t3.contacts);
  EXPECT_GT(t1.contacts, 0u);
}

// Core overlaps in the force loop: they are reported (the closest pair, its distance), add no
// force, torque, dissipation or contact, and do not feed the step guard's rates. Three pairs in
// a small box, one across a face: A-B overlapping (0.93), A-C in contact (1.05), D-E
// overlapping deeper (0.9) across the x face, friction and spins on.
TEST(ForceLoop, CoreOverlapsAreReportedAndAddNothing) {
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(::testing::Message() << threads << " thread(s)");
    System s = imd::test::make_system({9.0, 9.0, 9.0}, 0.2);
    s.grains.resize(5);
    const Vec3 at[5] = {{4.0, 4.0, 4.0}, {4.93, 4.0, 4.0}, {4.0, 5.05, 4.0}, {0.3, 7.0, 7.0}, {8.4, 7.0, 7.0}};
    for (std::size_t i = 0; i < 5; ++i) {
      s.grains.x[i] = at[i][0], s.grains.y[i] = at[i][1], s.grains.z[i] = at[i][2];
      s.grains.vx[i] = 0.1 * i, s.grains.vy[i] = -0.2, s.grains.vz[i] = 0.3;
      s.grains.wx[i] = 0.5, s.grains.wy[i] = 0.1 * i, s.grains.wz[i] = -0.4;
      s.grains.id[i] = static_cast<std::uint32_t>(i);
    }
    NeighbourList nl;
    nl.skin = kSkin;
    nl.sort_every = 0;  // keep the storage order: A..E are 0..4
    nl.build(s, threads);
    imd::ForceBuffers buf;
    const imd::ForceTally tally = imd::compute_forces(s, nl, buf, threads, imd::kernel_for(s, true));
    ASSERT_TRUE(tally.overlap.found);
    EXPECT_EQ(std::min(tally.overlap.i, tally.overlap.j), 3u);  // the deeper pair, D-E
    EXPECT_EQ(std::max(tally.overlap.i, tally.overlap.j), 4u);
    EXPECT_NEAR(tally.overlap.r, 0.9, 1e-12);
    EXPECT_EQ(tally.contacts, 1u);
    // A-C alone, from the contact law.
    const imd::PairContribution p = imd::pair_contribution<true, true>(
        s.grain_law, 0.0, -1.05, 0.0, 1.05 * 1.05, s.grains.vx[0] - s.grains.vx[2], 0.0, 0.0,
        s.grains.wx[0] + s.grains.wx[2], s.grains.wy[0] + s.grains.wy[2], s.grains.wz[0] + s.grains.wz[2]);
    EXPECT_NEAR(s.grains.fy[0], p.fy, 1e-12 * std::abs(p.fy));
    EXPECT_NEAR(s.grains.fy[2], -p.fy, 1e-12 * std::abs(p.fy));
    EXPECT_NEAR(tally.dissipation, -p.power, 1e-12 * std::abs(p.power));
    EXPECT_NEAR(tally.closing, p.closing, 1e-12 * std::abs(p.closing) + 1e-300);
    EXPECT_NEAR(tally.omega2, p.stiffness / (0.5 * s.grains.mass), 1e-12 * p.stiffness);
    for (const std::size_t i : {1u, 3u, 4u}) {
      EXPECT_EQ(s.grains.fx[i], 0.0) << "grain " << i;
      EXPECT_EQ(s.grains.fy[i], 0.0) << "grain " << i;
      EXPECT_EQ(s.grains.fz[i], 0.0) << "grain " << i;
      EXPECT_EQ(s.grains.tx[i], 0.0) << "grain " << i;
      EXPECT_EQ(s.grains.tz[i], 0.0) << "grain " << i;
    }
  }
}

// Grains stand up to half the skin outside the box between list builds (drift() does not wrap):
// their cells are the periodic ones, so the observables that bin them find their neighbours.
TEST(CellGrid, PositionsJustOutsideTheBoxFallInThePeriodicCell) {
  Box box;
  box.L = {10.0, 7.0, 9.0};
  imd::CellGrid cg;
  cg.resize(box, 1.4);
  for (int a = 0; a < 3; ++a) {
    const int n = cg.n[a];
    ASSERT_GE(n, 3);
    EXPECT_EQ(cg.coordinate(-0.1, a), n - 1) << "axis " << a;
    EXPECT_EQ(cg.coordinate(box.L[a] + 0.1, a), 0) << "axis " << a;
    EXPECT_EQ(cg.coordinate(std::nextafter(box.L[a], 0.0), a), n - 1) << "axis " << a;
    EXPECT_EQ(cg.coordinate(0.0, a), 0) << "axis " << a;
    EXPECT_EQ(cg.coordinate(0.5 * box.L[a], a), static_cast<int>(0.5 * n)) << "axis " << a;
  }
}

TEST(CellGrid, NumberingsGiveTheSameStencils) {
  for (const std::array<double, 3> L : {std::array<double, 3>{22.4, 9.8, 12.6}, std::array<double, 3>{9.0, 4.2, 4.2},
                                        std::array<double, 3>{9.0, 2.8, 1.5}}) {  // 3, 2 and 1 cells across
    imd::Box box;
    box.L = L;
    std::map<std::array<int, 3>, std::set<std::array<int, 3>>> stencil_of[2];
    for (const imd::CellOrder curve : {imd::CellOrder::Rows, imd::CellOrder::Morton}) {
      const int o = curve == imd::CellOrder::Morton;
      imd::CellGrid cg(curve);
      cg.resize(box, 1.4);
      const int count = cg.count();
      std::vector<std::array<int, 3>> at(count, {-1, -1, -1});
      for (int z = 0; z < cg.n[2]; ++z)
        for (int y = 0; y < cg.n[1]; ++y)
          for (int x = 0; x < cg.n[0]; ++x) {
            const int c = cg.index(x, y, z);
            ASSERT_GE(c, 0);
            ASSERT_LT(c, count);
            EXPECT_EQ(at[c][0], -1) << "cell number " << c << " given twice";
            at[c] = {x, y, z};
          }
      for (int c = 0; c < count; ++c) {
        std::set<std::array<int, 3>> cells;
        std::set<std::uint32_t> listed, above;
        for (std::uint32_t s = cg.stencil_start[c]; s < cg.stencil_start[c + 1]; ++s) {
          cells.insert(at[cg.stencil[s]]);
          EXPECT_TRUE(listed.insert(cg.stencil[s]).second) << "a cell twice in a stencil";
          if (cg.stencil[s] >= static_cast<std::uint32_t>(c)) above.insert(cg.stencil[s]);
        }
        std::set<std::array<int, 3>> want;
        for (int dz = -1; dz <= 1; ++dz)
          for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
              const std::array<int, 3> d{dx, dy, dz};
              std::array<int, 3> q{};
              for (int a = 0; a < 3; ++a) q[a] = ((at[c][a] + d[a]) % cg.n[a] + cg.n[a]) % cg.n[a];
              want.insert(q);
            }
        EXPECT_EQ(cells, want) << "cell " << c;
        std::multiset<std::uint32_t> runs;
        for (std::uint32_t u = cg.upper_start[c]; u < cg.upper_start[c + 1]; ++u)
          for (std::uint32_t k = cg.upper[2 * u]; k < cg.upper[2 * u + 1]; ++k) {
            runs.insert(k);
            // Every cell of a run is across the same faces from c (the build takes the run's
            // image instead of each pair's minimum image).
            int code = 0;
            for (int a = 0; a < 3; ++a) {
              const int here = at[c][a], there = at[k][a], m = cg.n[a];
              const int axis = m <= 2 ? 3 : (here == m - 1 && there == 0 ? 1 : (here == 0 && there == m - 1 ? 2 : 0));
              code |= axis << (2 * a);
            }
            EXPECT_EQ(cg.upper_image[u], code) << "cell " << c << ", run cell " << k;
          }
        EXPECT_EQ(runs, std::multiset<std::uint32_t>(above.begin(), above.end())) << "cell " << c;
        stencil_of[o][at[c]] = cells;
      }
    }
    EXPECT_EQ(stencil_of[0], stencil_of[1]);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, NeighbourForces,
    ::testing::Values(Scene{{8, 8, 8}, 0.30, 3, false}, Scene{{8, 8, 8}, 0.45, 5, false},
                      Scene{{8, 8, 8}, 0.30, 5, true}, Scene{{8, 8, 8}, 0.45, 3, true},
                      Scene{{12, 7, 9}, 0.30, 5, false}, Scene{{12, 7, 9}, 0.45, 3, false},
                      Scene{{12, 7, 9}, 0.45, 5, true}, Scene{{12, 7, 9}, 0.30, 3, true},
                      // Three cells across y and z, where the half stencil's merged index
                      // runs wrap around (too narrow for the hand-built face pairs).
                      Scene{{9, 5, 5}, 0.30, 3, true}, Scene{{9, 5, 5}, 0.45, 3, true},
                      Scene{{16, 12, 12}, 0.30, 3, false}),
    [](const ::testing::TestParamInfo<Scene>& info) { return info.param.name(); });

// ---------------------------------------------------------------------------------------------
// The rebuild criterion.

Vec3 random_direction(std::mt19937_64& rng) {
  std::normal_distribution<double> n01;
  Vec3 d{n01(rng), n01(rng), n01(rng)};
  const double m = norm(d);
  return {d[0] / m, d[1] / m, d[2] / m};
}

// As drift() moves a grain: not wrapped (the next build wraps it), so a stale list's plain rows
// still hold the minimum-image pairs.
void displace_grain(System& s, std::size_t i, const Vec3& d) {
  s.grains.x[i] += d[0];
  s.grains.y[i] += d[1];
  s.grains.z[i] += d[2];
}

void displace_intruder(System& s, const Vec3& d) {
  for (int a = 0; a < 3; ++a) {
    s.intruder.x[a] += d[a];
    s.box.wrap(s.intruder.x[a], a);
  }
}

class RebuildCriterion : public ::testing::TestWithParam<int> {};  // thread count

// Moves keep every core gap above this, as a fluid at T ~ 1 does (head-on at relative speed 2
// turns at g ~ 0.06): a pair squeezed to g -> 0 would make its force ill-conditioned (dF/dr ~
// 1/g^4) and the round-off bound too wide to be a test.
constexpr double kClearance = 0.03;

// Everything moves as far as the criterion allows (every grain just under skin/2, the intruder
// just under skin - skin/2): no rebuild is asked for, and the old lists still hold every pair
// now in range, so forces from them are still exact.
TEST_P(RebuildCriterion, SmallMovesKeepListsComplete) {
  const int threads = GetParam();
  for (const Scene& sc : {Scene{{8, 8, 8}, 0.30, 5, true}, Scene{{12, 7, 9}, 0.30, 3, false},
                          Scene{{8, 8, 8}, 0.45, 5, false}}) {
    SCOPED_TRACE(sc.name());
    Built b = make_scene(sc, 99u);
    System s = b.sys;
    NeighbourList nl;
    nl.skin = kSkin;
    nl.build(s, threads);
    EXPECT_FALSE(nl.needs_rebuild(s, threads));
    std::mt19937_64 rng(5);
    // The intruder first, as far as it can go (up to skin - skin/2, so that with the grains'
    // skin/2 the criterion is at its edge) without touching a core.
    double intruder_move = 0.0;
    for (const double m : {0.499 * kSkin, 0.35 * kSkin, 0.25 * kSkin, 0.15 * kSkin})
      for (int attempt = 0; attempt < 50 && intruder_move == 0.0; ++attempt) {
        const Vec3 d = random_direction(rng);
        System trial = s;
        displace_intruder(trial, {m * d[0], m * d[1], m * d[2]});
        if (imd::min_core_gap(trial) > kClearance) {
          s = trial;
          intruder_move = m;
        }
      }
    ASSERT_GT(intruder_move, 0.0);
    if (std::getenv("IMD_TEST_VERBOSE")) std::printf("intruder moved %.3f skin\n", intruder_move / kSkin);
    // Every grain moves by just under skin/2 in a random direction that keeps it off every core
    // (an overlapping pair is skipped by the force loop, so it would test nothing).
    std::size_t moved = 0;
    for (std::size_t i = 0; i < s.grains.size(); ++i)
      for (int attempt = 0; attempt < 20; ++attempt) {
        const Vec3 d = random_direction(rng);
        const double m = 0.999 * 0.5 * kSkin;
        Vec3 x = grain_x(s, i);
        for (int a = 0; a < 3; ++a) x[a] += m * d[a];
        bool clear = norm(separation(s.box, x, s.intruder.x)) > s.intruder_law.core + kClearance;
        for (std::size_t j = 0; j < s.grains.size() && clear; ++j)
          clear = j == i || norm(separation(s.box, x, grain_x(s, j))) > s.grain_law.core + kClearance;
        if (!clear) continue;
        displace_grain(s, i, {m * d[0], m * d[1], m * d[2]});
        ++moved;
        break;
      }
    if (std::getenv("IMD_TEST_VERBOSE")) std::printf("grains moved %zu of %zu\n", moved, s.grains.size());
    // Measured: ~95% at phi = 0.3 and ~60% at 0.45 (cages); the test needs many, not all.
    ASSERT_GT(moved, s.grains.size() / 2);
    EXPECT_FALSE(nl.needs_rebuild(s, threads));
    std::size_t outside = 0;  // grains the moves took out of the box: the raw separations' case
    for (std::size_t i = 0; i < s.grains.size(); ++i)
      for (int a = 0; a < 3; ++a) {
        const double xa = a == 0 ? s.grains.x[i] : (a == 1 ? s.grains.y[i] : s.grains.z[i]);
        outside += xa < 0.0 || xa >= s.box.L[a];
      }
    EXPECT_GT(outside, 0u);

    // Pairs in contact now (not merely in the list's range) must all be listed.
    const PairSet listed = listed_pairs(s, nl);
    const PairSet contact = brute_pairs(s, s.grain_law.shell);
    std::size_t missing = 0;
    for (const auto& p : contact) missing += listed.count(p) == 0;
    EXPECT_EQ(missing, 0u);
    const std::set<std::uint32_t> in_list = listed_intruder(s, nl);
    std::size_t missing_in = 0;
    for (const std::uint32_t j : brute_intruder(s, s.intruder_law.shell)) missing_in += in_list.count(j) == 0;
    EXPECT_EQ(missing_in, 0u);

    for (const bool friction : {false, true}) {
      System sf = s;
      set_mu(sf, friction ? 0.1 : 0.0);
      const Reference ref = brute_force(sf);
      ASSERT_EQ(ref.overlaps, 0);
      imd::ForceBuffers buf;
      const imd::ForceTally tally = imd::compute_forces(sf, nl, buf, threads, imd::kernel_for(sf));
      SCOPED_TRACE(friction ? "stale list, friction" : "stale list, no friction");
      expect_forces_match(sf, ref, tally, friction);
    }
  }
}

TEST_P(RebuildCriterion, LargeMovesAskForRebuild) {
  const int threads = GetParam();
  Built b = make_scene(Scene{{8, 8, 8}, 0.30, 3, false}, 11u);
  NeighbourList nl;
  nl.skin = kSkin;
  nl.build(b.sys, threads);
  const std::size_t n = b.sys.grains.size();
  std::mt19937_64 rng(8);
  // One grain anywhere in storage (last, first, middle: each thread's chunk) just over skin/2.
  for (const std::size_t i : {n - 1, std::size_t{0}, n / 2}) {
    System s = b.sys;
    const Vec3 u = random_direction(rng);
    const double m = 1.01 * 0.5 * kSkin;
    displace_grain(s, i, {m * u[0], m * u[1], m * u[2]});
    EXPECT_TRUE(nl.needs_rebuild(s, threads)) << "grain " << i;
  }
  // Across a periodic face: a wrapped move is a small move, not a box length.
  {
    System s = b.sys;
    s.grains.x[0] = 0.01;
    NeighbourList nl2;
    nl2.skin = kSkin;
    nl2.sort_every = 0;
    nl2.build(s, threads);
    displace_grain(s, 0, {-0.02, 0.0, 0.0});  // to L - 0.01
    EXPECT_FALSE(nl2.needs_rebuild(s, threads));
    displace_grain(s, 0, {-0.16, 0.0, 0.0});  // 0.18 > skin/2 from the build position
    EXPECT_TRUE(nl2.needs_rebuild(s, threads));
  }
  // The intruder alone: allowed up to the whole skin (its partners have not moved).
  {
    System s = b.sys;
    const Vec3 u = random_direction(rng);
    displace_intruder(s, {0.99 * kSkin * u[0], 0.99 * kSkin * u[1], 0.99 * kSkin * u[2]});
    EXPECT_FALSE(nl.needs_rebuild(s, threads));
    const std::set<std::uint32_t> in_list = listed_intruder(s, nl);
    for (const std::uint32_t j : brute_intruder(s, s.intruder_law.shell))
      EXPECT_TRUE(in_list.count(j)) << "grain " << j << " lost by a 0.99 skin intruder move";
    displace_intruder(s, {0.02 * kSkin * u[0], 0.02 * kSkin * u[1], 0.02 * kSkin * u[2]});
    EXPECT_TRUE(nl.needs_rebuild(s, threads));
  }
  // Intruder and a grain together: their sum counts.
  {
    System s = b.sys;
    displace_grain(s, 3, {0.4 * kSkin, 0.0, 0.0});
    displace_intruder(s, {0.0, 0.61 * kSkin, 0.0});
    EXPECT_TRUE(nl.needs_rebuild(s, threads));
  }
}

TEST_P(RebuildCriterion, NonFinitePositionThrows) {
  const int threads = GetParam();
  Built b = make_scene(Scene{{8, 8, 8}, 0.30, 3, false}, 12u);
  NeighbourList nl;
  nl.skin = kSkin;
  nl.build(b.sys, threads);
  const std::size_t n = b.sys.grains.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const std::size_t i : {std::size_t{0}, n / 2, n - 1}) {
    System s = b.sys;
    s.grains.x[i] = nan;
    EXPECT_THROW(nl.needs_rebuild(s, threads), imd::SimulationError) << "NaN x, grain " << i;
    s = b.sys;
    s.grains.z[i] = inf;
    EXPECT_THROW(nl.needs_rebuild(s, threads), imd::SimulationError) << "inf z, grain " << i;
  }
  // A NaN among grains that moved too far must still be reported, not masked by the rebuild.
  {
    System s = b.sys;
    displace_grain(s, 0, {0.9 * kSkin, 0.0, 0.0});
    s.grains.y[n - 1] = nan;
    EXPECT_THROW(nl.needs_rebuild(s, threads), imd::SimulationError);
  }
  {
    System s = b.sys;
    s.intruder.x[1] = nan;
    EXPECT_THROW(nl.needs_rebuild(s, threads), imd::SimulationError) << "NaN intruder";
    displace_grain(s, 0, {0.9 * kSkin, 0.0, 0.0});
    EXPECT_THROW(nl.needs_rebuild(s, threads), imd::SimulationError)
        << "NaN intruder hidden behind a grain that asks for a rebuild";
  }
}

INSTANTIATE_TEST_SUITE_P(Threads, RebuildCriterion, ::testing::Values(1, 2),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return "threads" + std::to_string(info.param);
                         });

}  // namespace
