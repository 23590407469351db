// The counter-based random numbers and the heating kicks (rng.hpp, noise.hpp).
//
// Statistical assertions use fixed seeds, so the test is deterministic; each threshold is set so
// that a correct implementation fed an arbitrary seed would fail that one assertion with
// probability kAlpha = 1e-6 (about 150 such assertions here: family-wise rate ~1.5e-4).
#include <gsl/gsl_cdf.h>
#include <gtest/gtest.h>

#include <Random123/philox.h>
#include <Random123/uniform.hpp>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "intrudermd/noise/noise.hpp"
#include "intrudermd/base/particles.hpp"
#include "intrudermd/base/rng.hpp"

namespace {

using imd::Grains;
using imd::RngPurpose;
using Words = std::array<std::uint32_t, 4>;

constexpr double kAlpha = 1e-6;
// Two-sided normal quantile for kAlpha.
const double kZ = gsl_cdf_ugaussian_Qinv(0.5 * kAlpha);
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kUnit = 0.5 * kEps;  // unit round-off

Words philox(const Words& c, std::uint32_t k0, std::uint32_t k1) {
  using G = r123::Philox4x32;
  const G::ctr_type ctr = {{c[0], c[1], c[2], c[3]}};
  const G::key_type key = {{k0, k1}};
  const G::ctr_type r = G()(ctr, key);
  return {r[0], r[1], r[2], r[3]};
}

// The six per-particle components, in the order v_x, v_y, v_z, w_x, w_y, w_z.
std::array<imd::Array*, 6> components(Grains& g) { return {&g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz}; }
std::array<const imd::Array*, 6> components(const Grains& g) {
  return {&g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz};
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// A deterministic, non-random starting velocity field of order one (distinct for every
// component), to show that a kick adds to whatever is there.
void set_pattern(Grains& g) {
  auto c = components(g);
  for (std::size_t i = 0; i < g.size(); ++i)
    for (int a = 0; a < 6; ++a)
      (*c[a])[i] = 0.8 * std::sin(0.37 * static_cast<double>(i) + 1.1 * a) + 0.05 * a;
}

// sqrt(N) times the sample correlation of two zero-mean series is N(0, 1) when they are
// independent (the normalisation uses the known zero mean).
double correlation_z(const std::vector<double>& x, const std::vector<double>& y) {
  long double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += static_cast<long double>(x[i]) * y[i];
    sxx += static_cast<long double>(x[i]) * x[i];
    syy += static_cast<long double>(y[i]) * y[i];
  }
  return static_cast<double>(sxy / std::sqrt(sxx * syy) * std::sqrt(static_cast<long double>(x.size())));
}

// ---------------------------------------------------------------------------------------------
// Philox4x32-10

TEST(Philox, KnownAnswerVectors) {
  // The Random123 distribution's kat_vectors for philox4x32 with 10 rounds.
  EXPECT_EQ(philox({0, 0, 0, 0}, 0, 0), (Words{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}));
  EXPECT_EQ(philox({0xffffffff, 0xffffffff, 0xffffffff, 0xffffffff}, 0xffffffff, 0xffffffff),
            (Words{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}));
  EXPECT_EQ(philox({0x243f6a88, 0x85a308d3, 0x13198a2e, 0x03707344}, 0xa4093822, 0x299f31d0),
            (Words{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}));
}

TEST(Philox, WordsFollowTheDocumentedLayout) {
  // key = {seed, id}, counter = {draw, purpose, counter low, counter high}. The third vector has
  // six distinct words, so any swapped or dropped word changes the answer.
  EXPECT_EQ(imd::philox_words(0xa4093822, 0x299f31d0, static_cast<RngPurpose>(0x85a308d3),
                              (std::uint64_t{0x03707344} << 32) | 0x13198a2e, 0x243f6a88),
            (Words{0xd16cfe09, 0x94fdcceb, 0x5001e420, 0x24126ea1}));
  EXPECT_EQ(imd::philox_words(0, 0, static_cast<RngPurpose>(0), 0, 0),
            (Words{0x6627e8d5, 0xe169c58d, 0xbc57ac4c, 0x9b00dbd8}));
  EXPECT_EQ(imd::philox_words(0xffffffff, 0xffffffff, static_cast<RngPurpose>(0xffffffff), ~std::uint64_t{0},
                              0xffffffff),
            (Words{0x408f276d, 0x41c83b0e, 0xa20bc7c6, 0x6d5451fd}));
  // And for the real purposes, over a spread of arguments.
  for (const RngPurpose p : {RngPurpose::Placement, RngPurpose::InitialVelocity, RngPurpose::AngularVelocity,
                             RngPurpose::Kick, RngPurpose::Seed})
    for (const std::uint64_t counter :
         {std::uint64_t{0}, std::uint64_t{7}, std::uint64_t{1} << 32, (std::uint64_t{5} << 32) | 0x9e3779b9})
      for (const std::uint32_t draw : {0u, 1u, 12345u}) {
        const std::uint32_t seed = 17, id = 123456;
        EXPECT_EQ(imd::philox_words(seed, id, p, counter, draw),
                  philox({draw, static_cast<std::uint32_t>(p), static_cast<std::uint32_t>(counter),
                          static_cast<std::uint32_t>(counter >> 32)},
                         seed, id));
      }
}

TEST(Philox, PurposesAreDistinct) {
  // Two purposes sharing a value would reuse the same random numbers for two uses.
  const std::vector<std::uint32_t> v = {static_cast<std::uint32_t>(RngPurpose::Placement),
                                        static_cast<std::uint32_t>(RngPurpose::InitialVelocity),
                                        static_cast<std::uint32_t>(RngPurpose::AngularVelocity),
                                        static_cast<std::uint32_t>(RngPurpose::Kick),
                                        static_cast<std::uint32_t>(RngPurpose::Seed)};
  for (std::size_t a = 0; a < v.size(); ++a)
    for (std::size_t b = a + 1; b < v.size(); ++b) EXPECT_NE(v[a], v[b]);
}

TEST(Uniforms, ExactMapFromWordsIntoTheClosedInterval) {
  // u01(w) = (w + 1/2) 2^-32 exactly in double, so the symmetric uniforms are the midpoints of
  // 2^32 equal bins of [-1/2, 1/2]: never outside it, never exactly at an end.
  EXPECT_EQ(r123::u01<double>(std::uint32_t{0}) - 0.5, -0.5 + std::ldexp(1.0, -33));
  EXPECT_EQ(r123::u01<double>(std::uint32_t{0xffffffff}) - 0.5, 0.5 - std::ldexp(1.0, -33));
  for (std::uint32_t id = 0; id < 1000; ++id) {
    const Words w = imd::philox_words(3, id, RngPurpose::Kick, 11, 1);
    const auto u = imd::uniform_symmetric4(3, id, RngPurpose::Kick, 11, 1);
    const auto p = imd::uniform4(3, id, RngPurpose::Kick, 11, 1);
    for (int a = 0; a < 4; ++a) {
      EXPECT_EQ(u[a], std::ldexp(static_cast<double>(w[a]) + 0.5, -32) - 0.5);
      EXPECT_EQ(p[a], std::ldexp(static_cast<double>(w[a]) + 0.5, -32));
      EXPECT_GE(u[a], -0.5);
      EXPECT_LE(u[a], 0.5);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Kick statistics

constexpr double kXi = 0.7, kDtKick = 0.1;
constexpr std::uint32_t kSeed = 20240611;

TEST(Kick, AmplitudeGivesVarianceXiSquaredDtKick) {
  // A uniform on [-1/2, 1/2] has variance 1/12; the amplitude sqrt(12 xi^2 dt_k) must give
  // xi^2 dt_k. Three rounded operations: relative error <= 4 u.
  for (const double xi : {0.1, 0.7, 1.0, 3.0})
    for (const double dtk : {0.01, 0.1, 1.0}) {
      const double A = imd::kick_amplitude(xi, dtk);
      EXPECT_NEAR(A * A / 12.0, xi * xi * dtk, 8 * kUnit * xi * xi * dtk);
    }
}

// Grains at rest take K successive kicks. After k kicks each component is a sum of k independent
// uniforms of variance s2 = xi^2 dt_k (excess kurtosis -6/5): mean 0, variance k s2, and the
// sample mean square has variance (2 k^2 - 6/5 k) s2^2 / N.
TEST(Kick, FromRestMeanZeroVarianceGrowsLinearly) {
  const std::size_t N = std::size_t{1} << 18;
  const int K = 4;
  const double A = imd::kick_amplitude(kXi, kDtKick);
  const double s2 = kXi * kXi * kDtKick;
  Grains g;
  g.resize(N);
  for (int k = 1; k <= K; ++k) {
    imd::apply_kick(g, kSeed, static_cast<std::uint64_t>(k), A, 2);
    const auto c = components(g);
    for (int a = 0; a < 6; ++a) {
      long double s = 0, q = 0;
      for (std::size_t i = 0; i < N; ++i) {
        s += (*c[a])[i];
        q += static_cast<long double>((*c[a])[i]) * (*c[a])[i];
      }
      const double mean = static_cast<double>(s / N), msq = static_cast<double>(q / N);
      const double z_mean = mean / std::sqrt(k * s2 / N);
      const double z_var = (msq - k * s2) / std::sqrt((2.0 * k * k - 1.2 * k) * s2 * s2 / N);
      EXPECT_LT(std::abs(z_mean), kZ) << "kick " << k << " component " << a << " mean " << mean;
      EXPECT_LT(std::abs(z_var), kZ) << "kick " << k << " component " << a << " <x^2> " << msq << " expected "
                                     << k * s2;
    }
  }
}

TEST(Kick, UniformsFillExactlyTheIntervalAndAreFlat) {
  const std::size_t N = std::size_t{1} << 18;
  const double A = imd::kick_amplitude(kXi, kDtKick);
  Grains g;
  g.resize(N);
  imd::apply_kick(g, kSeed, 1, A, 2);
  const int bins = 64;
  // Probability that a flat histogram's chi-square exceeds this: kAlpha.
  const double chi2_max = gsl_cdf_chisq_Qinv(kAlpha, bins - 1);
  const auto c = components(g);
  for (int a = 0; a < 6; ++a) {
    std::vector<double> count(bins, 0.0);
    double lo = 0.0, hi = 0.0;
    for (std::size_t i = 0; i < N; ++i) {
      const double u = (*c[a])[i] / A;
      lo = std::min(lo, u);
      hi = std::max(hi, u);
      const int b = std::min(bins - 1, std::max(0, static_cast<int>(std::floor((u + 0.5) * bins))));
      count[b] += 1.0;
    }
    // Dividing by A can round by one unit: |u| <= (1/2)(1 + 2u).
    EXPECT_GE(lo, -0.5 * (1 + 2 * kUnit)) << "component " << a;
    EXPECT_LE(hi, 0.5 * (1 + 2 * kUnit)) << "component " << a;
    // The extremes of N flat draws reach within 1e-4 of the ends unless (1 - 1e-4)^N ~ e^-26
    // strikes: this fails for a narrower interval (e.g. [-1/4, 1/4]).
    EXPECT_LT(lo, -0.5 + 1e-4) << "component " << a;
    EXPECT_GT(hi, 0.5 - 1e-4) << "component " << a;
    double chi2 = 0.0;
    const double expect = static_cast<double>(N) / bins;
    for (double n : count) chi2 += (n - expect) * (n - expect) / expect;
    EXPECT_LT(chi2, chi2_max) << "component " << a;
  }
}

// Correlations among the increments: between the six components of one particle, between
// neighbouring ids, between successive kicks and between two seeds.
TEST(Kick, IncrementsAreUncorrelated) {
  const std::size_t N = std::size_t{1} << 18;
  const int K = 3;
  const double A = imd::kick_amplitude(kXi, kDtKick);
  auto increments = [&](std::uint32_t seed, std::uint64_t kick) {
    Grains g;
    g.resize(N);
    imd::apply_kick(g, seed, kick, A, 2);
    std::array<std::vector<double>, 6> out;
    const auto c = components(g);
    for (int a = 0; a < 6; ++a) out[a].assign(c[a]->begin(), c[a]->end());
    return out;
  };
  std::vector<std::array<std::vector<double>, 6>> inc;
  for (int k = 1; k <= K; ++k) inc.push_back(increments(kSeed, static_cast<std::uint64_t>(k)));

  for (int k = 0; k < K; ++k)
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b)
        EXPECT_LT(std::abs(correlation_z(inc[k][a], inc[k][b])), kZ)
            << "components " << a << ", " << b << " of kick " << k + 1;

  for (int k = 0; k + 1 < K; ++k)
    for (int a = 0; a < 6; ++a)
      EXPECT_LT(std::abs(correlation_z(inc[k][a], inc[k + 1][a])), kZ)
          << "component " << a << ", kicks " << k + 1 << " and " << k + 2;

  // Ids i and i+1 (grains resized in order, so storage index = id). The overlapping products
  // x_i x_{i+1} are uncorrelated with equal variance, so the same N(0, 1) limit holds.
  for (int a = 0; a < 6; ++a) {
    std::vector<double> x(inc[0][a].begin(), inc[0][a].end() - 1), y(inc[0][a].begin() + 1, inc[0][a].end());
    EXPECT_LT(std::abs(correlation_z(x, y)), kZ) << "component " << a << ", neighbouring ids";
  }

  const auto other = increments(kSeed + 1, 1);
  for (int a = 0; a < 6; ++a)
    EXPECT_LT(std::abs(correlation_z(inc[0][a], other[a])), kZ) << "component " << a << ", two seeds";
}

// From a non-random, non-zero start: the kick adds the same increment as from rest (to
// round-off), so the mean change is 0 and <v'^2 - v^2> = s2, whatever v was.
TEST(Kick, AddsToExistingVelocities) {
  const std::size_t N = std::size_t{1} << 18;
  const double A = imd::kick_amplitude(kXi, kDtKick);
  const double s2 = kXi * kXi * kDtKick;
  Grains rest, moving;
  rest.resize(N);
  moving.resize(N);
  set_pattern(moving);
  const Grains before = moving;
  imd::apply_kick(rest, kSeed, 9, A, 2);
  imd::apply_kick(moving, kSeed, 9, A, 2);
  const auto d = components(rest);
  const auto v1 = components(moving);
  const auto v0 = components(before);
  for (int a = 0; a < 6; ++a) {
    long double sum_dv = 0, sum_de = 0, var_de = 0;
    double worst = 0.0;
    for (std::size_t i = 0; i < N; ++i) {
      const double x0 = (*v0[a])[i], x1 = (*v1[a])[i], di = (*d[a])[i];
      // x1 = fl(x0 + d) and one more rounding in the subtraction: |error| <= u(|x0| + 2|d|).
      worst =
          std::max(worst, std::abs((x1 - x0) - di) / (kUnit * (std::abs(x0) + 2 * std::abs(di)) + 1e-300));
      sum_dv += x1 - x0;
      sum_de += static_cast<long double>(x1) * x1 - static_cast<long double>(x0) * x0;
      // Var(2 x0 d + d^2) = 4 x0^2 s2 + (4/5) s2^2 (the third moment of d vanishes).
      var_de += 4.0L * x0 * x0 * s2 + 0.8L * s2 * s2;
    }
    EXPECT_LE(worst, 1.0) << "component " << a << ": increment depends on the velocity";
    const double z_mean = static_cast<double>(sum_dv / N) / std::sqrt(s2 / N);
    const double z_var = static_cast<double>((sum_de - N * static_cast<long double>(s2)) / std::sqrt(var_de));
    EXPECT_LT(std::abs(z_mean), kZ) << "component " << a;
    EXPECT_LT(std::abs(z_var), kZ) << "component " << a;
  }
}

// The returned energy is the kinetic energy change of the stored velocities. The code sums
// m d (v + d/2) in per-thread order; against the exact (long double) sum of the stored
// m/2 (v'^2 - v^2) the differences are: v' = fl(v + d) moves each term by <= u m v'^2; each
// term has <= 3 roundings; recursive summation of n terms errs by <= (n - 1) u sum |t_i|.
TEST(Kick, ReturnedEnergyIsTheKineticEnergyChange) {
  const std::size_t N = 50001;
  const double A = imd::kick_amplitude(kXi, kDtKick);
  for (const bool start_moving : {false, true})
    for (const int threads : {1, 2}) {
      Grains g;
      g.resize(N);
      g.mass = 2.0;  // not 1, so a missing mass factor shows
      g.inertia = 0.3;
      if (start_moving) set_pattern(g);
      const Grains before = g;
      Grains d;  // the increments alone
      d.resize(N);
      imd::apply_kick(d, kSeed, 4, A, 1);
      const imd::KickEnergy e = imd::apply_kick(g, kSeed, 4, A, threads);
      const auto v1 = components(g);
      const auto v0 = components(before);
      const auto dd = components(d);
      for (const int part : {0, 1}) {
        const double m = part == 0 ? g.mass : g.inertia;
        long double exact = 0, abs_terms = 0, sq = 0;
        for (int a = 3 * part; a < 3 * part + 3; ++a)
          for (std::size_t i = 0; i < N; ++i) {
            const double x0 = (*v0[a])[i], x1 = (*v1[a])[i], di = (*dd[a])[i];
            exact += 0.5L * m * (static_cast<long double>(x1) * x1 - static_cast<long double>(x0) * x0);
            abs_terms += m * std::abs(di * (x0 + 0.5 * di));
            sq += m * static_cast<long double>(x1) * x1;
          }
        const double got = part == 0 ? e.translational : e.rotational;
        // Per particle 3 products and ~6 roundings, then N per-particle terms summed.
        const double tol = static_cast<double>(kUnit * sq + (N + 8) * kUnit * abs_terms);
        EXPECT_NEAR(got, static_cast<double>(exact), tol)
            << (part == 0 ? "translational" : "rotational") << ", moving start " << start_moving
            << ", threads " << threads;
      }
    }
}

// ---------------------------------------------------------------------------------------------
// Independence of thread count and storage order (bitwise)

TEST(Kick, BitIdenticalForOneAndTwoThreads) {
  const std::size_t N = 10007;  // prime: the two chunks differ in length
  const double A = imd::kick_amplitude(1.0, 0.1);
  Grains g1, g2;
  g1.resize(N);
  set_pattern(g1);
  g2 = g1;
  for (std::uint64_t k = 1; k <= 3; ++k) {
    // Energies are sums in a thread-count-dependent order, so they agree only to the round-off
    // of a sum, 2 (N + 8) u sum |t_i|, with |t_i| = m |d (v + d/2)| <= m (A/2)(|v| + A/4).
    const auto c = components(g1);
    double bound_t = 0.0, bound_r = 0.0;
    for (int a = 0; a < 6; ++a)
      for (std::size_t i = 0; i < N; ++i)
        (a < 3 ? bound_t : bound_r) += 0.5 * A * (std::abs((*c[a])[i]) + 0.25 * A);
    const imd::KickEnergy e1 = imd::apply_kick(g1, kSeed, k, A, 1);
    const imd::KickEnergy e2 = imd::apply_kick(g2, kSeed, k, A, 2);
    EXPECT_NEAR(e1.translational, e2.translational, 2 * (N + 8) * kUnit * g1.mass * bound_t);
    EXPECT_NEAR(e1.rotational, e2.rotational, 2 * (N + 8) * kUnit * g1.inertia * bound_r);
  }
  const auto c1 = components(g1);
  const auto c2 = components(g2);
  std::size_t differ = 0;
  for (int a = 0; a < 6; ++a)
    for (std::size_t i = 0; i < N; ++i) differ += !same_bits((*c1[a])[i], (*c2[a])[i]);
  EXPECT_EQ(differ, 0u);
}

TEST(Kick, BitIdenticalByIdForShuffledStorage) {
  const std::size_t N = 10007;
  const double A = imd::kick_amplitude(1.0, 0.1);
  Grains ordered;
  ordered.resize(N);
  set_pattern(ordered);
  Grains shuffled = ordered;
  // Fisher-Yates with a fixed splitmix64 stream: a reproducible random permutation.
  std::vector<std::uint32_t> order(N);
  for (std::size_t i = 0; i < N; ++i) order[i] = static_cast<std::uint32_t>(i);
  std::uint64_t state = 0x1234567;
  auto next = [&]() {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  };
  for (std::size_t i = N - 1; i > 0; --i) std::swap(order[i], order[next() % (i + 1)]);
  shuffled.permute(order);
  ASSERT_NE(shuffled.id[0], ordered.id[0]);
  for (std::uint64_t k = 1; k <= 3; ++k) {
    imd::apply_kick(ordered, kSeed, k, A, 2);
    imd::apply_kick(shuffled, kSeed, k, A, 2);
  }
  const auto c1 = components(ordered);
  const auto c2 = components(shuffled);
  std::size_t differ = 0;
  for (std::size_t s = 0; s < N; ++s) {
    const std::uint32_t i = shuffled.id[s];
    ASSERT_EQ(ordered.id[i], i);
    for (int a = 0; a < 6; ++a) differ += !same_bits((*c1[a])[i], (*c2[a])[s]);
  }
  EXPECT_EQ(differ, 0u);
}

}  // namespace
