// The cloud's coarse-graining (cloud_fields.hpp): the Gaussian's shares are the integrals of a
// kernel normalised to 1; a uniform ideal gas gives n = N/V, T and the kinetic stress n T 1 within
// sampling errors derived from the counts; the fields integrate back to the totals (grains,
// momentum, the contact virial of a hand-built packing whose forces are known); a single pair at a
// known overlap gives the analytic contact stress.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "intrudermd/analysis/cloud_fields.hpp"
#include "support.hpp"

using namespace imd;

namespace {

// The box of these tests: intruder (k = 3) at its centre, the grid well inside the box.
constexpr Vec3 kBox{40.0, 20.0, 20.0};
constexpr Vec3 kCentre{20.0, 10.0, 10.0};

System empty_system() {
  System s = test::make_system(kBox, 0.0, 3.0);
  s.intruder.x = kCentre;
  return s;
}

void set_grain(System& s, std::size_t i, const Vec3& x, const Vec3& v = {}) {
  s.grains.x[i] = x[0], s.grains.y[i] = x[1], s.grains.z[i] = x[2];
  s.grains.vx[i] = v[0], s.grains.vy[i] = v[1], s.grains.vz[i] = v[2];
  s.grains.id[i] = static_cast<std::uint32_t>(i);
}

// Sum over cells of a cell quantity times the cell volume (times the samples).
template <class F>
double integral(const CloudSums& s, CloudMethod m, F&& of) {
  double total = 0.0;
  for (int i = 0; i < s.grid.nx; ++i)
    for (int j = 0; j < s.grid.nr; ++j) {
      const CloudCell c = cloud_cell(s, m, i, j, 1.0, 1.0);
      total += of(c) * c.volume * c.samples;
    }
  return total;
}

}  // namespace

TEST(CloudKernel, TheThreeDimensionalGaussianIntegratesToOne) {
  // Midpoint rule over [-6w, 6w]^3 at h = w/4: its error for a Gaussian is far below 1e-9, the
  // mass beyond 6w below 1e-8.
  const double w = 0.7, h = w / 4.0;
  double total = 0.0;
  for (int a = -24; a < 24; ++a)
    for (int b = -24; b < 24; ++b)
      for (int c = -24; c < 24; ++c) {
        const double x = (a + 0.5) * h, y = (b + 0.5) * h, z = (c + 0.5) * h;
        total += gaussian_kernel(std::sqrt(x * x + y * y + z * z), w) * h * h * h;
      }
  EXPECT_NEAR(total, 1.0, 1e-7);
}

TEST(CloudKernel, TheSharesOfAGrainSumToOneOverTheCells) {
  const double w = 0.8;
  // Axial: the shares of bins that cover the line telescope to 1.
  double ax = 0.0;
  for (int i = -40; i < 40; ++i) ax += gaussian_share(0.3 * i, 0.3 * (i + 1), 1.234, w);
  EXPECT_NEAR(ax, 1.0, 1e-12);
  EXPECT_NEAR(gaussian_share(1.234, 50.0, 1.234, w), 0.5, 1e-14);
  // Radial, on and off the axis and far from it (the scaled Bessel function's range).
  for (const double rho : {0.0, 0.3, 2.7, 40.0}) {
    double total = 0.0;
    for (int j = 0; j < 400; ++j) total += gaussian_annulus_share(0.25 * j, 0.25 * (j + 1), rho, w);
    EXPECT_NEAR(total, 1.0, 1e-9) << "rho = " << rho;
  }
  // On the axis the annulus share is the Rayleigh law's: exp(-r0^2/2w^2) - exp(-r1^2/2w^2).
  const double r0 = 0.4, r1 = 1.3;
  EXPECT_NEAR(gaussian_annulus_share(r0, r1, 0.0, w),
              std::exp(-r0 * r0 / (2 * w * w)) - std::exp(-r1 * r1 / (2 * w * w)), 1e-10);
}

TEST(CloudKernel, TheAnnulusShareOffTheAxisMatchesSampledGaussianPoints) {
  // 2D Gaussian points around (rho, 0): the fraction inside the annulus is binomial; 5 standard
  // errors of 4e5 points.
  const double w = 0.6, rho = 1.1, r0 = 0.8, r1 = 1.5;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, w);
  const int n = 400000;
  int inside = 0;
  for (int k = 0; k < n; ++k) {
    const double y = rho + g(rng), z = g(rng);
    const double r = std::sqrt(y * y + z * z);
    inside += r >= r0 && r < r1;
  }
  const double p = gaussian_annulus_share(r0, r1, rho, w);
  EXPECT_NEAR(static_cast<double>(inside) / n, p, 5.0 * std::sqrt(p * (1 - p) / n));
}

TEST(CloudFields, AUniformIdealGasHasItsDensityTemperatureAndKineticStress) {
  // N grains at random positions with Maxwell velocities about a drift (0.8, 0, 0), the grains'
  // centre of mass taken as moving at 0.3: u_x = 0.5, and T and sigma_kin = n T 1 are about that
  // local mean. Tolerances: 5 standard errors of the counts each cell sees (Poisson); the
  // Gaussian's weights are at most 1, so the same bound holds for it.
  const std::size_t N = 20000;
  const double T = 1.7, drift = 0.8, com = 0.3;
  const int samples = 4;
  System sys = empty_system();
  sys.grains.resize(N);
  CloudSums sums(CloudGrid::make(10.0, 10.0, 6.0, 5.0, 3.0, 0.8));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, std::sqrt(T));
  for (int s = 0; s < samples; ++s) {
    for (std::size_t i = 0; i < N; ++i)
      set_grain(sys, i, {kBox[0] * u(rng), kBox[1] * u(rng), kBox[2] * u(rng)},
                {drift + g(rng), g(rng), g(rng)});
    add_cloud_sample(sys, {}, std::vector<std::uint8_t>(N, 0), {com, 0.0, 0.0}, sums);
  }
  const double n0 = N / (kBox[0] * kBox[1] * kBox[2]);
  for (int m = 0; m < 2; ++m)
    for (int i = 0; i < sums.grid.nx; ++i)
      for (int j = 0; j < sums.grid.nr; ++j) {
        const CloudCell c = cloud_cell(sums, static_cast<CloudMethod>(m), i, j, 1.0, 1.0);
        const double mu = n0 * c.volume * samples;  // expected grain count over the samples
        const double sv = samples * c.volume;
        SCOPED_TRACE(testing::Message()
                     << cloud_method_name(static_cast<CloudMethod>(m)) << " x " << c.x << " r " << c.r);
        EXPECT_NEAR(c.n, n0, 5.0 * std::sqrt(mu) / sv);
        EXPECT_NEAR(c.phi, c.n * std::numbers::pi / 6.0, 1e-12);
        EXPECT_NEAR(c.ux, drift - com, 5.0 * std::sqrt(T / mu));
        EXPECT_NEAR(c.ur, 0.0, 5.0 * std::sqrt(T / mu));
        // T about the local mean: relative error sqrt(2 / (3 mu)), bias -T/mu.
        EXPECT_NEAR(c.T, T, 5.0 * T * std::sqrt(2.0 / (3.0 * mu)) + T / mu);
        // Diagonal: sum of mu terms of variance 2 T^2 plus the count's Poisson variance: 3 T^2 mu.
        for (int a = 0; a < 3; ++a)
          EXPECT_NEAR(c.kin[a], n0 * T, 5.0 * T * std::sqrt(3.0 * mu) / sv + T / sv);
        EXPECT_NEAR(c.kin[3], 0.0, 5.0 * T * std::sqrt(mu) / sv);
        for (int a = 0; a < 4; ++a) EXPECT_EQ(c.con[a], 0.0);
        EXPECT_EQ(c.touching, 0.0);
      }
}

TEST(CloudFields, RadialVelocitiesAreProjectedOnTheLocalCylindricalBasis) {
  // Eight grains on a ring around the axis, each moving outwards at 0.7 and along x at 0.2: one
  // bin sees u_r = 0.7, u_x = 0.2 and no temperature.
  System sys = empty_system();
  sys.grains.resize(8);
  for (int k = 0; k < 8; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 8.0;
    set_grain(sys, k, {kCentre[0] + 0.1, kCentre[1] + 2.0 * std::cos(a), kCentre[2] + 2.0 * std::sin(a)},
              {0.2, 0.7 * std::cos(a), 0.7 * std::sin(a)});
  }
  CloudSums sums(CloudGrid::make(5.0, 5.0, 3.0, 10.0, 3.0, 0.0));
  add_cloud_sample(sys, {}, std::vector<std::uint8_t>(8, 1), {}, sums);
  const CloudCell c = cloud_cell(sums, CloudMethod::Bins, 0, 0, 1.0, 1.0);
  EXPECT_NEAR(c.grains, 8.0, 1e-12);
  EXPECT_NEAR(c.ur, 0.7, 1e-12);
  EXPECT_NEAR(c.ux, 0.2, 1e-12);
  EXPECT_NEAR(c.T, 0.0, 1e-12);
  EXPECT_NEAR(c.touching, 1.0, 1e-12);
  // Kinetic stress about the local mean vanishes; about zero it would be n m u u.
  for (int a = 0; a < 4; ++a) EXPECT_NEAR(c.kin[a], 0.0, 1e-12);
}

namespace {

// A hand-built frictionless packing around the intruder's axis: a chain of three grains along a
// skew line at overlaps 1.04 and 1.07, and a grain touching the intruder; plus a free grain.
System hand_packing() {
  System sys = empty_system();
  sys.grains.resize(5);
  const Vec3 a{kCentre[0] - 3.0, kCentre[1] + 1.5, kCentre[2] - 0.5};
  const Vec3 e{0.6, 0.48, 0.64};  // unit vector
  set_grain(sys, 0, a, {0.3, -0.2, 0.1});
  set_grain(sys, 1, {a[0] + 1.04 * e[0], a[1] + 1.04 * e[1], a[2] + 1.04 * e[2]}, {-0.5, 0.4, 0.0});
  set_grain(sys, 2, {a[0] + 2.11 * e[0], a[1] + 2.11 * e[1], a[2] + 2.11 * e[2]}, {0.1, 0.1, 0.9});
  set_grain(sys, 3, {kCentre[0] + 2.1, kCentre[1], kCentre[2]}, {1.0, 0.0, -0.3});  // intruder shell 2.2
  set_grain(sys, 4, {kCentre[0] + 4.0, kCentre[1] - 3.0, kCentre[2] + 1.0}, {0.0, 0.6, 0.0});
  return sys;
}

}  // namespace

TEST(CloudFields, TouchingPairsHaveTheContactLawsForces) {
  System sys = hand_packing();
  NeighbourList nl;
  nl.build(sys, 1);
  std::vector<std::uint8_t> touching;
  const std::vector<CloudContact> contacts = touching_pairs(sys, nl, touching);
  ASSERT_EQ(contacts.size(), 3u);
  double virial = 0.0;
  for (const CloudContact& k : contacts) {
    const double r =
        std::sqrt(k.branch[0] * k.branch[0] + k.branch[1] * k.branch[1] + k.branch[2] * k.branch[2]);
    const bool with_intruder = std::abs(r - 2.1) < 1e-9;
    const ContactLaw& law = with_intruder ? sys.intruder_law : sys.grain_law;
    // F_n = 2 V0 (R2 - R1)(R2 - r)/(r - R1)^3 along r_ij (repulsive: f_ij . r_ij > 0).
    const double F = 2.0 * law.v0 * (law.shell - law.core) * (law.shell - r) / std::pow(r - law.core, 3);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(k.force[c], F * k.branch[c] / r, 1e-9 * F);
    virial += F * r;
  }
  EXPECT_GT(virial, 0.0);
  // In storage order (the list's build sorts the grains by cell): grain 4 alone is free.
  for (std::size_t i = 0; i < sys.grains.size(); ++i)
    EXPECT_EQ(touching[i], sys.grains.id[i] == 4 ? 0 : 1) << "grain " << sys.grains.id[i];
}

TEST(CloudFields, TheFieldsIntegrateBackToTheTotals) {
  // The grid covers the packing with more than 5 w to spare: the Gaussian's cells hold all of
  // each grain's and each segment's weight but the 5.7e-7 beyond its reach; the bins hold all.
  System sys = hand_packing();
  NeighbourList nl;
  nl.build(sys, 1);
  std::vector<std::uint8_t> touching;
  const std::vector<CloudContact> contacts = touching_pairs(sys, nl, touching);
  CloudSums sums(CloudGrid::make(9.0, 9.0, 8.0, 0.5, 0.4, 0.6));
  add_cloud_sample(sys, contacts, touching, {0.1, 0.0, 0.0}, sums);
  double px = 0.0, fx_rx = 0.0, ft_rt = 0.0, trace = 0.0;
  for (std::size_t i = 0; i < sys.grains.size(); ++i) px += sys.grains.vx[i] - 0.1;
  for (const CloudContact& k : contacts) {
    fx_rx += k.force[0] * k.branch[0];
    ft_rt += k.force[1] * k.branch[1] + k.force[2] * k.branch[2];
    for (int c = 0; c < 3; ++c) trace += k.force[c] * k.branch[c];
  }
  for (const CloudMethod m : {CloudMethod::Bins, CloudMethod::Gaussian}) {
    SCOPED_TRACE(cloud_method_name(m));
    const double tol = m == CloudMethod::Bins ? 1e-12 : 1e-6;
    EXPECT_NEAR(integral(sums, m, [](const CloudCell& c) { return c.n; }), 5.0, 5.0 * tol);
    EXPECT_NEAR(integral(sums, m, [](const CloudCell& c) { return c.mass_density; }), 5.0, 5.0 * tol);
    EXPECT_NEAR(integral(sums, m, [](const CloudCell& c) { return c.px; }), px, 5.0 * tol);
    EXPECT_NEAR(integral(sums, m, [](const CloudCell& c) { return c.n > 0.0 ? c.n * c.touching : 0.0; }), 4.0,
                5.0 * tol);
    EXPECT_NEAR(integral(sums, m, [](const CloudCell& c) { return c.con[0]; }), fx_rx, std::abs(fx_rx) * tol);
    EXPECT_NEAR(integral(sums, m, [](const CloudCell& c) { return c.con[1] + c.con[2]; }), ft_rt,
                std::abs(ft_rt) * tol);
    EXPECT_NEAR(integral(sums, m, [](const CloudCell& c) { return c.con[0] + c.con[1] + c.con[2]; }), trace,
                trace * tol);
  }
}

TEST(CloudFields, ASinglePairAtAKnownOverlapGivesTheAnalyticContactStress) {
  // Two grains at distance r = 1.05 along x, and two along the radial direction, each pair inside
  // one bin: sigma_xx = F r / V (resp. sigma_rr), the other components 0.
  const double r = 1.05;
  const ContactLaw law{1.0, 1.1, 10.0, 0.0};
  const double F = 2.0 * 10.0 * 0.1 * (1.1 - r) / std::pow(r - 1.0, 3);
  for (const bool radial : {false, true}) {
    SCOPED_TRACE(radial ? "radial pair" : "axial pair");
    System sys = empty_system();
    sys.grains.resize(2);
    set_grain(sys, 0, {kCentre[0] + 1.0, kCentre[1] + 2.2, kCentre[2]});
    set_grain(sys, 1,
              radial ? Vec3{kCentre[0] + 1.0, kCentre[1] + 2.2 + r, kCentre[2]}
                     : Vec3{kCentre[0] + 1.0 + r, kCentre[1] + 2.2, kCentre[2]});
    NeighbourList nl;
    nl.build(sys, 1);
    std::vector<std::uint8_t> touching;
    const std::vector<CloudContact> contacts = touching_pairs(sys, nl, touching);
    ASSERT_EQ(contacts.size(), 1u);
    CloudSums sums(CloudGrid::make(4.0, 4.0, 4.0, 8.0, 4.0, 0.0));
    add_cloud_sample(sys, contacts, touching, {}, sums);
    const CloudCell c = cloud_cell(sums, CloudMethod::Bins, 0, 0, 1.0, 1.0);
    const double expected = F * r / c.volume;
    EXPECT_NEAR(c.con[radial ? 1 : 0], expected, 1e-12 * expected);
    EXPECT_NEAR(c.con[radial ? 0 : 1], 0.0, 1e-12 * expected);
    EXPECT_NEAR(c.con[2], 0.0, 1e-12 * expected);
    EXPECT_NEAR(c.con[3], 0.0, 1e-12 * expected);
    EXPECT_NEAR(c.touching, 1.0, 1e-15);
    EXPECT_NEAR(law.normal_force(r), F, 1e-12 * F);  // the test's F is the contact law's
  }
}

TEST(CloudFields, SumsSurviveACheckpointBitForBit) {
  CloudSums a(CloudGrid::make(3.0, 3.0, 2.0, 1.0, 1.0, 0.5));
  for (std::size_t k = 0; k < a.sum.size(); ++k) a.sum[k] = 0.1 * k + 1.0 / 3.0;
  a.samples = 7;
  ByteWriter w;
  a.save(w);
  ByteReader in(w.bytes(), "test");
  CloudSums b(a.grid);
  b.load(in);
  EXPECT_EQ(b.samples, 7);
  EXPECT_EQ(b.sum, a.sum);
  ByteReader again(w.bytes(), "test");
  CloudSums other(CloudGrid::make(3.0, 3.0, 2.0, 0.5, 1.0, 0.5));
  EXPECT_THROW(other.load(again), std::exception);
}
