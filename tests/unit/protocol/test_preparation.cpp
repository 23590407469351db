// The preparation protocol (preparation.hpp): random overlap-free placement that is not a
// lattice, the equal-speed start with zero momentum, and Maxwellian spins.
//
// Statistical assertions use fixed seeds (deterministic); each threshold is set so that a correct
// implementation would fail that one assertion with probability kAlpha = 1e-6 for an arbitrary
// seed (about 35 such assertions here: family-wise rate ~4e-5).
#include <gsl/gsl_cdf.h>
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/observables/observables.hpp"
#include "intrudermd/protocol/preparation.hpp"
#include "intrudermd/observables/structure.hpp"
#include "support.hpp"

namespace {

using imd::System;
using imd::Vec3;

constexpr double kAlpha = 1e-6;
const double kZ = gsl_cdf_ugaussian_Qinv(0.5 * kAlpha);  // two-sided normal quantile
constexpr double kUnit = 0.5 * std::numeric_limits<double>::epsilon();

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

using imd::test::random_permutation;

double min_image_distance(const imd::Box& box, const Vec3& a, const Vec3& b) {
  const double dx = box.min_image(a[0] - b[0], 0), dy = box.min_image(a[1] - b[1], 1),
               dz = box.min_image(a[2] - b[2], 2);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

std::vector<Vec3> grain_positions(const System& s) {
  std::vector<Vec3> p(s.grains.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    p[s.grains.id[i]] = {s.grains.x[i], s.grains.y[i], s.grains.z[i]};
  return p;
}

// ---------------------------------------------------------------------------------------------
// Steinhardt bond-orientational order (imd::bond_order) of bare positions: global Q6 (0.5745 fcc,
// 0.511 bcc, 0.354 sc; N_b independent bond directions give Q6^2 N_b ~ chi^2_13 / 13) and the ten
// Wolde solid-like fraction, which sees crystallites a global Q6 averages away.
imd::BondOrder bond_order(const std::vector<Vec3>& p, const imd::Box& box, double rc) {
  System s;
  s.box = box;
  s.grains.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    s.grains.x[i] = p[i][0], s.grains.y[i] = p[i][1], s.grains.z[i] = p[i][2];
  return imd::bond_order(s, rc);
}

// The bond-order measure itself, on known structures: an fcc crystal, the same crystal shaken
// by 5% of its bond length, and an ideal gas.
TEST(BondOrder, KnownValuesForCrystalAndGas) {
  const int cells = 6;
  const double a = 1.1 * std::numbers::sqrt2;  // nearest-neighbour distance 1.1 < rc = 1.3 < a
  imd::Box box;
  box.L = {cells * a, cells * a, cells * a};
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::vector<Vec3> fcc;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k)
        for (const auto& b : basis) fcc.push_back({(i + b[0]) * a, (j + b[1]) * a, (k + b[2]) * a});
  const imd::BondOrder perfect = bond_order(fcc, box, 1.3);
  // 12 neighbours; Q6(fcc) = 0.57452 (Steinhardt, Nelson & Ronchetti 1983).
  EXPECT_NEAR(perfect.neighbours, 12.0, 1e-12);
  EXPECT_NEAR(perfect.q6, 0.57452, 5e-5);
  EXPECT_EQ(perfect.solid_fraction, 1.0);

  std::uint64_t state = 99;
  auto uniform = [&]() {  // splitmix64 to (0, 1)
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return (static_cast<double>((z ^ (z >> 31)) >> 11) + 0.5) * 0x1.0p-53;
  };
  std::vector<Vec3> shaken = fcc;
  for (auto& r : shaken)
    for (int c = 0; c < 3; ++c) r[c] += 0.055 * (2.0 * uniform() - 1.0);
  const imd::BondOrder warm = bond_order(shaken, box, 1.3);
  EXPECT_GT(warm.q6, 0.45);
  EXPECT_GT(warm.solid_fraction, 0.95);

  std::vector<Vec3> gas(fcc.size());
  for (auto& r : gas)
    for (int c = 0; c < 3; ++c) r[c] = uniform() * box.L[c];
  const imd::BondOrder ideal = bond_order(gas, box, 1.3);
  // Independent bond directions: Q6^2 N_b ~ chi^2_13 / 13, exceeded with probability kAlpha at
  // this value (the ideal gas really has independent bonds, up to shared ends).
  const double q6_max = std::sqrt(gsl_cdf_chisq_Qinv(kAlpha, 13) / 13.0 / static_cast<double>(ideal.bonds));
  EXPECT_LT(ideal.q6, q6_max);
  EXPECT_LT(ideal.solid_fraction, 0.01);
}

// ---------------------------------------------------------------------------------------------
// place_random

struct Scene {
  double phi, k;
};

// The densest is the paper's N at "0.45", which really gives phi = 0.465 (docs/model.md), in a reduced
// 20 x 10 x 10 box to keep the run short.
const imd::Vec3 kBox{20.0, 10.0, 10.0};

// The placement is independent of the thread count (checked bit for bit below), so most tests
// place with one thread: on a shared, oversubscribed machine each of its thousands of sweeps
// otherwise waits for the second thread to be scheduled (10x slower measured).
// The placement's own contract allows it to step the distance down where the one asked for is
// out of reach; at the densities tested here (effective phi f^3 <= 0.54, far from random close
// packing 0.64) it must reach the one asked for.
System placed(const Scene& sc, std::uint32_t seed, double min_distance = 1.05, double* seconds = nullptr,
              int threads = 1) {
  System s = imd::test::make_system(kBox, 0.1, sc.k);
  const std::size_t n = imd::test::grains_for(sc.phi, kBox, sc.k);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  const auto t0 = std::chrono::steady_clock::now();
  const double factor = imd::place_random(s, n, seed, min_distance);
  if (seconds) *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  omp_set_num_threads(saved);
  EXPECT_EQ(factor, min_distance) << "phi " << sc.phi;
  return s;
}

// The contract (preparation.hpp/.cpp): the relaxation stops once every overlap of the target
// distance d = f R1 is below 0.1 (d - R1), so every grain pair ends farther apart than
// R1 + 0.9 (f - 1) R1, and every grain farther from the intruder than f R1_I - 0.1 (f - 1) R1.
void expect_placement_contract(const System& s, double phi, double min_distance) {
  const imd::Box& box = s.box;
  const imd::Grains& g = s.grains;
  const std::size_t n = g.size();
  ASSERT_GT(n, 0u);
  // grains_for rounds N to an integer: phi is exact to half a grain volume.
  EXPECT_NEAR(s.core_volume_fraction(), phi, 0.5 * std::numbers::pi / 6.0 / box.volume());
  // The ids are the permanent 0..N-1, the intruder's N.
  std::vector<bool> seen(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_LT(g.id[i], n);
    EXPECT_FALSE(seen[g.id[i]]);
    seen[g.id[i]] = true;
  }
  if (s.intruder.present) { EXPECT_EQ(s.intruder.id, n); }

  std::size_t outside = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r[3] = {g.x[i], g.y[i], g.z[i]};
    for (int a = 0; a < 3; ++a) outside += !(r[a] >= 0.0 && r[a] < box.L[a]);
  }
  if (s.intruder.present)
    for (int a = 0; a < 3; ++a) outside += !(s.intruder.x[a] >= 0.0 && s.intruder.x[a] < box.L[a]);
  EXPECT_EQ(outside, 0u);

  EXPECT_GT(imd::min_core_gap(s), 0.0);

  const double core = s.grain_law.core;
  const double slack = 0.1 * (min_distance - 1.0) * core;
  double rmin = std::numeric_limits<double>::infinity(), rmin_intruder = rmin;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 pi{g.x[i], g.y[i], g.z[i]};
    for (std::size_t j = i + 1; j < n; ++j)
      rmin = std::min(rmin, min_image_distance(box, pi, {g.x[j], g.y[j], g.z[j]}));
    if (s.intruder.present)
      rmin_intruder = std::min(rmin_intruder, min_image_distance(box, pi, s.intruder.x));
  }
  // The stopping test compares d - r with the slack in double: a few u of d at most.
  const double fuzz = 8 * kUnit * min_distance * s.intruder_law.core;
  EXPECT_GT(rmin, min_distance * core - slack - fuzz);
  if (s.intruder.present) { EXPECT_GT(rmin_intruder, min_distance * s.intruder_law.core - slack - fuzz); }
  std::printf(
      "    N = %zu, phi = %.4f: closest pair %.5f (bound %.5f), closest to intruder %.5f (bound %.5f)\n", n,
      s.core_volume_fraction(), rmin, min_distance * core - slack, rmin_intruder,
      s.intruder.present ? min_distance * s.intruder_law.core - slack : 0.0);
}

TEST(PlaceRandom, NoOverlapInsideTheBoxAtAllDensities) {
  for (const Scene sc : {Scene{0.10, 3}, Scene{0.30, 3}, Scene{0.45, 3}, Scene{0.465, 3}, Scene{0.10, 5},
                         Scene{0.30, 5}, Scene{0.45, 5}, Scene{0.465, 5}}) {
    SCOPED_TRACE(testing::Message() << "phi " << sc.phi << ", k " << sc.k);
    double t = 0;
    const System s = placed(sc, 11, 1.05, &t);
    std::printf("  phi %.3f k %g: placed in %.3f s (1 thread)\n", sc.phi, sc.k, t);
    expect_placement_contract(s, sc.phi, 1.05);
  }
}

TEST(PlaceRandom, HonoursTheRequestedDistance) {
  // A smaller and a larger target than the default: the bound moves with it.
  for (const double md : {1.02, 1.10}) {
    SCOPED_TRACE(testing::Message() << "min_distance " << md);
    expect_placement_contract(placed({0.30, 3}, 5, md), 0.30, md);
  }
}

TEST(PlaceRandom, DeterministicForASeedAndTheThreadCount) {
  const Scene sc{0.30, 3};
  double t2 = 0;
  const std::vector<Vec3> a = grain_positions(placed(sc, 21, 1.05, &t2, 2));
  std::printf("  phi %.3f k %g: placed in %.3f s (2 threads)\n", sc.phi, sc.k, t2);
  const System one = placed(sc, 21);
  const std::vector<Vec3> b = grain_positions(one);
  const System other_seed = placed(sc, 22);
  const std::vector<Vec3> c = grain_positions(other_seed);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  std::size_t differ = 0, far = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) differ += !same_bits(a[i][k], b[i][k]);
    far += min_image_distance(one.box, a[i], c[i]) > 0.5;
  }
  EXPECT_EQ(differ, 0u) << "same seed, 2 threads vs 1";
  // Another seed: independent points, so a grain lands within 0.5 of its old place with
  // probability (4/3) pi 0.5^3 / V ~ 3e-4; essentially all must move.
  EXPECT_GT(far, 0.99 * a.size());
  const System again = placed(sc, 22);
  EXPECT_EQ(again.intruder.x, other_seed.intruder.x);
  EXPECT_NE(again.intruder.x, one.intruder.x);
}

// Not a lattice: a crystal start at phi = 0.45 would stay crystalline (docs/model.md). A single
// crystal has Q6 >= 0.35 (sc) to 0.57 (fcc); independent bonds give ~1/sqrt(N_b) ~ 0.015. The bar
// 0.1 lies between the two, and the solid-like fraction must be that of a disordered packing.
TEST(PlaceRandom, IsAmorphous) {
  for (const Scene sc : {Scene{0.30, 3}, Scene{0.45, 3}, Scene{0.465, 5}}) {
    SCOPED_TRACE(testing::Message() << "phi " << sc.phi << ", k " << sc.k);
    const System s = placed(sc, 31);
    const imd::BondOrder b = bond_order(grain_positions(s), s.box, 1.3);
    std::printf(
        "  phi %.3f: Q6 = %.4f over %zu bonds (1/sqrt(N_b) = %.4f), %.2f neighbours, solid-like %.4f\n",
        sc.phi, b.q6, b.bonds, 1.0 / std::sqrt(static_cast<double>(b.bonds)), b.neighbours, b.solid_fraction);
    EXPECT_LT(b.q6, 0.1);
    EXPECT_LT(b.solid_fraction, 0.05);
  }
}

TEST(PlaceRandom, ThrowsWhenTheDensityIsImpossible) {
  // phi = 0.70 exceeds random close packing (0.64), and d = 1.05 makes it 0.81: no placement.
  // A small box, as the relaxation runs all its sweeps before giving up.
  System s = imd::test::make_system({4.0, 4.0, 4.0}, 0.1);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  EXPECT_THROW(imd::place_random(s, imd::test::grains_for(0.70, s.box.L), 3), imd::InputError);
  omp_set_num_threads(saved);
}

// ---------------------------------------------------------------------------------------------
// assign_equal_speeds

System bare_grains(std::size_t n, bool intruder) {
  System s = imd::test::make_system({10.0, 10.0, 10.0}, 0.1, intruder ? 3.0 : 0.0);
  s.grains.resize(n);
  if (intruder) {
    s.intruder.id = static_cast<std::uint32_t>(n);
    s.intruder.v = {1.0, 2.0, 3.0};
    s.intruder.w = {4.0, 5.0, 6.0};
  }
  return s;
}

TEST(EqualSpeeds, ExactSpeedAndZeroMomentumForEvenAndOddCounts) {
  const double speed = 1.7;
  for (const std::size_t n : {2u, 3u, 4u, 5u, 1000u, 1001u, 20001u}) {
    SCOPED_TRACE(testing::Message() << "N = " << n);
    System s = bare_grains(n, true);
    for (auto* w : {&s.grains.wx, &s.grains.wy, &s.grains.wz}) std::fill(w->begin(), w->end(), 0.3);
    imd::assign_equal_speeds(s, speed, 8);
    const imd::Grains& g = s.grains;
    // From the two uniforms to |v| (computed here as well) are ~12 roundings of u each (cos, sin
    // within 1 ulp): a relative speed error above 16 u is a wrong direction or norm.
    double worst = 0.0;
    // Momentum in compensated long double sums: error far below u; the pairs +u, -u cancel
    // exactly, the 120-degree triple to ~3 x 16 u of the speed.
    long double p[3] = {0, 0, 0}, comp[3] = {0, 0, 0};
    for (std::size_t i = 0; i < n; ++i) {
      const double v[3] = {g.vx[i], g.vy[i], g.vz[i]};
      worst = std::max(worst, std::abs(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) / speed - 1.0));
      for (int a = 0; a < 3; ++a) {
        const long double t = p[a] + v[a];
        comp[a] += std::abs(p[a]) >= std::abs(static_cast<long double>(v[a])) ? (p[a] - t) + v[a]
                                                                              : (v[a] - t) + p[a];
        p[a] = t;
      }
      EXPECT_EQ(g.wx[i], 0.0);
      EXPECT_EQ(g.wy[i], 0.0);
      EXPECT_EQ(g.wz[i], 0.0);
    }
    EXPECT_LE(worst, 16 * kUnit);
    double pmax = 0.0;
    for (int a = 0; a < 3; ++a) pmax = std::max(pmax, std::abs(static_cast<double>(p[a] + comp[a])));
    EXPECT_LE(pmax, 48 * kUnit * speed);
    std::printf("  N = %5zu: largest |v|/speed - 1 = %.2e, |P|max = %.2e\n", n, worst, pmax);
    EXPECT_EQ(s.intruder.v, (Vec3{0, 0, 0}));
    EXPECT_EQ(s.intruder.w, (Vec3{0, 0, 0}));
  }
  System one = bare_grains(1, false);
  EXPECT_THROW(imd::assign_equal_speeds(one, speed, 8), imd::InputError);  // P = 0 impossible
}

TEST(EqualSpeeds, DirectionsAreIsotropic) {
  // Independent directions are the first grain of each pair (ids 0, 2, 4, ...): mean of u_a is 0
  // (variance 1/3 n), of u_a^2 is 1/3 (variance 4/45 n), of u_a u_b is 0 (variance 1/15 n).
  const std::size_t n = 200000;
  System s = bare_grains(n, false);
  imd::assign_equal_speeds(s, 1.0, 12);
  const imd::Grains& g = s.grains;
  const double m = static_cast<double>(n / 2);
  double mean[3] = {0, 0, 0}, sq[3] = {0, 0, 0}, cross[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; i += 2) {
    const double u[3] = {g.vx[i], g.vy[i], g.vz[i]};
    for (int a = 0; a < 3; ++a) {
      mean[a] += u[a] / m;
      sq[a] += u[a] * u[a] / m;
      cross[a] += u[a] * u[(a + 1) % 3] / m;
    }
  }
  for (int a = 0; a < 3; ++a) {
    EXPECT_LT(std::abs(mean[a]) / std::sqrt(1.0 / 3.0 / m), kZ) << a;
    EXPECT_LT(std::abs(sq[a] - 1.0 / 3.0) / std::sqrt(4.0 / 45.0 / m), kZ) << a;
    EXPECT_LT(std::abs(cross[a]) / std::sqrt(1.0 / 15.0 / m), kZ) << a;
  }
}

TEST(EqualSpeeds, IndependentOfStorageOrder) {
  const std::size_t n = 1001;
  System a = bare_grains(n, false), b = bare_grains(n, false);
  b.grains.permute(random_permutation(n, 5));
  imd::assign_equal_speeds(a, 1.0, 4);
  imd::assign_equal_speeds(b, 1.0, 4);
  std::size_t differ = 0;
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t i = b.grains.id[s];  // a is in id order
    differ += !same_bits(a.grains.vx[i], b.grains.vx[s]) + !same_bits(a.grains.vy[i], b.grains.vy[s]) +
              !same_bits(a.grains.vz[i], b.grains.vz[s]);
  }
  EXPECT_EQ(differ, 0u);
}

// ---------------------------------------------------------------------------------------------
// assign_maxwell_spins: Gaussian components with variance T / I, independent.

// z-scores of the first, second and fourth moments and of the three cross-correlations of the
// samples w (3 per row) against a Gaussian of variance s2: Var(w^2) = 2 s2^2, Var(w^4) = 96 s2^4.
void expect_gaussian_components(const std::vector<std::array<double, 3>>& w, double s2) {
  const double n = static_cast<double>(w.size());
  for (int a = 0; a < 3; ++a) {
    long double m1 = 0, m2 = 0, m4 = 0, c = 0;
    for (const auto& r : w) {
      const long double x = r[a];
      m1 += x;
      m2 += x * x;
      m4 += x * x * x * x;
      c += x * r[(a + 1) % 3];
    }
    const double z1 = static_cast<double>(m1 / n) / std::sqrt(s2 / n);
    const double z2 = (static_cast<double>(m2 / n) - s2) / std::sqrt(2.0 * s2 * s2 / n);
    const double z4 = (static_cast<double>(m4 / n) - 3.0 * s2 * s2) / std::sqrt(96.0 * s2 * s2 * s2 * s2 / n);
    const double zc = static_cast<double>(c / n) / (s2 / std::sqrt(n));
    EXPECT_LT(std::abs(z1), kZ) << "component " << a << " mean";
    EXPECT_LT(std::abs(z2), kZ) << "component " << a << " variance " << static_cast<double>(m2 / n) << " vs "
                                << s2;
    EXPECT_LT(std::abs(z4), kZ) << "component " << a << " fourth moment";
    EXPECT_LT(std::abs(zc), kZ) << "components " << a << ", " << (a + 1) % 3;
  }
}

TEST(MaxwellSpins, GrainComponentVarianceIsTOverI) {
  const double T = 2.0;
  const std::size_t n = 100000;
  System s = bare_grains(n, true);
  s.grains.inertia = 0.1;
  imd::assign_maxwell_spins(s, T, 17);
  std::vector<std::array<double, 3>> w(n);
  for (std::size_t i = 0; i < n; ++i) w[i] = {s.grains.wx[i], s.grains.wy[i], s.grains.wz[i]};
  expect_gaussian_components(w, T / s.grains.inertia);
  // Velocities are not touched.
  for (std::size_t i = 0; i < n; ++i) ASSERT_EQ(s.grains.vx[i], 0.0);
}

TEST(MaxwellSpins, IntruderUsesItsOwnInertia) {
  // One intruder a seed, so the statistics run over seeds: variance T / I_int (24.3 for k = 3).
  const double T = 2.0;
  const std::size_t seeds = 100000;
  std::vector<std::array<double, 3>> w(seeds);
  System s = bare_grains(0, true);
  for (std::uint32_t seed = 0; seed < seeds; ++seed) {
    imd::assign_maxwell_spins(s, T, seed);
    w[seed] = s.intruder.w;
  }
  expect_gaussian_components(w, T / s.intruder.inertia);
}

TEST(MaxwellSpins, IndependentOfStorageOrder) {
  const std::size_t n = 1001;
  System a = bare_grains(n, false), b = bare_grains(n, false);
  b.grains.permute(random_permutation(n, 6));
  imd::assign_maxwell_spins(a, 1.5, 4);
  imd::assign_maxwell_spins(b, 1.5, 4);
  std::size_t differ = 0;
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t i = b.grains.id[s];
    differ += !same_bits(a.grains.wx[i], b.grains.wx[s]) + !same_bits(a.grains.wy[i], b.grains.wy[s]) +
              !same_bits(a.grains.wz[i], b.grains.wz[s]);
  }
  EXPECT_EQ(differ, 0u);
}

}  // namespace
