// Intervals of fits weighted by seed standard errors take the t quantile of the seeds behind them
// (analysis.hpp, "Conventions"): the Welch-Satterthwaite dof of the estimate's combination of the
// points, worked by hand here; and the seed-resampled mobility of a force group covers the truth
// in 93-97% of synthetic 4- and 8-seed ensembles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/analysis/seed_stats.hpp"

using namespace imd::analysis;

namespace {

// scipy.stats.t.ppf(0.975, nu)
constexpr double kT3 = 3.182446305284263, kT7 = 2.3646242510102993;

double width_in_se(const Estimate& e) { return (e.hi - e.lo) / (2.0 * e.se); }

}  // namespace

// Every point with 4 seeds (3 dof) and the seeds shared: the slope and intercept of a weighted
// line take t_3 = 3.18 standard errors, not 1.96; the weighted mean likewise.
TEST(TIntervals, FitOnFourSeedPointsTakesTheirQuantile) {
  const std::vector<double> x{1, 2, 3, 4, 5}, y{2.1, 2.9, 4.2, 4.8, 6.1}, se{0.1, 0.2, 0.1, 0.3, 0.2};
  FitOptions o;
  o.point_dof.assign(x.size(), 3.0);
  o.dof_cap = 3.0;
  const LineFit l = fit_line(x, y, se, o);
  ASSERT_TRUE(l.ok);
  EXPECT_DOUBLE_EQ(l.slope.dof, 3.0);
  EXPECT_NEAR(width_in_se(l.slope), kT3, 1e-9);
  EXPECT_NEAR(width_in_se(l.intercept), kT3, 1e-9);
  const MeanFit m = weighted_mean(y, se, o);
  EXPECT_NEAR(width_in_se(m.mean), kT3, 1e-9);
  // The same fit with known errors (no point dof) keeps the normal quantile.
  const LineFit k = fit_line(x, y, se);
  EXPECT_TRUE(std::isinf(k.slope.dof));
  EXPECT_NEAR(width_in_se(k.slope), 1.959963985, 1e-8);
  EXPECT_DOUBLE_EQ(k.slope.se, l.slope.se);
}

// Two points, independent seed sets of 8 and 4: the line's slope is (y2 - y1)/(x2 - x1), its
// variance parts se1^2 and se2^2 (over dx^2) with 7 and 3 dof: Welch's dof, by hand.
TEST(TIntervals, SlopeOfTwoPointsHasWelchDof) {
  const std::vector<double> x{0, 2}, y{1.0, 2.0}, se{0.1, 0.3};
  FitOptions o;
  o.point_dof = {7.0, 3.0};
  const LineFit l = fit_line(x, y, se, o);
  ASSERT_TRUE(l.ok);
  const double v1 = 0.01, v2 = 0.09;
  const double welch = (v1 + v2) * (v1 + v2) / (v1 * v1 / 7.0 + v2 * v2 / 3.0);
  EXPECT_NEAR(l.slope.dof, welch, 1e-9);
  EXPECT_NEAR(l.slope.se, std::sqrt(v1 + v2) / 2.0, 1e-12);
  EXPECT_NEAR(width_in_se(l.slope), t_quantile_dof(0.95, welch), 1e-9);
  EXPECT_GT(l.slope.dof, 3.0);
  EXPECT_LT(l.slope.dof, 4.0);
}

// The mobility through the origin over F = 1 (8 seeds) and F = 3 (4 seeds): mu = sum w F V /
// sum w F^2, point i's part of its variance w_i F_i^2 / S^2, Satterthwaite over them; a nonlinear
// fit (power law) gets the same dof rule from its Jacobian (here checked to be within its range).
TEST(TIntervals, MobilityTakesTheSatterthwaiteDofOfItsPoints) {
  const std::vector<double> F{1, 3}, V{0.12, 0.37}, se{0.03, 0.05};
  MobilityOptions o;
  o.point_dof = {7.0, 3.0};
  o.dof_cap = 7.0;
  const MobilityFit m = fit_mobility(F, V, se, o);
  ASSERT_TRUE(m.found);
  const double w1 = 1.0 / (0.03 * 0.03), w2 = 9.0 / (0.05 * 0.05), S = w1 + w2;
  const double v1 = w1 / (S * S), v2 = w2 / (S * S);
  const double nu = (v1 + v2) * (v1 + v2) / (v1 * v1 / 7.0 + v2 * v2 / 3.0);
  EXPECT_NEAR(m.mu.dof, nu, 1e-9);
  EXPECT_NEAR(width_in_se(m.mu), t_quantile_dof(0.95, nu), 1e-9);
  const std::vector<double> x{1, 3, 10, 30}, y{1.0, 1.8, 3.1, 5.6}, s{0.05, 0.1, 0.2, 0.3};
  PowerLawFit p = fit_power_law(x, y, s);
  FitOptions po;
  po.point_dof.assign(4, 3.0);
  const PowerLawFit pt = fit_power_law(x, y, s, po);
  // Equal dof at every point: Satterthwaite lies between 3 and 4 x 3 whatever the weights.
  EXPECT_GE(pt.beta.dof, 3.0 - 1e-9);
  EXPECT_LE(pt.beta.dof, 12.0 + 1e-9);
  EXPECT_DOUBLE_EQ(pt.beta.se, p.beta.se);
  EXPECT_NEAR(width_in_se(pt.beta), t_quantile_dof(0.95, pt.beta.dof), 1e-9);
}

namespace {

// A force group at `forces` with `seeds` seeds: V = mu F (1 + a_s + e_sF), a_s the seed's own
// part at every force (its packing), e_sF one point's.
std::vector<RunData> stokes_sweep(std::mt19937_64& rng, std::size_t seeds, double mu,
                                  const std::vector<double>& forces) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> a(seeds);
  for (double& v : a) v = 0.15 * g(rng);
  std::vector<RunData> runs;
  for (double F : forces) {
    RunData r;
    r.phi = 0.1, r.k = 3, r.xi = 1, r.force = F, r.seeds = seeds;
    double sum = 0, sum2 = 0;
    for (std::size_t s = 0; s < seeds; ++s) {
      const double v = mu * F * (1.0 + a[s] + 0.4 * g(rng));
      r.seed_ids.push_back(s), r.seed_V.push_back(v);
      sum += v, sum2 += v * v;
    }
    const double n = double(seeds), m = sum / n;
    r.V_s = m;
    r.V_s_se = std::sqrt((sum2 - n * m * m) / (n - 1.0) / n);
    runs.push_back(r);
  }
  return runs;
}

}  // namespace

// 3000 synthetic ensembles each of 4 seeds (jackknife) and 8 seeds (bootstrap): the 95% interval
// of the mobility, refitted with its weights on every resample, covers mu in 93-97% of those with
// a linear regime. (The fit covariance's t interval covers about 93% here and less over more
// points, about 90% over three at 4 seeds: the weights' own noise is not in it.)
TEST(TIntervals, SeedResampledMobilityCoversInFourAndEightSeedEnsembles) {
  const double mu = 0.12;
  for (std::size_t seeds : {4u, 8u}) {
    std::mt19937_64 rng(1000 + seeds);
    ResampleOptions o;
    o.resamples = 400;
    int cover = 0, trials = 0, fit_cover = 0;
    for (int k = 0; k < 3000; ++k) {
      // Two forces: no crossover fit to resample, so the test stays quick.
      const std::vector<RunData> runs = stokes_sweep(rng, seeds, mu, {1, 3});
      std::vector<ForceGroup> groups = force_groups(runs);
      ASSERT_EQ(groups.size(), 1u);
      ForceGroup& gr = groups[0];
      if (!gr.mobility.found) continue;
      ++trials;
      fit_cover += gr.mobility.mu.contains(mu);
      ASSERT_TRUE(resample_group_fits(gr, o));
      EXPECT_EQ(gr.interval_method, seeds >= 8 ? "seed bootstrap" : "seed jackknife");
      cover += gr.mobility.mu.contains(mu);
    }
    const double c = double(cover) / trials;
    std::printf("mobility, %zu seeds: seed-resampled coverage %.3f, fit covariance (t) %.3f, %d trials\n",
                seeds, c, double(fit_cover) / trials, trials);
    EXPECT_GT(trials, 2600);
    EXPECT_GE(c, 0.93) << seeds;
    EXPECT_LE(c, 0.97) << seeds;
  }
}

// A group whose runs share 8 seeds: every point has 7 dof and the cap is 7, so a fit's
// interval is the t_7 one whatever the weights.
TEST(TIntervals, ForceGroupsPassTheSeedsOfTheirRuns) {
  std::mt19937_64 rng(3);
  const std::vector<RunData> runs = stokes_sweep(rng, 8, 0.12, {1, 3, 10});
  const std::vector<ForceGroup> groups = force_groups(runs);
  ASSERT_EQ(groups.size(), 1u);
  const ForceGroup& g = groups[0];
  ASSERT_TRUE(g.mobility.found);
  EXPECT_DOUBLE_EQ(g.mobility.mu.dof, 7.0);
  EXPECT_NEAR(width_in_se(g.mobility.mu), kT7, 1e-9);
  ASSERT_TRUE(g.fixed.ok);
  EXPECT_DOUBLE_EQ(g.fixed.V_cross.dof, 7.0);
}

// The linear set is chosen with known-error intervals, whatever quantile mu is quoted with. Four
// seeds a point at the phi 0.10 long-box forces (F_cross near 28), with V(30) where the t interval
// of the four-point slope takes in 1 and the normal one does not (the test checks that first): a
// choice made with the t quantile keeps F = 30, whose 1% error then sets mu (0.100 instead of the
// Stokes line's 0.12).
TEST(TIntervals, TheLinearSetDoesNotGrowWithTheQuantile) {
  const std::vector<double> F{1, 3, 10, 30}, V{0.116, 0.371, 1.17, 2.92}, se{0.031, 0.047, 0.17, 0.034};
  FitOptions t;
  t.point_dof = {3.0, 3.0, 3.0, 3.0};
  const PowerLawFit with_t = fit_power_law(F, V, se, t), with_z = fit_power_law(F, V, se, FitOptions{});
  ASSERT_TRUE(with_t.ok && with_z.ok);
  ASSERT_TRUE(with_t.beta.contains(1.0)) << with_t.beta.lo << " " << with_t.beta.hi;
  ASSERT_FALSE(with_z.beta.contains(1.0)) << with_z.beta.lo << " " << with_z.beta.hi;

  MobilityOptions o;
  o.point_dof = t.point_dof;
  const MobilityFit m = fit_mobility(F, V, se, o);
  ASSERT_TRUE(m.found);
  EXPECT_EQ(m.n_linear, 3u);
  EXPECT_DOUBLE_EQ(m.F_max_linear, 10.0);
  EXPECT_NEAR(m.mu.value, 0.12, 0.005);
  EXPECT_GT(m.mu.dof, 3.0);  // quoted with the t quantile of its points
  EXPECT_TRUE(std::isfinite(m.mu.dof));
  // With the errors known throughout, the same set.
  const MobilityFit known = fit_mobility(F, V, se, MobilityOptions{});
  EXPECT_EQ(known.n_linear, 3u);
  EXPECT_DOUBLE_EQ(known.mu.value, m.mu.value);
}
