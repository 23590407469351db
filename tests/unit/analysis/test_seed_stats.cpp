// Statistics over seeds against known answers: Student t quantiles, the jackknife and bootstrap of
// a mean, the coverage of seed-resampled intervals on synthetic sweeps whose seeds are correlated
// across forces, the crossover definitions on exact laws, the joint (phi_J, gamma) region against
// a brute-force delta chi2, and the multi-origin displacement of random walks and caged walkers.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <map>
#include <random>

#include "intrudermd/analysis/seed_stats.hpp"

using namespace imd::analysis;

namespace {

const std::vector<double> kForces{1, 3, 10, 30, 100, 300, 1000, 2500};
constexpr double kFc = 40.0, kVc = 5.0;

// A sweep of `seeds` seeds at kForces: V = law(F) (1 + a_s + b_s ln(F/Fc) + e_sF). a_s and b_s
// belong to the seed at every force (its packing and noise stream), e_sF to one point only.
SeedBlocks sweep(std::mt19937_64& rng, std::size_t seeds, double sa, double sb, double se) {
  std::normal_distribution<double> g(0.0, 1.0);
  SeedBlocks b;
  b.columns = kForces.size();
  for (std::size_t s = 0; s < seeds; ++s) {
    const double a = sa * g(rng), c = sb * g(rng);
    std::vector<double> row;
    for (double F : kForces)
      row.push_back(crossover_model(F, kFc, kVc, 1.0, 0.5, 2.0) *
                    (1.0 + a + c * std::log(F / kFc) + se * g(rng)));
    b.ids.push_back(s);
    b.values.push_back(row);
  }
  return b;
}

std::vector<std::size_t> everyone(const SeedBlocks& b) {
  std::vector<std::size_t> all(b.ids.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  return all;
}

// The local slope between the two largest forces: its truth from the law.
double top_slope(const std::vector<double>& m) {
  const std::size_t n = m.size();
  return std::log(m[n - 1] / m[n - 2]) / std::log(kForces[n - 1] / kForces[n - 2]);
}
double true_top_slope() {
  const double a = crossover_model(1000, kFc, kVc, 1, 0.5, 2), b = crossover_model(2500, kFc, kVc, 1, 0.5, 2);
  return std::log(b / a) / std::log(2.5);
}

// A run directory of `seeds` seeds at force F with V_s = law(F) (1 + 1% independent noise per
// seed): summary.json, a flat ensemble.csv and seeds.csv, as analyze reads them.
std::string write_seeded_run(const std::filesystem::path& root, double phi, double F, double Fc, double s,
                             std::size_t seeds, std::mt19937_64& rng) {
  namespace fs = std::filesystem;
  std::normal_distribution<double> g(0.0, 1.0);
  const double law = crossover_model(F, Fc, kVc, 1.0, 0.5, s);
  std::vector<double> v;
  double m = 0.0, m2 = 0.0;
  for (std::size_t i = 0; i < seeds; ++i) v.push_back(law * (1.0 + 0.01 * g(rng))), m += v.back();
  m /= double(seeds);
  for (double x : v) m2 += (x - m) * (x - m);
  const double se = std::sqrt(m2 / double(seeds - 1) / double(seeds));
  const fs::path d = root / ("phi" + std::to_string(phi) + "_F" + std::to_string(F));
  fs::create_directories(d);
  std::ofstream(d / "run.json") << "{}\n";
  std::ofstream(d / "summary.json") << nlohmann::json{
      {"phi", phi},
      {"force", F},
      {"V_s", m},
      {"V_s_se", se},
      {"seeds", seeds},
      {"intruder_k", 3},
      {"box", {120, 15, 15}},
      {"steady_window", {20, 60}}}.dump();
  std::ofstream e(d / "ensemble.csv");
  e << "t,V_mean,V_se,d_rms,d_rms_se\n";
  for (int i = 0; i <= 60; ++i) e << i << "," << m << "," << se << "," << 0.1 * i << ",0.01\n";
  std::ofstream c(d / "seeds.csv");
  c << "seed,V_s\n";
  for (std::size_t i = 0; i < seeds; ++i) c << i << "," << v[i] << "\n";
  return d.string();
}

}  // namespace

TEST(SeedStats, StudentQuantilesForTheNumberOfSeeds) {
  EXPECT_NEAR(t_quantile(0.95, 4), 3.182446, 1e-5);  // 3 dof
  EXPECT_NEAR(t_quantile(0.95, 8), 2.364624, 1e-5);
  EXPECT_NEAR(t_quantile(0.95, 100000), 1.959964, 1e-4);
  EXPECT_TRUE(std::isnan(t_quantile(0.95, 1)));
  const Estimate e = t_interval(10.0, 1.0, 4);
  EXPECT_NEAR(e.lo, 10.0 - 3.182446, 1e-5);
  EXPECT_NEAR(e.hi, 10.0 + 3.182446, 1e-5);
}

TEST(SeedStats, JackknifeOfAMeanIsTheStandardError) {
  SeedBlocks b;
  b.columns = 1;
  const std::vector<double> v{1.0, 2.0, 4.0, 7.0};
  for (std::size_t i = 0; i < v.size(); ++i) b.ids.push_back(i), b.values.push_back({v[i]});
  const Resampled r = resample_seeds(b, [](const SeedSample& s) { return s.mean; });
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.method, "jackknife");
  // mean 3.5, sd^2 = (6.25 + 2.25 + 0.25 + 12.25) / 3 = 7, se = sqrt(7/4)
  EXPECT_DOUBLE_EQ(r.params[0].value, 3.5);
  EXPECT_NEAR(r.params[0].se, std::sqrt(7.0 / 4.0), 1e-12);
  EXPECT_NEAR(r.params[0].hi - 3.5, 3.182446 * std::sqrt(7.0 / 4.0), 1e-5);
  EXPECT_NEAR(column_se(b)[0], std::sqrt(7.0 / 4.0), 1e-12);
}

TEST(SeedStats, BootstrapOfAMeanIsTheStandardErrorAfterTheSmallSampleCorrection) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  SeedBlocks b;
  b.columns = 1;
  for (std::size_t i = 0; i < 10; ++i) b.ids.push_back(i), b.values.push_back({g(rng)});
  ResampleOptions o;
  o.resamples = 40000;
  const Resampled r = resample_seeds(
      b, [](const SeedSample& s) { return s.mean; }, o);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.method, "bootstrap");
  EXPECT_NEAR(r.params[0].se / column_se(b)[0], 1.0, 0.02);  // Monte Carlo error ~0.4%
}

TEST(SeedStats, SeedBlocksFollowSeedIdsAcrossRuns) {
  RunData a, c;
  a.seed_ids = {7, 9, 11};
  a.seed_V = {1.0, 2.0, 3.0};
  c.seed_ids = {9, 13};
  c.seed_V = {20.0, 40.0};
  const SeedBlocks b = seed_blocks({&a, &c});
  ASSERT_EQ(b.ids, (std::vector<std::uint64_t>{7, 9, 11, 13}));
  EXPECT_EQ(b.values[1][1], 20.0);
  EXPECT_TRUE(std::isnan(b.values[0][1]));
  EXPECT_TRUE(std::isnan(b.values[3][0]));
  const std::vector<double> m = column_means(b, everyone(b));
  EXPECT_DOUBLE_EQ(m[0], 2.0);
  EXPECT_DOUBLE_EQ(m[1], 30.0);
}

// 2000 synthetic sweeps with seed noise correlated across forces: the seed-resampled 95%
// intervals of the top slope cover the truth in 93-97% of them (bootstrap at 8 seeds, jackknife
// at 4). The interval that takes the forces as independent covers nearly always: too wide.
TEST(SeedStats, SeedResampledIntervalsCoverTheTruthWhereIndependentForcesDoNot) {
  const double truth = true_top_slope();
  for (std::size_t seeds : {8u, 4u}) {
    std::mt19937_64 rng(100 + seeds);
    ResampleOptions o;
    o.resamples = 400;
    int cover = 0, naive = 0;
    const int trials = 2000;
    for (int k = 0; k < trials; ++k) {
      const SeedBlocks b = sweep(rng, seeds, 0.03, 0.02, 0.01);
      const Resampled r = resample_seeds(
          b, [](const SeedSample& s) { return std::vector<double>{top_slope(s.mean)}; }, o);
      ASSERT_TRUE(r.ok);
      cover += r.params[0].contains(truth);
      // Independent points: se of the slope from the two forces' own errors, normal quantile.
      const std::vector<double> m = column_means(b, everyone(b)), se = column_se(b);
      const double s = std::hypot(se[6] / m[6], se[7] / m[7]) / std::log(2.5);
      naive += std::fabs(top_slope(m) - truth) <= 1.959964 * s;
    }
    std::printf("top slope, %zu seeds: seed-resampled coverage %.3f, independent forces %.3f\n", seeds,
                double(cover) / trials, double(naive) / trials);
    EXPECT_GE(cover, 0.93 * trials) << seeds << " seeds";
    EXPECT_LE(cover, 0.97 * trials) << seeds << " seeds";
    // The shared part of the seed noise cancels in a slope: independent errors make it too wide.
    EXPECT_GT(naive, 0.99 * trials) << seeds << " seeds";
  }
}

// Forces with fewer seeds than the group: 8 seeds at column 0, seeds 0-3 only at columns 1 and 2.
// Each interval takes the t quantile of its own seeds: a quantity of column 0 that of 8 seeds
// (2.36 se), the slope between columns 1 and 2 that of 4 (3.18 se, not 2.36), and a sum of
// columns 0 and 2 one in between (Welch-Satterthwaite).
TEST(SeedStats, EachIntervalTakesTheQuantileOfItsOwnSeeds) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  SeedBlocks b;
  b.columns = 3;
  for (std::size_t s = 0; s < 8; ++s) {
    b.ids.push_back(s);
    b.values.push_back({1.0 + 0.1 * g(rng), s < 4 ? 10.0 + g(rng) : kNaN, s < 4 ? 20.0 + g(rng) : kNaN});
  }
  ResampleOptions o;
  o.resamples = 4000;
  const Resampled r = resample_seeds(
      b,
      [](const SeedSample& m) {
        return std::vector<double>{m.mean[0], std::log(m.mean[2] / m.mean[1]), m.mean[0] + m.mean[2]};
      },
      o);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.method, "bootstrap");
  auto quantile_of = [](const Estimate& e) { return (e.hi - e.value) / e.se; };
  EXPECT_NEAR(r.dof[0], 7.0, 1e-9);
  EXPECT_NEAR(quantile_of(r.params[0]), t_quantile(0.95, 8), 1e-9);
  EXPECT_NEAR(r.dof[1], 3.0, 1e-9);
  EXPECT_NEAR(quantile_of(r.params[1]), t_quantile(0.95, 4), 1e-9);
  // Column 2's part dominates the sum (sd 1 over 4 seeds against 0.1 over 8): close to 3 dof.
  const SeedSample all{column_means(b, everyone(b)), column_se(b)};
  const double v0 = all.se[0] * all.se[0], v2 = all.se[2] * all.se[2];
  EXPECT_NEAR(r.dof[2], (v0 + v2) * (v0 + v2) / (v0 * v0 / 7.0 + v2 * v2 / 3.0), 1e-6);
  EXPECT_GT(r.dof[2], 3.0);
  EXPECT_LT(r.dof[2], 3.2);
}

// 2000 synthetic sweeps with 8 seeds at the six smaller forces and 4 at the two largest, as in the
// long-box sweeps: the seed-resampled 95% interval of the top slope covers the truth in 93-97%
// of them. With the quantile of the group's 8 seeds it covers about 90%.
TEST(SeedStats, TopSlopeCoversWhereTheLargestForcesHaveFewerSeeds) {
  const double truth = true_top_slope();
  std::mt19937_64 rng(48);
  ResampleOptions o;
  o.resamples = 400;
  int cover = 0;
  const int trials = 2000;
  for (int k = 0; k < trials; ++k) {
    SeedBlocks b = sweep(rng, 8, 0.03, 0.02, 0.01);
    for (std::size_t s = 4; s < 8; ++s) b.values[s][6] = b.values[s][7] = kNaN;
    const Resampled r = resample_seeds(
        b, [](const SeedSample& m) { return std::vector<double>{top_slope(m.mean)}; }, o);
    ASSERT_TRUE(r.ok);
    cover += r.params[0].contains(truth);
  }
  std::printf("top slope, 8 seeds with 4 at the largest forces: coverage %.3f\n", double(cover) / trials);
  EXPECT_GE(cover, 0.93 * trials);
  EXPECT_LE(cover, 0.97 * trials);
}

// The crossover fit (exponents 1 and 1/2) resampled by seed-blocked jackknife at 4 seeds covers
// the law's F_cross and V_cross in 93-97% of 2000 sweeps.
TEST(SeedStats, JackknifeOfTheCrossoverFitCovers) {
  std::mt19937_64 rng(7);
  CrossoverOptions co;
  co.fix_exponents = true;
  int cf = 0, cv = 0;
  const int trials = 2000;
  for (int k = 0; k < trials; ++k) {
    const SeedBlocks b = sweep(rng, 4, 0.02, 0.01, 0.01);
    const Resampled r = resample_seeds(b, [&](const SeedSample& s) {
      const CrossoverFit c = fit_crossover(kForces, s.mean, s.se, co);
      return std::vector<double>{std::log(c.F_cross.value), std::log(c.V_cross.value)};
    });
    ASSERT_TRUE(r.ok);
    cf += r.params[0].contains(std::log(kFc));
    cv += r.params[1].contains(std::log(kVc));
  }
  std::printf("crossover fit, 4 seeds, jackknife: coverage F_cross %.4f, V_cross %.4f\n", double(cf) / trials,
              double(cv) / trials);
  EXPECT_GE(cf, 0.93 * trials);
  EXPECT_LE(cf, 0.97 * trials);
  EXPECT_GE(cv, 0.93 * trials);
  EXPECT_LE(cv, 0.97 * trials);
}

TEST(SeedStats, CrossoverDefinitionsOnExactLaws) {
  // Piecewise law V = min(mu F, b F^(1/2)): the asymptotes meet at (b/mu)^2.
  const double mu = 0.1, bb = 1.2;
  std::vector<double> V, se;
  for (double F : kForces) V.push_back(std::min(mu * F, bb * std::sqrt(F))), se.push_back(0.01);
  const std::vector<double> a = asymptote_crossover(kForces, V, se, 3, 2);
  EXPECT_NEAR(std::exp(a[0]), (bb / mu) * (bb / mu), 1e-9);
  EXPECT_NEAR(std::exp(a[1]), bb * bb / mu, 1e-9);
  // The s = 2 form has local slope 3/4 exactly at F = Fc: a dense force grid finds it.
  std::vector<double> F, W;
  for (int i = 0; i <= 160; ++i) {
    F.push_back(std::pow(10.0, i / 40.0));
    W.push_back(crossover_model(F.back(), kFc, kVc, 1.0, 0.5, 2.0));
  }
  const std::vector<double> s = slope_crossover(F, W);
  EXPECT_NEAR(std::exp(s[0]), kFc, 0.01 * kFc);
  EXPECT_NEAR(std::exp(s[1]), crossover_model(kFc, kFc, kVc, 1, 0.5, 2), 0.01 * kVc);
  // A curve already below slope 3/4 at its smallest forces has no such crossing.
  std::vector<double> half;
  for (double f : F) half.push_back(std::sqrt(f));
  EXPECT_TRUE(std::isnan(slope_crossover(F, half)[0]));
}

// The 95% joint region of (phi_J, gamma): on its boundary the chi2, minimised over C, is the best
// chi2 + 5.99 (to the accuracy of the quadratic approximation).
TEST(SeedStats, JointRegionIsTheDeltaChi2Contour) {
  std::vector<double> phi, y, se;
  for (double p : {0.20, 0.30, 0.35, 0.38, 0.40, 0.42}) {
    phi.push_back(p);
    y.push_back(2.0 * std::pow(0.45 - p, -1.5));
    se.push_back(0.03 * y.back());
  }
  const DivergenceFit f = fit_divergence(phi, y, se);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.phi_J.value, 0.45, 1e-6);
  const JointRegion j = joint_region(f);
  ASSERT_TRUE(j.ok);
  EXPECT_NEAR(j.delta_chi2, 5.991465, 1e-5);
  EXPECT_GT(j.corr, 0.5);  // a larger phi_J needs a larger gamma: strongly correlated
  EXPECT_LE(j.corr, 1.0);
  EXPECT_NEAR(j.phi_J_hi - j.phi_J, std::sqrt(j.delta_chi2) * f.phi_J.se, 1e-12);
  // chi2 at (phi_J, gamma) with C at its weighted least-squares optimum (C enters linearly).
  auto chi2_at = [&](double pj, double g) {
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < phi.size(); ++i) {
      const double x = std::pow(pj - phi[i], -g), w = 1.0 / (se[i] * se[i]);
      sxy += w * x * y[i], sxx += w * x * x;
    }
    const double C = sxy / sxx;
    double c2 = 0;
    for (std::size_t i = 0; i < phi.size(); ++i)
      c2 += std::pow((C * std::pow(pj - phi[i], -g) - y[i]) / se[i], 2);
    return c2;
  };
  for (double sign : {-1.0, 1.0}) {
    const double c = std::cos(j.angle), s = std::sin(j.angle);
    const double pj = j.phi_J + sign * 0.3 * j.axis_major * c, g = j.gamma + sign * 0.3 * j.axis_major * s;
    // 0.3 of the way along the major axis: delta chi2 = 0.09 * 5.99.
    EXPECT_NEAR(chi2_at(pj, g), 0.09 * 5.991465, 0.15 * 0.09 * 5.991465);
  }
}

TEST(SeedStats, WindowDisplacementOfRandomWalksAndCagedWalkers) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  const double dt = 0.5, D = 0.05;
  const std::size_t rows = 201, seeds = 16;
  std::vector<double> t(rows);
  for (std::size_t i = 0; i < rows; ++i) t[i] = dt * double(i);
  for (double tau : {0.0, 1.0}) {  // 0: a free walk; 1: an Ornstein-Uhlenbeck walker in a cage
    const double a = tau > 0 ? std::exp(-dt / tau) : 1.0;
    const double step = tau > 0 ? std::sqrt(D * tau * (1 - a * a)) : std::sqrt(2 * D * dt);
    std::vector<std::vector<double>> dy(seeds, std::vector<double>(rows)), dz = dy;
    for (std::size_t s = 0; s < seeds; ++s) {
      double y = tau > 0 ? std::sqrt(D * tau) * g(rng) : 0.0, z = tau > 0 ? std::sqrt(D * tau) * g(rng) : 0.0;
      for (std::size_t i = 0; i < rows; ++i) {
        if (i) y = a * y + step * g(rng), z = a * z + step * g(rng);
        dy[s][i] = y, dz[s][i] = z;
      }
    }
    const WindowMsd w = window_msd(t, dy, dz, 50.0, 100.0);
    ASSERT_TRUE(w.ok);
    EXPECT_EQ(w.method, "bootstrap");
    const MsdPoint& last = w.points.back();
    EXPECT_NEAR(last.tau, 25.0, 1e-9);
    // Free: d_rms = (4 D tau)^(1/2); caged: (4 D tau_c)^(1/2) at tau >> tau_c.
    const double expect = tau > 0 ? std::sqrt(4 * D * tau) : std::sqrt(4 * D * last.tau);
    EXPECT_NEAR(last.d_rms.value, expect, 3.0 * last.d_rms.se);
    EXPECT_TRUE(w.late_exponent.contains(tau > 0 ? 0.0 : 0.5))
        << w.late_exponent.lo << " " << w.late_exponent.hi;
    EXPECT_EQ(w.caged, tau > 0);
  }
}

// A committed sweep (4 seeds, shared across its 6 forces): analyze reads seeds.csv and reports the
// seed-resampled statistics beside the rest.
TEST(SeedStats, AnalyzeReportsTheSeedStatisticsOfACommittedSweep) {
  const std::string dir = std::string(INTRUDERMD_SOURCE_DIR) + "/data/results/wake_phi030_k3_L120_reduced";
  AnalyzeOptions o;
  o.out.clear();
  std::FILE* md = std::tmpfile();
  const nlohmann::json j = nlohmann::json::parse(analyze({dir}, o, md));
  std::fclose(md);
  const auto& g = j.at("seed_statistics").at("groups").at(0);
  EXPECT_EQ(g.at("seeds"), 4);
  EXPECT_TRUE(g.at("shared_seeds"));
  EXPECT_EQ(g.at("method"), "jackknife");
  const double slope = g.at("top_slope").at("slope").at("value");
  const double se = g.at("top_slope").at("slope").at("se");
  EXPECT_NEAR(slope, std::log(21.66 / 13.22) / std::log(2.5), 0.002);  // V_s at 2500 and 1000
  EXPECT_GT(se, 0.0);
  const auto& ci = g.at("top_slope").at("slope").at("ci");
  EXPECT_NEAR(double(ci[1]) - slope, 3.182446 * se, 1e-5);  // t with 3 dof
  EXPECT_EQ(g.at("crossovers").size(), 5u);
}

// Three phi with one V_cross (5) and F_cross rising with phi, on the s = 1 crossover form with 1%
// seed noise (6 seeds). The s = 2 and s = 4 fits are rejected at every phi: reported as rejected
// and left out of the test of V_cross constant across phi (they never feed it), while the fit of
// the data's own form is tested on all three phi, does not reject constancy and finds 5.
TEST(SeedStats, VCrossConstancyIsTestedOnlyOnDefinitionsThatStand) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("imd_seed_across_" + std::to_string(::getpid()));
  fs::remove_all(root);
  std::mt19937_64 rng(30);
  std::vector<std::string> dirs;
  for (const auto& [phi, Fc] : std::vector<std::pair<double, double>>{{0.1, 20.0}, {0.2, 60.0}, {0.3, 180.0}})
    for (double F : kForces) dirs.push_back(write_seeded_run(root, phi, F, Fc, 1.0, 6, rng));
  AnalyzeOptions o;
  o.out.clear();
  std::FILE* md = std::tmpfile();
  const nlohmann::json j = nlohmann::json::parse(analyze(dirs, o, md));
  std::fclose(md);
  fs::remove_all(root);
  ASSERT_EQ(j.at("crossover_vs_phi").size(), 1u);
  const auto& c = j.at("crossover_vs_phi").at(0);
  EXPECT_EQ(c.at("phis"), 3);
  std::map<std::string, nlohmann::json> by;
  for (const auto& d : c.at("definitions")) by[d.at("definition")] = d;
  for (const char* name : {"fit s = 2", "fit s = 4"}) {
    const auto& d = by.at(name);
    EXPECT_TRUE(d.at("phi_tested").empty()) << name;
    ASSERT_EQ(d.at("left_out").size(), 3u) << name;
    for (const auto& l : d.at("left_out"))
      EXPECT_NE(l.get<std::string>().find("rejected"), std::string::npos);
    EXPECT_TRUE(d.at("p_constant").is_null()) << name;
  }
  const auto& s1 = by.at("fit s = 1");
  EXPECT_EQ(s1.at("phi_tested").size(), 3u);
  EXPECT_GT(s1.at("p_constant").get<double>(), 0.01);
  const auto& ci = s1.at("V_cross_mean").at("ci");
  EXPECT_LT(double(ci[0]), kVc);
  EXPECT_GT(double(ci[1]), kVc);
  // Three independent 5-dof jackknives: between 5 and 15 dof.
  EXPECT_GT(s1.at("V_dof").get<double>(), 5.0);
  EXPECT_LE(s1.at("V_dof").get<double>(), 15.0 + 1e-9);
  // No ratio across phi is formed from a rejected fit.
  for (const auto& r : j.at("seed_statistics").at("V_cross_ratios"))
    for (const auto& x : r.at("ratios")) {
      EXPECT_NE(x.at("definition"), "fit s = 2");
      EXPECT_NE(x.at("definition"), "fit s = 4");
    }
  // The systematic error spans the tested definitions' means.
  EXPECT_LE(c.at("V_cross_systematic").at(0).get<double>(), s1.at("V_cross_mean").at("value").get<double>());
  EXPECT_GE(c.at("V_cross_systematic").at(1).get<double>(), s1.at("V_cross_mean").at("value").get<double>());
}
