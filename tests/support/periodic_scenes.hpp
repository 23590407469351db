#pragma once
// Test scenes for the neighbour lists and the force loop: dense random scenes with the intruder,
// with pairs built to straddle every periodic face, edge and the corner, and the lists' pairs
// as sets of ids against the brute-force ones (pair_reference.hpp has the forces).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "intrudermd/neighbour/neighbour_list.hpp"
#include "intrudermd/protocol/preparation.hpp"
#include "intrudermd/base/system.hpp"
#include "support.hpp"

namespace imd::test {

inline constexpr double kEps = std::numeric_limits<double>::epsilon();
inline constexpr double kSkin = 0.3;
inline constexpr double kExternalForce = 0.7;  // nonzero, so a lost external force shows

inline Vec3 separation(const Box& box, const Vec3& a, const Vec3& b) {
  return {box.min_image(a[0] - b[0], 0), box.min_image(a[1] - b[1], 1), box.min_image(a[2] - b[2], 2)};
}
inline double norm2(const Vec3& d) { return d[0] * d[0] + d[1] * d[1] + d[2] * d[2]; }
inline double norm(const Vec3& d) { return std::sqrt(norm2(d)); }

inline Vec3 grain_x(const System& s, std::size_t i) { return {s.grains.x[i], s.grains.y[i], s.grains.z[i]}; }
inline Vec3 grain_v(const System& s, std::size_t i) {
  return {s.grains.vx[i], s.grains.vy[i], s.grains.vz[i]};
}
inline Vec3 grain_w(const System& s, std::size_t i) {
  return {s.grains.wx[i], s.grains.wy[i], s.grains.wz[i]};
}

inline void set_mu(System& s, double mu) {
  s.grain_law.mu = mu;
  s.intruder_law.mu = mu;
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
inline void constructed_pairs(const Vec3& L, std::vector<std::pair<Vec3, Vec3>>& out,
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

inline Built make_scene(const Scene& sc, std::uint32_t seed) {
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

// The scenes every list and force test runs on: dense random fluids with an intruder, at the
// centre with hand-built pairs across every face, edge and the corner, or at a corner.
inline std::vector<Scene> test_scenes() {
  return {
      Scene{{8, 8, 8}, 0.30, 3, false}, Scene{{8, 8, 8}, 0.45, 5, false}, Scene{{8, 8, 8}, 0.30, 5, true},
      Scene{{8, 8, 8}, 0.45, 3, true}, Scene{{12, 7, 9}, 0.30, 5, false}, Scene{{12, 7, 9}, 0.45, 3, false},
      Scene{{12, 7, 9}, 0.45, 5, true}, Scene{{12, 7, 9}, 0.30, 3, true},
      // Three cells across y and z, where the half stencil's merged index
      // runs wrap around (too narrow for the hand-built face pairs).
      Scene{{9, 5, 5}, 0.30, 3, true}, Scene{{9, 5, 5}, 0.45, 3, true}, Scene{{16, 12, 12}, 0.30, 3, false}};
}

inline std::string scene_name(const ::testing::TestParamInfo<Scene>& info) { return info.param.name(); }

// The fixture of the tests over test_scenes(); each test file instantiates it as
// INSTANTIATE_TEST_SUITE_P(Scenes, NeighbourForces, ::testing::ValuesIn(test_scenes()), scene_name).
class NeighbourForces : public ::testing::TestWithParam<Scene> {};

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;  // (smaller id, larger id)

inline PairSet brute_pairs(const System& s, double range) {
  PairSet out;
  const imd::Grains& g = s.grains;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (std::size_t j = i + 1; j < g.size(); ++j)
      if (norm2(separation(s.box, grain_x(s, i), grain_x(s, j))) < range * range)
        out.emplace(std::min(g.id[i], g.id[j]), std::max(g.id[i], g.id[j]));
  return out;
}

inline std::set<std::uint32_t> brute_intruder(const System& s, double range) {
  std::set<std::uint32_t> out;
  for (std::size_t j = 0; j < s.grains.size(); ++j)
    if (norm2(separation(s.box, s.intruder.x, grain_x(s, j))) < range * range) out.insert(s.grains.id[j]);
  return out;
}

// The half list as id pairs; fails the test on self pairs, j <= i, a pair listed twice, an entry
// whose owner is not its row, a plain row's pair whose raw separation is not the minimum image
// or a crossing row's whose is (NeighbourList: the force loop drops the image on plain rows).
inline PairSet listed_pairs(const System& s, const NeighbourList& nl) {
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
      const Vec3 raw{s.grains.x[i] - s.grains.x[j], s.grains.y[i] - s.grains.y[j],
                     s.grains.z[i] - s.grains.z[j]};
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

inline std::set<std::uint32_t> listed_intruder(const System& s, const NeighbourList& nl) {
  std::set<std::uint32_t> out;
  for (const std::uint32_t j : nl.intruder) out.insert(s.grains.id[j]);
  EXPECT_EQ(out.size(), nl.intruder.size()) << "a grain is in the intruder list twice";
  return out;
}

}  // namespace imd::test
