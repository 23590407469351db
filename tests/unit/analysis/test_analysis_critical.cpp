// Creep: the bracket of the critical force and the fit V = A (F - F_c)^beta, on synthetic V_s(F)
// with a known threshold, exponent and noise (the forces of the phi = 0.465 reduced sweep).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"

using namespace imd::analysis;

namespace {

const std::vector<double> kForces{1, 3, 10, 30, 50, 100, 300, 400, 1000, 1500, 2500};
constexpr double kFc = 40.0, kBeta = 0.6, kA = 0.02;

// V_s at each force: the creep law plus Gaussian noise of se = 0.002 + 3% of V (the size of the
// seed errors at phi = 0.465: 0.0015-0.003 at the stuck forces).
void synthetic(std::mt19937_64& rng, std::vector<double>& V, std::vector<double>& se) {
  std::normal_distribution<double> g(0.0, 1.0);
  V.clear();
  se.clear();
  for (double F : kForces) {
    const double v = creep_model(F, kFc, kA, kBeta);
    const double s = 0.002 + 0.03 * v;
    V.push_back(v + s * g(rng));
    se.push_back(s);
  }
}

}  // namespace

TEST(AnalysisCritical, ModelIsZeroBelowAndAPowerLawAbove) {
  EXPECT_EQ(creep_model(30.0, 40.0, 2.0, 0.5), 0.0);
  EXPECT_EQ(creep_model(40.0, 40.0, 2.0, 0.5), 0.0);
  EXPECT_NEAR(creep_model(140.0, 40.0, 2.0, 0.5), 20.0, 1e-12);
}

TEST(AnalysisCritical, BracketOnHandMadeData) {
  // Stuck at 1, 3, 10, 30; a significantly negative point at 20 (an outlier); moving from 50.
  const std::vector<double> F{1, 3, 10, 20, 30, 50, 100, 300};
  const std::vector<double> V{0.001, -0.002, 0.003, -0.01, 0.0, 0.05, 0.2, 0.6};
  const std::vector<double> se(F.size(), 0.002);
  const CriticalForce c = fit_critical_force(F, V, se);
  EXPECT_TRUE(c.creep);
  EXPECT_EQ(c.F_stuck, 30.0);
  EXPECT_EQ(c.F_moving, 50.0);
  EXPECT_EQ(c.stuck, 4u);
  EXPECT_EQ(c.moving, 3u);
  EXPECT_EQ(c.outliers, 1u);
  EXPECT_LT(c.linear.p_value, 1e-6);  // 0 up to 30, then 0.05 at 50: no straight line through 0
  EXPECT_TRUE(c.fit_ok);              // 3 moving points, 0 dof

  // A moving point below a stuck one does not move the bracket: F_moving starts the last run.
  const std::vector<double> V2{0.001, 0.02, 0.003, 0.0, 0.0, 0.05, 0.2, 0.6};
  const CriticalForce c2 = fit_critical_force(F, V2, se);
  EXPECT_EQ(c2.F_stuck, 30.0);
  EXPECT_EQ(c2.F_moving, 50.0);
  EXPECT_EQ(c2.outliers, 1u);

  // Nothing moves: F_c above the data. Two moving points: a bracket, no fit.
  const std::vector<double> V3(F.size(), 0.0);
  const CriticalForce c3 = fit_critical_force(F, V3, se);
  EXPECT_TRUE(c3.creep);
  EXPECT_TRUE(std::isnan(c3.F_moving));
  EXPECT_EQ(c3.F_stuck, 300.0);
  EXPECT_FALSE(c3.fit_ok);
  const std::vector<double> V4{0, 0, 0, 0, 0, 0, 0.2, 0.6};
  const CriticalForce c4 = fit_critical_force(F, V4, se);
  EXPECT_EQ(c4.F_stuck, 50.0);
  EXPECT_EQ(c4.F_moving, 100.0);
  EXPECT_FALSE(c4.fit_ok);

  // Stokes: the smallest force already moves, so no creep is claimed; nor when the smallest
  // force is lost in the noise but a line through the origin fits all points up to F_moving.
  std::vector<double> Vl;
  for (double f : F) Vl.push_back(0.01 * f);
  const CriticalForce c5 = fit_critical_force(F, Vl, se);
  EXPECT_FALSE(c5.creep);
  EXPECT_EQ(c5.stuck, 0u);
  const std::vector<double> se6(F.size(), 0.006);  // V(1) = 0.01 is 1.7 se: stuck
  const CriticalForce c6 = fit_critical_force(F, Vl, se6);
  EXPECT_EQ(c6.stuck, 1u);
  EXPECT_EQ(c6.F_moving, 3.0);
  EXPECT_GT(c6.linear.p_value, 0.05);
  EXPECT_FALSE(c6.creep);
  EXPECT_THROW(fit_critical_force(F, V, {}), imd::InputError);
}

TEST(AnalysisCritical, ExactDataGiveExactParameters) {
  std::vector<double> V, se;
  for (double F : kForces) V.push_back(creep_model(F, kFc, kA, kBeta)), se.push_back(0.002 + 0.03 * V.back());
  const CriticalForce c = fit_critical_force(kForces, V, se);
  ASSERT_TRUE(c.fit_ok);
  EXPECT_EQ(c.F_stuck, 30.0);
  EXPECT_EQ(c.F_moving, 50.0);
  EXPECT_EQ(c.moving, 7u);
  EXPECT_NEAR(c.F_c.value, kFc, 1e-5);
  EXPECT_NEAR(c.beta.value, kBeta, 1e-7);
  EXPECT_NEAR(c.A.value, kA, 1e-8);
  EXPECT_TRUE(c.F_c_in_bracket);
  EXPECT_LT(c.q.chi2, 1e-12);
}

// 200 noisy sweeps: the 95% intervals of F_c and beta cover the truth at about their rate.
TEST(AnalysisCritical, NoisySweepsRecoverFcAndBetaWithinTheirIntervals) {
  std::mt19937_64 rng(4650);
  constexpr int trials = 200;
  int creep = 0, fit = 0, hit_fc = 0, hit_beta = 0, hit_a = 0, bracket = 0;
  std::vector<double> V, se;
  for (int k = 0; k < trials; ++k) {
    synthetic(rng, V, se);
    const CriticalForce c = fit_critical_force(kForces, V, se);
    bracket += c.F_stuck < kFc && kFc <= c.F_moving;
    if (!c.creep) continue;
    ++creep;
    if (!c.fit_ok) continue;
    ++fit;
    hit_fc += c.F_c.contains(kFc);
    hit_beta += c.beta.contains(kBeta);
    hit_a += c.A.contains(kA);
  }
  std::printf(
      "[coverage] creep found in %d / %d, %d fits; F_c %d, beta %d, A %d covered; bracket holds F_c in %d\n",
      creep, trials, fit, hit_fc, hit_beta, hit_a, bracket);
  // Creep is missed when noise lifts V(30) = 0 above 2 se (2.3%) and a line through the origin
  // then fits the points up to 30 (the linear test has little to reject).
  EXPECT_GE(creep, 0.95 * trials);
  EXPECT_EQ(fit, creep);
  EXPECT_GE(hit_fc, 0.90 * fit);
  EXPECT_LE(hit_fc, 0.99 * fit);
  EXPECT_GE(hit_beta, 0.90 * fit);
  EXPECT_LE(hit_beta, 0.99 * fit);
  EXPECT_GE(hit_a, 0.90 * fit);
  EXPECT_LE(hit_a, 0.99 * fit);
  // V(50) = 0.02 * 10^0.6 = 0.080 is 18 se from zero, so the bracket (30, 50] fails only when
  // the noise lifts V(30) = 0 above 2 se (2.3%): it starts the moving run at 30.
  EXPECT_GE(bracket, 0.95 * trials);
}

// A group in creep gives no point to 1/mu_m(phi): its "linear regime" is stuck points, mu ~ 0.
TEST(AnalysisCritical, CreepGroupsStayOutOfTheDivergence) {
  std::vector<ForceGroup> groups(4);
  const double phis[4] = {0.1, 0.2, 0.3, 0.45};
  for (int i = 0; i < 4; ++i) {
    groups[i].phi = phis[i];
    groups[i].k = 5;
    groups[i].mobility.found = true;
    groups[i].mobility.mu = Estimate{std::pow(0.48 - phis[i], 1.75), 0.01, 0, 1};
  }
  groups[3].mobility.mu = Estimate{1e-6, 1e-3, -2e-3, 2e-3};
  groups[3].critical.creep = true;
  const auto sets = divergence_sets(groups, 0.48);
  ASSERT_EQ(sets.size(), 1u);
  EXPECT_EQ(sets[0].phi.size(), 3u);
  EXPECT_EQ(sets[0].phi.back(), 0.3);
  groups[3].critical.creep = false;
  EXPECT_EQ(divergence_sets(groups, 0.48)[0].phi.size(), 4u);
}
