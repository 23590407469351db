// Validation: the noise kicks against MODEL.md with 100 times the unit tests' samples
// (test_noise: 2^18 grains, one kick): 100 kicks of 2^18 grains from rest, 2.6e7 draws per
// component. Each draw must be sqrt(Gamma dt_k) theta, theta uniform on [-1/2, 1/2]: mean 0,
// variance xi^2 dt_k, excess kurtosis -6/5, flat over the interval.
//
// False alarms: every statistic is tested at a two-sided p = 1e-7 per component (|z| < 5.33 for
// the moments, the chi-square quantile at 1e-7 for the histogram), 6 components x 4 statistics:
// a correct generator fails this test with probability below 3e-6. The draws are a pure
// function of (seed, id, kick, component), so the outcome is fixed for a given seed.
#include <gsl/gsl_cdf.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "intrudermd/noise/noise.hpp"
#include "intrudermd/base/particles.hpp"

using namespace imd;

TEST(Validation, NoiseKicksMatchTheSpecificationAt100TimesTheSamples) {
  constexpr std::size_t kGrains = std::size_t{1} << 18;
  constexpr int kKicks = 100, kBins = 1000;
  constexpr double kXi = 0.7, kDtKick = 0.1, kP = 1e-7;
  const double z_max = gsl_cdf_ugaussian_Qinv(0.5 * kP);
  const double chi2_max = gsl_cdf_chisq_Qinv(kP, kBins - 1);
  const double A = kick_amplitude(kXi, kDtKick);
  const double s2 = kXi * kXi * kDtKick;
  const double n = static_cast<double>(kGrains) * kKicks;
  std::array<long double, 6> s1{}, s2sum{}, s4{};
  std::array<std::vector<double>, 6> hist;
  for (auto& h : hist) h.assign(kBins, 0.0);
  Grains g;
  g.resize(kGrains);
  for (int k = 1; k <= kKicks; ++k) {
    for (Array* a : {&g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz}) a->assign(kGrains, 0.0);
    apply_kick(g, 20240611u, static_cast<std::uint64_t>(k), A, 2);
    const Array* c[6] = {&g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz};
    for (int a = 0; a < 6; ++a)
      for (std::size_t i = 0; i < kGrains; ++i) {
        const double x = (*c[a])[i];
        s1[a] += x;
        s2sum[a] += static_cast<long double>(x) * x;
        s4[a] += static_cast<long double>(x) * x * x * x;
        const int b = std::min(kBins - 1, std::max(0, static_cast<int>(std::floor((x / A + 0.5) * kBins))));
        hist[a][b] += 1.0;
      }
  }
  for (int a = 0; a < 6; ++a) {
    const double mean = static_cast<double>(s1[a] / n), var = static_cast<double>(s2sum[a] / n);
    const double m4 = static_cast<double>(s4[a] / n);
    // Uniform of variance s2: fourth moment 9/5 s2^2, eighth 9 s2^4.
    const double z_mean = mean / std::sqrt(s2 / n);
    const double z_var = (var - s2) / std::sqrt((1.8 - 1.0) * s2 * s2 / n);
    const double z_m4 = (m4 - 1.8 * s2 * s2) / std::sqrt((9.0 - 1.8 * 1.8) * s2 * s2 * s2 * s2 / n);
    double chi2 = 0.0;
    const double expect = n / kBins;
    for (double c : hist[a]) chi2 += (c - expect) * (c - expect) / expect;
    std::printf("  component %d: z(mean) %.2f, z(variance) %.2f, z(4th moment) %.2f, chi2 %.0f (max %.0f)\n",
                a, z_mean, z_var, z_m4, chi2, chi2_max);
    EXPECT_LT(std::abs(z_mean), z_max) << a;
    EXPECT_LT(std::abs(z_var), z_max) << a;
    EXPECT_LT(std::abs(z_m4), z_max) << a;
    EXPECT_LT(chi2, chi2_max) << a;
  }
}
