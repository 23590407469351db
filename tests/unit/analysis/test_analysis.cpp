// The analysis library on synthetic data with known answers: coverage of the 95% intervals over
// repeated trials (fixed seeds), the crossover, the mobility's linear regime, the divergence,
// block averaging of AR(1) noise, steady-state detection, local exponents.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"

using namespace imd::analysis;

namespace {

std::vector<double> logspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = a * std::pow(b / a, i / double(n - 1));
  return v;
}

// Binomial check of a 95% interval's coverage over `trials`: [0.90, 0.99] for 200 trials.
void expect_coverage(int hits, int trials, const char* what, double lo = 0.90, double hi = 0.99) {
  const double c = double(hits) / trials;
  std::printf("[coverage] %s: %d / %d = %.3f\n", what, hits, trials, c);
  EXPECT_GE(c, lo) << what;
  EXPECT_LE(c, hi) << what;
}

}  // namespace

TEST(AnalysisPowerLaw, ExactDataGivesExactParameters) {
  const auto x = logspace(1, 100, 8);
  std::vector<double> y, se;
  for (double v : x) y.push_back(3.0 * std::pow(v, 0.5)), se.push_back(0.01);
  const PowerLawFit f = fit_power_law(x, y, se);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.A.value, 3.0, 1e-8);
  EXPECT_NEAR(f.beta.value, 0.5, 1e-8);
  EXPECT_NEAR(f.q.chi2, 0.0, 1e-10);
  EXPECT_LT(f.A.lo, 3.0);
  EXPECT_GT(f.A.hi, 3.0);
}

TEST(AnalysisPowerLaw, NinetyFivePercentIntervalsCoverOverTwoHundredTrials) {
  std::mt19937_64 rng(20261212);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto x = logspace(1, 1000, 10);
  const double A = 2.0, beta = 0.7;
  int hitA = 0, hitB = 0, hitBoth = 0, pass = 0;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> y, se;
    for (double v : x) {
      const double t = A * std::pow(v, beta), s = 0.05 * t;  // 5% errors
      y.push_back(t + s * g(rng));
      se.push_back(s);
    }
    const PowerLawFit f = fit_power_law(x, y, se);
    ASSERT_TRUE(f.ok);
    hitA += f.A.contains(A);
    hitB += f.beta.contains(beta);
    hitBoth += f.A.contains(A) && f.beta.contains(beta);
    pass += f.q.p_value >= 0.05;
  }
  expect_coverage(hitA, trials, "power law A");
  expect_coverage(hitB, trials, "power law beta");
  expect_coverage(pass, trials, "power law chi2 p >= 0.05");
  EXPECT_GE(double(hitBoth) / trials, 0.85);
}

TEST(AnalysisPowerLaw, UnitWeightsScaleByResidualsWithStudentT) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto x = logspace(1, 10, 12);
  int hit = 0;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> y;
    for (double v : x) y.push_back(1.5 * std::pow(v, 1.2) + 0.2 * g(rng));
    const PowerLawFit f = fit_power_law(x, y, {});
    ASSERT_TRUE(f.ok);
    hit += f.beta.contains(1.2);
  }
  expect_coverage(hit, trials, "power law beta, unknown errors (scaled, t quantile)");
}

TEST(AnalysisPowerLaw, BadInputIsAnError) {
  EXPECT_THROW(fit_power_law({1, 2, 3}, {1, 2}, {}), imd::InputError);
  EXPECT_THROW(fit_power_law({1, 2, 3}, {1, 2, 3}, {1, 0, 1}), imd::InputError);
}

TEST(AnalysisLine, LineAndWeightedMeanCover) {
  std::mt19937_64 rng(23);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::vector<double> x{0.1, 0.2, 0.3, 0.4, 0.45};
  int ha = 0, hb = 0, hm = 0, pm = 0;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> y, c, se;
    for (double v : x) {
      const double s = 0.5 + v;
      y.push_back(3.0 + 40.0 * v + s * g(rng));
      c.push_back(2.0 + s * g(rng));
      se.push_back(s);
    }
    const LineFit l = fit_line(x, y, se);
    ASSERT_TRUE(l.ok);
    ha += l.intercept.contains(3.0);
    hb += l.slope.contains(40.0);
    const MeanFit m = weighted_mean(c, se);
    ASSERT_TRUE(m.ok);
    hm += m.mean.contains(2.0);
    pm += m.q.p_value >= 0.05;
  }
  expect_coverage(ha, trials, "line intercept");
  expect_coverage(hb, trials, "line slope");
  expect_coverage(hm, trials, "weighted mean");
  expect_coverage(pm, trials, "weighted mean constancy p >= 0.05");
}

TEST(AnalysisCrossover, ModelHasTheTwoAsymptotesMeetingAtTheCrossover) {
  const double Fc = 10, Vc = 2;
  EXPECT_NEAR(crossover_model(1e-4, Fc, Vc, 1, 0.5, 2) / (Vc * 1e-4 / Fc), 1.0, 1e-4);
  EXPECT_NEAR(crossover_model(1e6, Fc, Vc, 1, 0.5, 2) / (Vc * std::sqrt(1e6 / Fc)), 1.0, 1e-4);
  EXPECT_NEAR(crossover_model(Fc, Fc, Vc, 1, 0.5, 2), Vc / std::sqrt(2.0), 1e-12);
}

TEST(AnalysisCrossover, RecoversExponentsOneAndOneHalfAndTheCrossover) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto F = logspace(0.1, 1000, 16);
  const double Fc = 10, Vc = 1;
  int h1 = 0, h2 = 0, hF = 0, hV = 0, hFfix = 0, hmu = 0, hc1 = 0;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> V, se;
    for (double f : F) {
      const double t = crossover_model(f, Fc, Vc, 1.0, 0.5, 2.0), s = 0.03 * t;
      V.push_back(t + s * g(rng));
      se.push_back(s);
    }
    const CrossoverFit c = fit_crossover(F, V, se);
    ASSERT_TRUE(c.ok);
    EXPECT_TRUE(c.cross_in_range);
    h1 += c.small_exponent.contains(1.0);
    h2 += c.large_exponent.contains(0.5);
    hF += c.F_cross.contains(Fc);
    hV += c.V_cross.contains(Vc);
    CrossoverOptions o;
    o.fix_exponents = true;
    const CrossoverFit cf = fit_crossover(F, V, se, o);
    ASSERT_TRUE(cf.ok);
    hFfix += cf.F_cross.contains(Fc);
    hmu += cf.small_prefactor.contains(Vc / Fc);
    hc1 += c.small_prefactor.contains(Vc / Fc);
    if (k == 0) {
      EXPECT_NEAR(c.small_exponent.value, 1.0, 0.1);
      EXPECT_NEAR(c.large_exponent.value, 0.5, 0.05);
      EXPECT_NEAR(c.small_prefactor.value, Vc / Fc, 0.3 * Vc / Fc);
      EXPECT_NEAR(c.large_prefactor.value, Vc / std::sqrt(Fc), 0.2 * Vc / std::sqrt(Fc));
      EXPECT_EQ(cf.small_exponent.value, 1.0);
      EXPECT_EQ(cf.small_exponent.se, 0.0);
    }
  }
  expect_coverage(h1, trials, "crossover small-F exponent (1)");
  expect_coverage(h2, trials, "crossover large-F exponent (1/2)");
  expect_coverage(hF, trials, "crossover F_cross");
  expect_coverage(hV, trials, "crossover V_cross");
  expect_coverage(hFfix, trials, "crossover F_cross, exponents fixed");
  expect_coverage(hmu, trials, "crossover mobility Vc/Fc, exponents fixed");
  expect_coverage(hc1, trials, "crossover small-F prefactor, exponents free");
}

TEST(AnalysisMobility, FindsTheLinearRegimeAndItsSlope) {
  // V = mu F up to F1, then b F^(1/2), continuous at F1; 2% errors.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  const auto F = logspace(1, 1000, 13);  // 4 points per decade
  const double mu = 0.05, F1 = 20, b = mu * F1 / std::sqrt(F1);
  std::size_t n_true = 0;
  for (double f : F) n_true += f <= F1;
  int hit = 0, right_size = 0;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> V, se;
    for (double f : F) {
      const double t = f <= F1 ? mu * f : b * std::sqrt(f), s = 0.02 * t;
      V.push_back(t + s * g(rng));
      se.push_back(s);
    }
    const MobilityFit m = fit_mobility(F, V, se);
    ASSERT_TRUE(m.found);
    hit += m.mu.contains(mu);
    right_size += m.n_linear == n_true || m.n_linear == n_true + 1;  // the kink's neighbour may pass
    EXPECT_GE(m.n_linear, 2u);
    EXPECT_LE(m.n_linear, n_true + 2);
  }
  std::printf("[mobility] linear set of %zu points found (or one more) in %d / %d trials\n", n_true,
              right_size, trials);
  EXPECT_GE(right_size, 170);
  // The selection can add a point slightly off the line, so coverage is a little below nominal.
  expect_coverage(hit, trials, "mobility mu_m", 0.85, 0.99);
}

TEST(AnalysisMobility, NoLinearRegimeForCreep) {
  const auto F = logspace(1, 100, 8);
  std::vector<double> V, se;
  for (double f : F) V.push_back(0.01 * f * f), se.push_back(0.01 * 0.01 * f * f);
  const MobilityFit m = fit_mobility(F, V, se);
  EXPECT_FALSE(m.found);
}

TEST(AnalysisDivergence, RecoversGammaAndPhiJ) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  const std::vector<double> phi{0.04, 0.08, 0.12, 0.16, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45};
  const double C = 2.0, gamma = 1.75, pj = 0.48;
  int hg = 0, hp = 0, hgfix = 0, hC = 0;
  const int trials = 200;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> y, se;
    for (double p : phi) {
      const double t = C * std::pow(pj - p, -gamma), s = 0.03 * t;
      y.push_back(t + s * g(rng));
      se.push_back(s);
    }
    const DivergenceFit f = fit_divergence(phi, y, se);
    ASSERT_TRUE(f.ok);
    EXPECT_FALSE(f.phi_J_fixed);
    hg += f.gamma.contains(gamma);
    hp += f.phi_J.contains(pj);
    const DivergenceFit x = fit_divergence(phi, y, se, 0.48);
    ASSERT_TRUE(x.ok);
    EXPECT_TRUE(x.phi_J_fixed);
    EXPECT_EQ(x.phi_J.value, 0.48);
    hgfix += x.gamma.contains(gamma);
    hC += x.C.contains(C);
  }
  expect_coverage(hg, trials, "divergence gamma (phi_J free)");
  expect_coverage(hp, trials, "divergence phi_J (free)");
  expect_coverage(hgfix, trials, "divergence gamma (phi_J fixed at 0.48)");
  expect_coverage(hC, trials, "divergence C (phi_J fixed)");
  EXPECT_THROW(fit_divergence(phi, std::vector<double>(phi.size(), 1.0), {}, 0.45), imd::InputError);
}

TEST(AnalysisBlockAverage, IndependentSamplesGiveTheNaiveError) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> x(1 << 14);
  for (double& v : x) v = g(rng);
  const BlockAverage b = block_average(x);
  EXPECT_NEAR(b.se / b.se_naive, 1.0, 0.2);
  EXPECT_NEAR(b.se, 1.0 / std::sqrt(double(x.size())), 0.2 / std::sqrt(double(x.size())));
}

TEST(AnalysisBlockAverage, AR1ErrorCloseToTheTrueOne) {
  // x_i = rho x_{i-1} + e_i: the error of the mean is sqrt(var/n (1+rho)/(1-rho)) for large n.
  const double rho = 0.9;
  const std::size_t n = 1 << 15;
  const double var = 1.0 / (1.0 - rho * rho);
  const double truth = std::sqrt(var / n * (1 + rho) / (1 - rho));
  std::mt19937_64 rng(42);
  std::normal_distribution<double> g(0.0, 1.0);
  const int trials = 200;
  double sum_se = 0, sum_m2 = 0;
  int hit = 0;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> x(n);
    double v = g(rng) * std::sqrt(var);
    for (auto& xi : x) xi = v = rho * v + g(rng);
    const BlockAverage b = block_average(x);
    EXPECT_GT(b.se, 3.0 * b.se_naive);
    EXPECT_NEAR(b.se / truth, 1.0, 0.3);
    sum_se += b.se;
    sum_m2 += b.mean * b.mean;
    hit += std::abs(b.mean) <= 1.96 * b.se;
  }
  const double mean_se = sum_se / trials, rms = std::sqrt(sum_m2 / trials);
  std::printf(
      "[block] AR(1) rho 0.9: true se %.4g, mean block se %.4g, rms of means %.4g, tau_int true %.3g\n",
      truth, mean_se, rms, 0.5 * (1 + rho) / (1 - rho));
  EXPECT_NEAR(mean_se / truth, 1.0, 0.1);
  EXPECT_NEAR(rms / truth, 1.0, 0.2);
  expect_coverage(hit, trials, "block-averaged 95% interval of an AR(1) mean (normal quantile)", 0.88, 0.99);
}

TEST(AnalysisSteadyState, StartsAfterTheTransientAndAveragesTheRest) {
  // V = 1 + 2 exp(-t/tau) + AR(1) noise (correlation time ~ 5 samples), tau = 5, t in [0, 200].
  const double tau = 5.0, dt = 0.5, rho = 0.8, sig = 0.05;
  std::mt19937_64 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  int hit = 0, found = 0;
  const int trials = 200;
  double tmin = INFINITY, tmax = 0;
  std::vector<double> starts;
  for (int k = 0; k < trials; ++k) {
    std::vector<double> t, V;
    double e = 0;
    for (int i = 0; i <= 400; ++i) {
      e = rho * e + sig * std::sqrt(1 - rho * rho) * g(rng);
      t.push_back(i * dt);
      V.push_back(1.0 + 2.0 * std::exp(-i * dt / tau) + e);
    }
    const SteadyState s = detect_steady_state(t, V);
    if (!s.found) continue;
    ++found;
    tmin = std::min(tmin, s.t_start);
    tmax = std::max(tmax, s.t_start);
    // The transient is below one noise sigma (0.05) from t = 18 and below its error of the mean later.
    EXPECT_GT(s.t_start, 2.0 * tau);
    starts.push_back(s.t_start);
    EXPECT_GE(s.t_start, s.t_mser);
    hit += s.mean.contains(1.0);
  }
  std::printf("[steady] t_s in [%.3g, %.3g] for tau = %.3g; found %d / %d\n", tmin, tmax, tau, found, trials);
  EXPECT_EQ(found, trials);
  // A false rejection of the window test (about 5% per candidate) can delay t_s: bound the bulk.
  std::sort(starts.begin(), starts.end());
  const double median = starts[starts.size() / 2], q95 = starts[starts.size() * 95 / 100];
  std::printf("[steady] t_s median %.3g, 95th percentile %.3g\n", median, q95);
  EXPECT_GT(median, 3.0 * tau);
  EXPECT_LT(median, 40.0);
  EXPECT_LT(q95, 60.0);
  expect_coverage(hit, trials, "steady mean 95% interval", 0.88, 0.99);
}

TEST(AnalysisSteadyState, StationarySeriesStartsAtOnceAndDriftIsRejected) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<double> t, V, W;
  for (int i = 0; i < 400; ++i) {
    t.push_back(i);
    V.push_back(3.0 + 0.1 * g(rng));
    W.push_back(0.01 * i + 0.1 * g(rng));  // a steady drift: never stationary
  }
  const SteadyState s = detect_steady_state(t, V);
  ASSERT_TRUE(s.found);
  EXPECT_LT(s.t_start, 100.0);
  EXPECT_TRUE(s.mean.contains(3.0));
  EXPECT_FALSE(detect_steady_state(t, W).found);
  EXPECT_FALSE(detect_steady_state({1, 2, 3}, {1, 2, 3}).found);
}

TEST(AnalysisLocalExponent, SqrtGivesOneHalfAndClasses) {
  std::vector<double> t, d, c, b, mixed;
  for (int i = 0; i <= 2000; ++i) {
    const double x = 0.1 * i;
    t.push_back(x);
    d.push_back(std::sqrt(x));
    c.push_back(2.0 + 1e-3 * std::sin(x));
    b.push_back(3.0 * x);
    mixed.push_back(x < 1 ? x : std::sqrt(x));  // ballistic, then diffusive
  }
  const auto le = local_exponents(t, d);
  ASSERT_GE(le.size(), 8u);  // 0.1 .. 200 is 3.3 decades, 4 windows each (the first are sparse)
  for (const auto& e : le) {
    EXPECT_NEAR(e.exponent, 0.5, 1e-9) << "at t = " << e.t;
    EXPECT_GE(e.n, 3u);
  }
  EXPECT_EQ(classify_transverse(t, d).label, "diffusive");
  EXPECT_NEAR(classify_transverse(t, d).exponent.value, 0.5, 1e-9);
  EXPECT_EQ(classify_transverse(t, c).label, "trapped");
  EXPECT_EQ(classify_transverse(t, b).label, "superdiffusive");
  EXPECT_EQ(classify_transverse(t, mixed).label, "diffusive");
  const auto lm = local_exponents(t, mixed);
  EXPECT_NEAR(lm.front().exponent, 1.0, 1e-9);
  EXPECT_NEAR(lm.back().exponent, 0.5, 1e-9);
  EXPECT_EQ(classify_exponent(0.25), "subdiffusive");
  EXPECT_EQ(classify_exponent(kNaN), "undetermined");
}
