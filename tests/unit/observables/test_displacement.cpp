// The grains' displacement diagnostics (imd::displacement_moments, imd::grain_displacements) on
// cases with known answers: ballistic free flight through the periodic boundaries, a lattice
// random walk, Gaussian and two non-Gaussian displacement sets, and F_s's Gaussian form.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "intrudermd/engine/simulation.hpp"
#include "intrudermd/observables/displacement.hpp"
#include "support.hpp"

namespace {

using imd::DisplacementMoments;
using imd::System;
using imd::Vec3;

// splitmix64 to (0, 1): a fixed stream, so every test below is deterministic.
struct Uniform {
  std::uint64_t state;
  double operator()() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return (static_cast<double>((z ^ (z >> 31)) >> 11) + 0.5) * 0x1.0p-53;
  }
};

// Gaussian displacements, each component of standard deviation sigma (Box-Muller).
std::vector<Vec3> gaussian_displacements(std::size_t n, double sigma, std::uint64_t seed) {
  Uniform u{seed};
  std::vector<Vec3> d(n);
  for (auto& v : d)
    for (double& c : v) c = sigma * std::sqrt(-2.0 * std::log(u())) * std::cos(2.0 * std::numbers::pi * u());
  return d;
}

// A unit vector in a uniformly random direction.
Vec3 random_direction(Uniform& u) {
  const double z = 2.0 * u() - 1.0, phi = 2.0 * std::numbers::pi * u(), s = std::sqrt(1.0 - z * z);
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// Eight grains on a lattice of spacing 5 in opposite-velocity pairs at speed v (the centre of mass
// rests), never closer than 2 > the shell 1.1 within t = 1: free flight, across the box edges.
TEST(GrainMsd, BallisticFreeGrainsGiveVtSquared) {
  System sys = imd::test::make_system({10.0, 10.0, 10.0}, 0.0);
  sys.grains.resize(8);
  Uniform u{7};
  const double v = 1.5;
  for (std::uint32_t i = 0; i < 8; ++i) {
    sys.grains.id[i] = i;
    sys.grains.x[i] = 1.0 + 5.0 * (i & 1), sys.grains.y[i] = 1.0 + 5.0 * ((i >> 1) & 1);
    sys.grains.z[i] = 1.0 + 5.0 * ((i >> 2) & 1);
  }
  double vx2 = 0.0;
  for (std::uint32_t i = 0; i < 8; i += 2) {
    const Vec3 e = random_direction(u);
    sys.grains.vx[i] = v * e[0], sys.grains.vy[i] = v * e[1], sys.grains.vz[i] = v * e[2];
    sys.grains.vx[i + 1] = -v * e[0], sys.grains.vy[i + 1] = -v * e[1], sys.grains.vz[i + 1] = -v * e[2];
    vx2 += 2.0 * v * v * e[0] * e[0];
  }
  const imd::GrainReference ref = imd::grain_reference(sys);
  imd::StepParams p;
  p.xi = 0.0;
  p.threads = 1;
  imd::Simulation sim(std::move(sys), p);
  bool crossed = false;
  for (int chunk = 1; chunk <= 4; ++chunk) {
    sim.advance(500);
    const double t = sim.time();
    const DisplacementMoments m = imd::displacement_moments(imd::grain_displacements(sim.system(), ref), 1.0);
    EXPECT_NEAR(m.msd, v * v * t * t, 1e-12 * v * v * t * t) << "t = " << t;
    EXPECT_NEAR(m.msd_x, vx2 / 8.0 * t * t, 1e-12 * v * v * t * t) << "t = " << t;
    EXPECT_NEAR(m.alpha2, -0.4, 1e-10) << "every grain has moved the same distance";
    for (std::size_t i = 0; i < 8; ++i)
      crossed = crossed || sim.system().grains.ix[i] != 0 || sim.system().grains.iy[i] != 0 ||
                sim.system().grains.iz[i] != 0;
  }
  EXPECT_TRUE(crossed) << "no grain crossed the box: the unwrapping is not tested";
}

// A lattice walk of n steps of +-a along each axis: <|r|^2> = 3 n a^2 = 2 d D t (D = a^2 / 2 per
// unit step), times (1 - 1/N) in the walkers' centre-of-mass frame; the sample mean's standard
// error from Var(x^2) = a^4 (2 n^2 - 2 n) per axis. The walkers are wrapped into the box with
// their image counts, as the engine keeps them.
TEST(GrainMsd, RandomWalkGivesTwoDDtWithinItsError) {
  const std::size_t walkers = 20000;
  const int n = 100;
  const double a = 0.3;
  System sys = imd::test::make_system({20.0, 20.0, 20.0}, 0.0);
  sys.grains.resize(walkers);
  Uniform u{2024};
  for (std::uint32_t i = 0; i < walkers; ++i) {
    sys.grains.id[i] = i;
    sys.grains.x[i] = 20.0 * u(), sys.grains.y[i] = 20.0 * u(), sys.grains.z[i] = 20.0 * u();
  }
  const imd::GrainReference ref = imd::grain_reference(sys);
  auto& g = sys.grains;
  for (std::size_t i = 0; i < walkers; ++i) {
    for (int s = 0; s < n; ++s) {
      g.x[i] += u() < 0.5 ? a : -a;
      g.y[i] += u() < 0.5 ? a : -a;
      g.z[i] += u() < 0.5 ? a : -a;
    }
    g.ix[i] += sys.box.wrap(g.x[i], 0), g.iy[i] += sys.box.wrap(g.y[i], 1),
        g.iz[i] += sys.box.wrap(g.z[i], 2);
  }
  const DisplacementMoments m = imd::displacement_moments(imd::grain_displacements(sys, ref), 1.0);
  const double D = a * a / 2.0, t = n, d = 3.0;
  const double expected = 2.0 * d * D * t * (1.0 - 1.0 / walkers);
  const double se = std::sqrt(3.0 * std::pow(a, 4) * (2.0 * n * n - 2.0 * n) / walkers);
  EXPECT_NEAR(m.msd, expected, 4.0 * se);
  EXPECT_NEAR(m.msd_x, expected / 3.0, 4.0 * se / std::sqrt(3.0));
}

// The displacements are keyed by id: the storage order (re-sorted by cell in a run) changes no bit.
TEST(GrainMsd, IndependentOfTheStorageOrder) {
  System sys = imd::test::random_fluid(0.2, {10.0, 10.0, 10.0}, 0.0, 5);
  const imd::GrainReference ref = imd::grain_reference(sys);
  for (std::size_t i = 0; i < sys.grains.size(); ++i) sys.grains.x[i] += 0.01 * static_cast<double>(i % 7);
  const DisplacementMoments before = imd::displacement_moments(imd::grain_displacements(sys, ref), 2.0);
  sys.grains.permute(imd::test::random_permutation(sys.grains.size(), 11));
  const DisplacementMoments after = imd::displacement_moments(imd::grain_displacements(sys, ref), 2.0);
  EXPECT_EQ(before.msd, after.msd);
  EXPECT_EQ(before.alpha2, after.alpha2);
  EXPECT_EQ(before.fs, after.fs);
}

// Gaussian displacements: alpha2 = 0 and F_s = exp(-k^2 <|dr|^2> / 6). The estimate of alpha2 has
// variance 8 / (15 N) (delta method with <r^2k> of sigma^2 chi^2_3: 3, 15, 105, 945 sigma^2k);
// F_s's terms lie in [-0.22, 1], so its standard error is at most 1 / sqrt(N).
TEST(DisplacementMoments, GaussianGivesZeroAlpha2AndGaussianFs) {
  const std::size_t n = 200000;
  const double sigma = 0.3, k = 2.0 * std::numbers::pi;
  const DisplacementMoments m = imd::displacement_moments(gaussian_displacements(n, sigma, 3), k);
  EXPECT_NEAR(m.msd, 3.0 * sigma * sigma, 4.0 * std::sqrt(6.0 / n) * sigma * sigma);
  EXPECT_NEAR(m.alpha2, 0.0, 4.0 * std::sqrt(8.0 / (15.0 * n)));
  EXPECT_NEAR(m.fs, std::exp(-k * k * 3.0 * sigma * sigma / 6.0), 4.0 / std::sqrt(static_cast<double>(n)));
}

// Known non-Gaussian sets, exactly: every grain moved by a in a random direction (alpha2 = -2/5,
// F_s = sin(k a) / (k a)); a fraction f moved by a and the rest not at all (alpha2 = 3 / (5 f) - 1).
TEST(DisplacementMoments, KnownNonGaussianCases) {
  Uniform u{17};
  const double a = 0.7, k = 2.0 * std::numbers::pi;
  std::vector<Vec3> shell(1000), some(1000, Vec3{});
  for (std::size_t i = 0; i < shell.size(); ++i) {
    const Vec3 e = random_direction(u);
    shell[i] = {a * e[0], a * e[1], a * e[2]};
    if (i % 4 == 0) some[i] = shell[i];
  }
  const DisplacementMoments m = imd::displacement_moments(shell, k);
  EXPECT_NEAR(m.msd, a * a, 1e-14);
  EXPECT_NEAR(m.alpha2, -0.4, 1e-12);
  EXPECT_NEAR(m.fs, std::sin(k * a) / (k * a), 1e-12);
  const DisplacementMoments f = imd::displacement_moments(some, k);
  EXPECT_NEAR(f.msd, 0.25 * a * a, 1e-14);
  EXPECT_NEAR(f.alpha2, 3.0 / (5.0 * 0.25) - 1.0, 1e-12);
  EXPECT_NEAR(f.fs, 0.75 + 0.25 * std::sin(k * a) / (k * a), 1e-12);
}

TEST(DisplacementMoments, NoDisplacementGivesFsOneAndNoAlpha2) {
  const DisplacementMoments m = imd::displacement_moments(std::vector<Vec3>(10, Vec3{}), 6.0);
  EXPECT_EQ(m.msd, 0.0);
  EXPECT_EQ(m.fs, 1.0);
  EXPECT_TRUE(std::isnan(m.alpha2));
}

}  // namespace
