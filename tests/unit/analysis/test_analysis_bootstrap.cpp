// The bootstrap over seeds of the late-time d_rms exponent on synthetic ensembles with a known
// exponent: random walks (d_rms ~ t^(1/2) exactly in expectation) and particles trapped in a
// harmonic well (d_rms flat at late times, exponent 0). 200 ensembles of 8 seeds each, the size
// of the reduced sweeps, sampled like them (t = 0, 0.5, ..., 100).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"

using namespace imd::analysis;

namespace {

constexpr int kRows = 201;
constexpr double kDt = 0.5;
constexpr int kTrials = 200;

std::vector<double> times() {
  std::vector<double> t(kRows);
  for (int i = 0; i < kRows; ++i) t[i] = kDt * i;
  return t;
}

// dy^2 + dz^2 of `seeds` independent walkers from the origin. Random walk: steps of variance
// 2 D dt per axis, so <r2> = 4 D t. Trapped (tau > 0): Ornstein-Uhlenbeck with relaxation time
// tau and stationary variance D tau per axis, so <r2> = 2 D tau (1 - exp(-2 t / tau)).
std::vector<std::vector<double>> ensemble(std::mt19937_64& rng, int seeds, double D, double tau = 0.0) {
  std::normal_distribution<double> g(0.0, 1.0);
  const double a = tau > 0.0 ? std::exp(-kDt / tau) : 1.0;
  const double s = tau > 0.0 ? std::sqrt(D * tau * (1.0 - a * a)) : std::sqrt(2.0 * D * kDt);
  std::vector<std::vector<double>> r2(seeds, std::vector<double>(kRows, 0.0));
  for (auto& row : r2) {
    double y = 0.0, z = 0.0;
    for (int i = 1; i < kRows; ++i) {
      y = a * y + s * g(rng);
      z = a * z + s * g(rng);
      row[i] = y * y + z * z;
    }
  }
  return r2;
}

std::vector<double> d_rms(const std::vector<std::vector<double>>& r2) {
  std::vector<double> d(kRows, 0.0);
  for (int i = 0; i < kRows; ++i) {
    for (const auto& row : r2) d[i] += row[i];
    d[i] = std::sqrt(d[i] / r2.size());
  }
  return d;
}

struct Tally {
  int pct = 0, exp = 0;
  std::vector<double> width_ratio;  // expanded width / naive regression width
};

Tally run_trials(std::uint64_t seed, int seeds, double tau, double truth, const BootstrapOptions& bo) {
  std::mt19937_64 rng(seed);
  const auto t = times();
  Tally tl;
  for (int k = 0; k < kTrials; ++k) {
    const auto r2 = ensemble(rng, seeds, 0.05, tau);
    const BootstrapExponent b = bootstrap_late_exponent(t, r2, {}, bo);
    EXPECT_TRUE(b.ok);
    tl.pct += b.percentile.contains(truth);
    tl.exp += b.expanded.contains(truth);
    const Motion naive = classify_transverse(t, d_rms(r2));
    tl.width_ratio.push_back((b.expanded.hi - b.expanded.lo) / (naive.exponent.hi - naive.exponent.lo));
  }
  std::sort(tl.width_ratio.begin(), tl.width_ratio.end());
  return tl;
}

}  // namespace

TEST(AnalysisBootstrap, OneSeedAgainOnlyGivesNoInterval) {
  std::mt19937_64 rng(1);
  const auto t = times();
  auto r2 = ensemble(rng, 1, 0.05);
  EXPECT_FALSE(bootstrap_late_exponent(t, r2).ok);
  r2 = ensemble(rng, 8, 0.05);
  r2[3].pop_back();
  EXPECT_THROW(bootstrap_late_exponent(t, r2), imd::InputError);
}

TEST(AnalysisBootstrap, DeterministicAndTheFullEnsembleMatchesTheRegression) {
  std::mt19937_64 rng(2);
  const auto t = times();
  const auto r2 = ensemble(rng, 8, 0.05);
  const BootstrapExponent a = bootstrap_late_exponent(t, r2), b = bootstrap_late_exponent(t, r2);
  EXPECT_EQ(a.percentile.value, b.percentile.value);
  EXPECT_EQ(a.expanded.lo, b.expanded.lo);
  EXPECT_EQ(a.expanded.hi, b.expanded.hi);
  BootstrapOptions other;
  other.rng_seed = 7;
  const BootstrapExponent c = bootstrap_late_exponent(t, r2, {}, other);
  EXPECT_NE(a.percentile.value, c.percentile.value);
  EXPECT_NEAR(a.percentile.value, c.percentile.value, 0.1 * a.percentile.se);  // resampling noise only
  const Motion m = classify_transverse(t, d_rms(r2));
  EXPECT_NEAR(a.full, m.exponent.value, 1e-12);
  EXPECT_EQ(a.t_from, 10.0);  // the last decade of 0.5 .. 100
  EXPECT_EQ(a.points, 181u);
  EXPECT_EQ(a.seeds, 8u);
  EXPECT_EQ(a.resamples, 4000u);
  // The expanded interval contains the percentile one, both around the median.
  EXPECT_LE(a.expanded.lo, a.percentile.lo);
  EXPECT_GE(a.expanded.hi, a.percentile.hi);
  EXPECT_LT(a.percentile.lo, a.percentile.value);
  EXPECT_GT(a.percentile.hi, a.percentile.value);
}

// Random walks: the truth is 1/2. The points along one curve are strongly correlated, so the
// naive regression interval is far too narrow; the bootstrap over seeds is not.
TEST(AnalysisBootstrap, RandomWalksCoverOneHalfAndAreWiderThanTheRegression) {
  BootstrapOptions bo;
  bo.resamples = 2000;
  const Tally tl = run_trials(11, 8, 0.0, 0.5, bo);
  std::printf(
      "[coverage] random walks, 8 seeds: percentile %d / %d, expanded %d / %d; width / naive: median %.1f\n",
      tl.pct, kTrials, tl.exp, kTrials, tl.width_ratio[kTrials / 2]);
  // The expanded interval's coverage, measured over 1000 such ensembles: 0.937 (random walks),
  // 0.937 (trapped), a little below 0.95 with 8 seeds; [0.88, 0.99] is 3 binomial sd for 200.
  EXPECT_GE(tl.exp, 0.88 * kTrials);
  EXPECT_LE(tl.exp, 0.99 * kTrials);
  // The plain percentile interval undercovers with 8 seeds, as its theory says (about 89%;
  // measured 0.884 over 1000).
  EXPECT_GE(tl.pct, 0.80 * kTrials);
  EXPECT_LE(tl.pct, tl.exp);
  EXPECT_GT(tl.width_ratio[kTrials / 10], 3.0);  // 90% of the trials: more than 3x the naive width
}

// Trapped (tau = 1, t from 10): the late d_rms is flat, exponent 0 to 1e-8.
TEST(AnalysisBootstrap, TrappedEnsemblesCoverZeroAndAreClassedTrapped) {
  BootstrapOptions bo;
  bo.resamples = 2000;
  const Tally tl = run_trials(12, 8, 1.0, 0.0, bo);
  std::printf(
      "[coverage] trapped, 8 seeds: percentile %d / %d, expanded %d / %d; width / naive: median %.2f\n",
      tl.pct, kTrials, tl.exp, kTrials, tl.width_ratio[kTrials / 2]);
  EXPECT_GE(tl.exp, 0.88 * kTrials);
  EXPECT_LE(tl.exp, 0.99 * kTrials);
  std::mt19937_64 rng(5);
  const BootstrapExponent b = bootstrap_late_exponent(times(), ensemble(rng, 8, 0.05, 1.0));
  EXPECT_EQ(b.label, "trapped");
  EXPECT_FALSE(b.expanded.contains(0.5));
}
