// The analyses the figures add (T_s(xi) groups, the velocity distribution against the Gaussian)
// on synthetic data with known answers, and `intrudermd figures` end to end: on fake run
// directories covering every figure, and on a tiny real sweep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <tuple>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/analysis/cloud_fields.hpp"
#include "intrudermd/analysis/cloud_table.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/analysis/figures.hpp"
#include "intrudermd/io/scene.hpp"
#include "intrudermd/io/state_file.hpp"
#include "intrudermd/ensemble/sweep.hpp"
#include "figure_fixture.hpp"
#include "support.hpp"

using namespace imd;
using namespace imd::analysis;
using imd::test::Fake;
using imd::test::write_fake;
namespace fs = std::filesystem;

namespace {

// Unit-variance components from a known distribution, with a common drift the COM frame removes.
std::vector<Velocities> states(std::size_t n_states, std::size_t grains, bool gaussian,
                               std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-std::sqrt(3.0), std::sqrt(3.0));
  std::vector<Velocities> out(n_states);
  for (auto& s : out) {
    const std::array<double, 3> drift{2.0, -1.0, 0.5};
    for (std::size_t i = 0; i < grains; ++i) {
      std::array<double, 3> v{};
      for (int a = 0; a < 3; ++a) v[a] = drift[a] + 1.7 * (gaussian ? g(rng) : u(rng));
      s.push_back(v);
    }
  }
  return out;
}

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

}  // namespace

TEST(VelocityDistribution, GaussianHasA2ZeroWithinItsIntervalAndPassesKS) {
  std::mt19937_64 rng(5);
  int covered = 0, ks_reject = 0;
  const int trials = 100;
  for (int t = 0; t < trials; ++t) {
    const VelocityDistribution d = velocity_distribution(states(8, 1500, true, rng));
    ASSERT_TRUE(d.ok);
    EXPECT_EQ(d.states, 8u);
    EXPECT_EQ(d.samples, 8u * 1500u * 3u);
    covered += d.a2.contains(0.0);
    ks_reject += d.ks_p < 0.05;
  }
  // 95% intervals: 95 of 100 expected; binomial 3-sigma band [88, 100].
  EXPECT_GE(covered, 88);
  // The variance is estimated per state, so the KS test is conservative: few false rejections.
  EXPECT_LE(ks_reject, 10);
}

TEST(VelocityDistribution, UniformComponentsGiveTheirKnownA2AndFailKS) {
  // Components uniform with unit variance: <u^2> = 3, <u^4> = 3 (9/5) + 6 = 11.4,
  // a2 = 3 (11.4) / (5 (9)) - 1 = -0.24.
  std::mt19937_64 rng(6);
  int covered = 0;
  double D_exact = 0.0;  // KS distance of the standardised uniform from N(0,1)
  for (int i = 0; i <= 20000; ++i) {
    const double x = -3.0 + 6.0 * i / 20000.0;
    const double Fu = std::clamp((x + std::sqrt(3.0)) / (2.0 * std::sqrt(3.0)), 0.0, 1.0);
    D_exact = std::max(D_exact, std::abs(Fu - normal_cdf(x)));
  }
  for (int t = 0; t < 50; ++t) {
    const VelocityDistribution d = velocity_distribution(states(8, 1500, false, rng));
    covered += d.a2.contains(-0.24);
    EXPECT_LT(d.ks_p, 1e-6);
    EXPECT_NEAR(d.ks_D, D_exact, 0.01);
  }
  EXPECT_GE(covered, 42);  // 47.5 expected, 3 sigma below is 42.4
}

TEST(VelocityDistribution, HistogramIsANormalisedDensityAndOneStateHasAnError) {
  std::mt19937_64 rng(7);
  const VelocityDistribution d = velocity_distribution(states(1, 40000, true, rng), 0.25, 5.0);
  ASSERT_EQ(d.c.size(), 40u);
  double sum = 0.0;
  for (double p : d.density) sum += p * 0.25;
  EXPECT_NEAR(sum, 1.0, 1e-4);  // beyond |c| = 5: 6e-7 of a Gaussian
  // The central bins against the Gaussian density, within 4 of their Poisson errors.
  for (std::size_t b = 18; b < 22; ++b) {
    const double lo = d.c[b] - 0.125, hi = d.c[b] + 0.125;
    const double expect = (normal_cdf(hi) - normal_cdf(lo)) / 0.25;
    EXPECT_NEAR(d.density[b], expect, 4.0 * d.density_se[b]) << "bin " << b;
  }
  // One state: the Gaussian sampling error of a2, sqrt(8 / (3 N)).
  EXPECT_NEAR(d.a2.se, std::sqrt(8.0 / (3.0 * 40000.0)), 1e-12);
  EXPECT_TRUE(d.a2.contains(0.0));
}

TEST(VelocityDistribution, KolmogorovTailAtTheFivePercentPoint) {
  // lambda = 1.3581 is the 5% point of the Kolmogorov distribution; 1.6276 the 1% point.
  const std::size_t n = 1000000;
  EXPECT_NEAR(kolmogorov_p(1.3581 / std::sqrt(double(n)), n), 0.05, 5e-4);
  EXPECT_NEAR(kolmogorov_p(1.6276 / std::sqrt(double(n)), n), 0.01, 2e-4);
  EXPECT_EQ(kolmogorov_p(0.0, n), 1.0);
}

TEST(VelocityDistribution, ReadsTheGrainVelocitiesOfAStateFile) {
  const fs::path d = test::scratch_dir("figures_state");
  System s = test::random_fluid(0.2, {10.0, 9.0, 8.0}, 0.1, 3, 3.0);
  s.intruder.v = {7.0, 8.0, 9.0};
  write_state((d / "s.xyz").string(), s, {{"Time", "0"}});
  const Velocities v = read_grain_velocities((d / "s.xyz").string());
  ASSERT_EQ(v.size(), s.grains.size());
  // The file is written in id order; compare as multisets through the sums.
  double sx = 0, sy = 0, sz = 0, tx = 0, ty = 0, tz = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    sx += v[i][0], sy += v[i][1], sz += v[i][2];
    tx += s.grains.vx[i], ty += s.grains.vy[i], tz += s.grains.vz[i];
  }
  EXPECT_NEAR(sx, tx, 1e-9);
  EXPECT_NEAR(sy, ty, 1e-9);
  EXPECT_NEAR(sz, tz, 1e-9);
  EXPECT_THROW(read_grain_velocities((d / "missing.xyz").string()), InputError);
}

TEST(TemperatureGroups, RecoverTheExponentWithinItsInterval) {
  // T_s = A xi^(4/3) with 1% Gaussian errors, xi = 0.25 ... 4: the fit's 95% interval covers.
  std::mt19937_64 rng(11);
  std::normal_distribution<double> g(0.0, 1.0);
  int covered = 0, covered_scaled = 0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    std::vector<RunData> runs;
    for (double xi : {0.25, 0.5, 1.0, 2.0, 4.0}) {
      RunData r;
      r.phi = 0.3, r.k = 0.0, r.force = 0.0, r.xi = xi;
      const double T = 0.7 * std::pow(xi, 4.0 / 3.0);
      r.T_s = T * (1.0 + 0.01 * g(rng));
      r.T_s_se = 0.01 * T;
      runs.push_back(r);
    }
    const auto tg = temperature_groups(runs);
    ASSERT_EQ(tg.size(), 1u);
    ASSERT_TRUE(tg[0].fit.ok);
    covered += tg[0].fit.beta.contains(4.0 / 3.0);
    covered_scaled += tg[0].fit_scaled.beta.contains(4.0 / 3.0);
    EXPECT_NEAR(tg[0].fit.beta.value, 4.0 / 3.0, 5.0 * tg[0].fit.beta.se);
  }
  // 190 of 200 expected; 3 sigma (9.2) below.
  EXPECT_GE(covered, 180);
  EXPECT_GE(covered_scaled, 180);
}

TEST(TemperatureGroups, GroupBySceneAndNeedThreeNoiseStrengths) {
  std::vector<RunData> runs;
  for (double F : {0.0, 5.0})
    for (double xi : {0.5, 1.0, 2.0}) {
      RunData r;
      r.phi = 0.3, r.k = 3.0, r.force = F, r.xi = xi, r.T_s = xi, r.T_s_se = 0.01;
      runs.push_back(r);
    }
  RunData two = runs[0];
  two.phi = 0.1;
  runs.push_back(two);
  two.xi = 2.0;
  runs.push_back(two);  // phi = 0.1 has two xi only: no group
  const auto tg = temperature_groups(runs);
  ASSERT_EQ(tg.size(), 2u);
  EXPECT_EQ(tg[0].force, 0.0);
  EXPECT_EQ(tg[1].force, 5.0);
  EXPECT_NEAR(tg[0].fit.beta.value, 1.0, 1e-6);
}

namespace {

// GCC 12 reports a bogus overlap (-Wrestrict) in std::string's insert when a literal is prepended to
// a temporary string, as here: GCC bug 105329.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
fs::path fake_sweep(const std::string& tag) {
  const fs::path root = test::scratch_dir(tag);
  fs::remove_all(root);
  std::mt19937_64 rng(3);
  test::write_pulled_runs(
      root / "pulled", rng, [](double, int i) { return i == 4; }, [](const fs::path&, double, int) {});
  test::write_heated_runs(root / "heated", rng);
  return root;
}
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

std::vector<std::string> names(const FiguresResult& r) {
  std::vector<std::string> out;
  for (const auto& f : r.figures) out.push_back(f.name);
  return out;
}

std::string tag_of(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

bool has(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

}  // namespace

TEST(Figures, EveryFigureFromFakeRunsWithTablesScriptsAndPngs) {
  const fs::path root = fake_sweep("figures_fake");
  FiguresOptions o;
  o.out = (root / "figs").string();
  const FiguresResult r = make_figures({(root / "pulled").string(), (root / "heated").string()}, o);
  const auto n = names(r);
  for (const char* want : {"fig1_phi0.1_k5", "fig2_phi0.1_k5", "fig3_phi0.1", "fig3_phi0.4", "fig4_k5",
                           "fig5_phi0.4_k5", "ts_xi_phi0.3", "velocity_distribution"})
    EXPECT_TRUE(has(n, want)) << want;
  for (const auto& name : n) EXPECT_NE(name.rfind("fig3_boxes", 0), 0u) << "one box only, yet " << name;
  for (const auto& f : r.figures) {
    EXPECT_TRUE(fs::exists(fs::path(o.out) / (f.name + ".gp"))) << f.name;
    EXPECT_FALSE(f.tables.empty()) << f.name;
    for (const auto& t : f.tables) EXPECT_GT(fs::file_size(fs::path(o.out) / t), 0u) << t;
  }
  // Fig. 4's table is 1/mu_m of the linear regime: close to C (phi_J - phi)^(-gamma).
  std::ifstream t4(fs::path(o.out) / "fig4_k5.dat");
  std::string line;
  int rows = 0;
  while (std::getline(t4, line)) {
    if (line.empty() || line[0] == '#') continue;
    double phi, inv, se;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf %lf", &phi, &inv, &se), 3);
    EXPECT_NEAR(inv / (2.0 * std::pow(0.48 - phi, -1.75)), 1.0, 0.03) << "phi " << phi;
    ++rows;
  }
  EXPECT_EQ(rows, 4);
  // The T_s script draws the fitted exponent (exact data: 4/3) and the paper's line.
  const std::string ts = test::slurp(fs::path(o.out) / "ts_xi_phi0.3.gp");
  EXPECT_NE(ts.find("x**1.33333333"), std::string::npos);
  EXPECT_NE(ts.find("x**(4.0/3)"), std::string::npos);
  if (!gnuplot_available()) {
    EXPECT_FALSE(r.gnuplot_found);
    GTEST_SKIP() << "gnuplot with pngcairo not installed (tools/install_deps.sh figures): tables and scripts "
                    "checked only";
  }
  ASSERT_TRUE(r.gnuplot_found);
  for (const auto& f : r.figures) {
    EXPECT_TRUE(f.rendered) << f.name << ": " << f.error;
    const fs::path png = fs::path(o.out) / (f.name + ".png");
    ASSERT_TRUE(fs::exists(png)) << png;
    EXPECT_GT(fs::file_size(png), 1000u) << png;
  }
}

TEST(Figures, WithoutGnuplotTablesAndScriptsOnly) {
  const fs::path root = fake_sweep("figures_nognuplot");
  FiguresOptions o;
  o.out = (root / "figs").string();
  o.gnuplot = (root / "no-such-gnuplot").string();
  const FiguresResult r = make_figures({(root / "pulled").string()}, o);
  EXPECT_FALSE(r.gnuplot_found);
  EXPECT_FALSE(r.figures.empty());
  for (const auto& f : r.figures) {
    EXPECT_FALSE(f.rendered);
    EXPECT_TRUE(fs::exists(fs::path(o.out) / (f.name + ".gp")));
    EXPECT_FALSE(fs::exists(fs::path(o.out) / (f.name + ".png")));
  }
  EXPECT_THROW(make_figures({(root / "nothing-here").string()}, o), InputError);
}

TEST(Figures, TinySweepEndToEnd) {
  const fs::path d = test::scratch_dir("figures_sweep");
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "tiny.toml") << test::tiny_scene_toml(2.0, 1.0);
  std::ofstream(d / "sweep.toml")
      << "name = \"tiny\"\nscene = \"tiny.toml\"\n[set]\n\"drive.n_kick\" = 50\n[vary]\n"
      << "\"drive.force\" = [2.0, 20.0, 200.0]\n";
  SweepOptions so;
  so.out = (d / "out").string();
  so.ensemble.cache = (d / "cache").string();
  so.ensemble.threads = 1;
  so.ensemble.jobs = 2;
  so.ensemble.quiet = true;
  ASSERT_EQ(run_sweep(load_sweep((d / "sweep.toml").string()), so, "test"), 3);
  FiguresOptions o;
  o.out = (d / "figs").string();
  const FiguresResult r = make_figures({so.out}, o);
  const auto n = names(r);
  for (const char* want :
       {"fig1_phi0.2_k3", "fig2_phi0.2_k3", "fig3_phi0.2", "fig5_phi0.2_k3", "velocity_distribution"})
    EXPECT_TRUE(has(n, want)) << want;
  // Fig. 2's table has a block per force with every row of the ensemble series.
  const std::string t2 = test::slurp(fs::path(o.out) / "fig2_phi0.2_k3.dat");
  EXPECT_NE(t2.find("# F = 20 (2 seeds)"), std::string::npos);
  if (r.gnuplot_found)
    for (const auto& f : r.figures) {
      EXPECT_TRUE(f.rendered) << f.name << ": " << f.error;
      EXPECT_GT(fs::file_size(fs::path(o.out) / (f.name + ".png")), 1000u);
    }
}

TEST(Figures, FieldIsDrawnInTheGrainsComFrame) {
  // Every grain drifts at +50 along x in the lab (as the pulled system's COM does at large F t):
  // in the lab frame all are "aligned", in the COM frame the isotropic share (1 - cos 0.2 pi)/2.
  const fs::path root = test::scratch_dir("figures_com");
  fs::remove_all(root);
  std::mt19937_64 rng(9);
  const fs::path run = root / "run";
  write_fake(run, {0.2, 3.0, 10.0, 1.0, 1.0, 1.0}, rng, false);
  write_fake(root / "run2", {0.2, 3.0, 20.0, 1.0, 2.0, 1.0}, rng, false);
  write_fake(root / "run3", {0.2, 3.0, 40.0, 1.0, 3.0, 1.0}, rng, false);
  System sys = test::random_fluid(0.2, {14.0, 14.0, 14.0}, 0.1, 4, 0.0, 1.0);
  for (std::size_t i = 0; i < sys.grains.size(); ++i) sys.grains.vx[i] += 50.0;
  write_state((run / "seed_000_final.xyz").string(), sys, {{"Time", "100"}});
  std::ofstream fld(run / "seed_000_field.csv");
  fld << "# lab frame\nid,rx,ry,rz,vx,vy,vz,aligned\n";
  for (std::size_t i = 0; i < sys.grains.size(); ++i)
    fld << i << ",0,0,0," << sys.grains.vx[i] << ',' << sys.grains.vy[i] << ',' << sys.grains.vz[i] << ",1\n";
  fld.close();
  FiguresOptions o;
  o.out = (root / "figs").string();
  o.render = false;
  make_figures({run.string(), (root / "run2").string(), (root / "run3").string()}, o);
  const std::string t = test::slurp(fs::path(o.out) / "fig1_phi0.2_k3_F10.dat");
  EXPECT_NE(t.find("grains' COM frame"), std::string::npos);
  std::size_t aligned = 0, total = 0, lab = 0;
  const std::size_t p = t.find("# aligned over all 1 seeds: ");
  ASSERT_NE(p, std::string::npos);
  ASSERT_EQ(std::sscanf(t.c_str() + p, "# aligned over all 1 seeds: %zu of %zu; in the lab frame: %zu",
                        &aligned, &total, &lab),
            3);
  EXPECT_EQ(total, sys.grains.size());
  EXPECT_EQ(lab, total);
  const double share = (1.0 - std::cos(0.2 * M_PI)) / 2.0, n = static_cast<double>(total);
  EXPECT_NEAR(aligned / n, share, 4.0 * std::sqrt(share * (1 - share) / n));
}

namespace {

// The numeric rows of a table, split into its gnuplot index blocks (two blank lines apart).
std::vector<std::vector<std::vector<double>>> blocks(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::vector<std::vector<double>>> out(1);
  std::string line;
  int blank = 0;
  while (std::getline(in, line)) {
    if (line.empty()) {
      if (++blank == 2 && !out.back().empty()) out.emplace_back();
      continue;
    }
    blank = 0;
    if (line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> row;
    for (double v; ss >> v;) row.push_back(v);
    out.back().push_back(row);
  }
  if (out.back().empty()) out.pop_back();
  return out;
}

}  // namespace

TEST(Figures, BoxLengthsSideBySideWithTheSyntheticValuesAndSlopes) {
  // phi 0.3, k 3, cross-section 15 x 15: V_s = 0.8 F^0.9 in a 30-long box, 1.5 F^0.5 in a
  // 120-long one, 1% errors. The table must give back these V_s, and the slopes 0.9 and 0.5 with
  // se = 2^(1/2) 0.01 / ln(F2/F1) at the geometric-mean forces.
  const fs::path root = test::scratch_dir("figures_boxes");
  fs::remove_all(root);
  std::mt19937_64 rng(13);
  const std::vector<double> forces{10, 30, 100, 300, 1000};
  struct Law {
    double Lx, A, b;
  };
  const Law laws[] = {{120.0, 1.5, 0.5}, {30.0, 0.8, 0.9}};  // written long box first: the figure sorts by Lx
  std::vector<std::string> dirs, short_only;
  for (const Law& law : laws)
    for (double F : forces) {
      const fs::path d = root / ("L" + tag_of(law.Lx)) / ("F" + tag_of(F));
      write_fake(d, {0.3, 3.0, F, 1.0, law.A * std::pow(F, law.b), 1.0, {law.Lx, 15.0, 15.0}}, rng, false);
      dirs.push_back(d.string());
      if (law.Lx == 30.0) short_only.push_back(d.string());
    }
  FiguresOptions o;
  o.out = (root / "figs").string();
  const FiguresResult r = make_figures(dirs, o);
  const auto n = names(r);
  ASSERT_TRUE(has(n, "fig3_boxes_phi0.3_k3"));
  const Figure& f = *std::find_if(r.figures.begin(), r.figures.end(),
                                  [](auto& x) { return x.name == "fig3_boxes_phi0.3_k3"; });
  EXPECT_EQ(f.tables,
            (std::vector<std::string>{"fig3_boxes_phi0.3_k3.dat", "fig3_boxes_phi0.3_k3_slope.dat"}));

  const auto v = blocks(fs::path(o.out) / "fig3_boxes_phi0.3_k3.dat");
  const auto sl = blocks(fs::path(o.out) / "fig3_boxes_phi0.3_k3_slope.dat");
  ASSERT_EQ(v.size(), 2u);
  ASSERT_EQ(sl.size(), 2u);
  for (std::size_t li = 0; li < 2; ++li) {
    const Law& law = laws[1 - li];  // ascending Lx: 30, then 120
    ASSERT_EQ(v[li].size(), forces.size()) << law.Lx;
    for (std::size_t i = 0; i < forces.size(); ++i) {
      const auto& row = v[li][i];
      ASSERT_EQ(row.size(), 4u);
      const double V = law.A * std::pow(forces[i], law.b);
      EXPECT_EQ(row[0], forces[i]);
      EXPECT_NEAR(row[1] / V, 1.0, 1e-8) << law.Lx << " F " << forces[i];
      EXPECT_NEAR(row[2] / (0.01 * V), 1.0, 1e-5);
      EXPECT_EQ(row[3], 8.0);  // the fake summary's seeds
    }
    ASSERT_EQ(sl[li].size(), forces.size() - 1) << law.Lx;
    for (std::size_t i = 0; i + 1 < forces.size(); ++i) {
      const auto& row = sl[li][i];
      ASSERT_EQ(row.size(), 7u);
      const double lf = std::log(forces[i + 1] / forces[i]);
      EXPECT_NEAR(row[0], std::sqrt(forces[i] * forces[i + 1]), 1e-7 * row[0]);
      EXPECT_NEAR(row[1], law.b, 1e-7) << law.Lx << " " << forces[i];
      EXPECT_NEAR(row[2], std::sqrt(2.0) * 0.01 / lf, 1e-5 * row[2]);  // V_s_se is written to 6 digits
      EXPECT_EQ(row[3], forces[i]);
      EXPECT_EQ(row[4], forces[i + 1]);
      // 8 seeds at both forces, shared: the t quantile of 7 dof (not 1.96).
      EXPECT_NEAR(row[6] - row[5], 2 * 2.364624252 * row[2], 1e-7);
    }
  }
  // The script draws both lengths in both panels, the F^(1/2) line through the longest box's last
  // point (1.5 F^0.5: prefactor 1.5), and the paper's exponents.
  const std::string gp = test::slurp(fs::path(o.out) / "fig3_boxes_phi0.3_k3.gp");
  for (const char* want : {"L_x = 30", "L_x = 120", "1.5*x**0.5", "plot 1 w l", "0.5 w l",
                           "cross-section 15 × 15", "φ = 0.3, k = 3", "_slope.dat' index 1"})
    EXPECT_NE(gp.find(want), std::string::npos) << want;
  if (r.gnuplot_found) {
    EXPECT_TRUE(f.rendered) << f.error;
    EXPECT_GT(fs::file_size(fs::path(o.out) / (f.name + ".png")), 1000u);
  }

  // One box only: Fig. 3 is drawn, the comparison is not.
  o.out = (root / "figs_one").string();
  o.render = false;
  const auto one = names(make_figures(short_only, o));
  EXPECT_TRUE(has(one, "fig3_phi0.3"));
  for (const auto& name : one) EXPECT_NE(name.rfind("fig3_boxes", 0), 0u) << name;
  EXPECT_FALSE(fs::exists(fs::path(o.out) / "fig3_boxes_phi0.3_k3.dat"));
}

// The structure figure's bands are each row's 95% t interval over its seeds (4: 3.182 standard
// errors); the MSD band, on a log axis, keeps the mean as its lower end where mean - half-width is
// not positive; alpha2's band goes below zero as it is.
TEST(Figures, StructureBandsAreEachRowsTInterval) {
  const fs::path root = test::scratch_dir("figures_structure");
  fs::remove_all(root);
  std::mt19937_64 rng(5);
  test::write_structure_runs(root / "grains", rng);
  FiguresOptions o;
  o.out = (root / "figs").string();
  o.render = false;
  const FiguresResult r = make_figures({(root / "grains").string()}, o);
  ASSERT_EQ(names(r), std::vector<std::string>{"structure"});
  std::ifstream in(fs::path(o.out) / "structure_msd.dat");
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line) && rows.size() < 2) {  // the fluid's first two rows
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    std::vector<double> v(10);
    for (double& x : v) f >> x;
    rows.push_back(v);
  }
  ASSERT_EQ(rows.size(), 2u);
  const double q = 3.182446305;  // t quantile, 3 dof
  const double t1 = 1e-3 * std::pow(10.0, 1.0 / 8.0), msd1 = t1 * t1 / (1.0 + t1);
  EXPECT_NEAR(rows[1][0], t1, 1e-12);
  EXPECT_NEAR(rows[1][1], msd1, 1e-9 * msd1);
  EXPECT_NEAR(rows[1][3] - rows[1][1], q * 0.02 * msd1, 1e-6 * msd1);
  EXPECT_NEAR(rows[1][1] - rows[1][2], q * 0.02 * msd1, 1e-6 * msd1);
  EXPECT_NEAR(rows[1][6] - rows[1][4], q * 0.02, 1e-8);
  EXPECT_NEAR(rows[1][9] - rows[1][7], q * 0.01, 1e-8);
  // Row 0: an error of twice the MSD; the band's lower end is the mean, its upper end as computed.
  EXPECT_DOUBLE_EQ(rows[0][2], rows[0][1]);
  EXPECT_NEAR(rows[0][3], rows[0][1] * (1.0 + 2.0 * q), 1e-6 * rows[0][3]);
  EXPECT_LT(rows[0][5], 0.0);  // alpha2 - 3.18 * 0.02 with alpha2 near -0.01
  // Four panels, each run drawn in each.
  const std::string gp = test::slurp(fs::path(o.out) / "structure.gp");
  EXPECT_NE(gp.find("multiplot layout 2,2"), std::string::npos);
  for (const char* panel : {"(a) mean-square", "(b) non-Gaussian", "(c) self-intermediate", "(d) solid-like"})
    EXPECT_NE(gp.find(panel), std::string::npos) << panel;
  EXPECT_NE(gp.find("'structure_crystal.dat' index 1"), std::string::npos);
}

// The cloud map keeps the cells' true aspect unless the domain is longer than 4 radii, where r is
// stretched to a quarter of the length and the label says by how much (a paper-sized box's whole
// length, 70 against a radius of 7.5, is otherwise a strip a few pixels high).
TEST(Figures, ALongCloudMapIsStretchedAndSaysSo) {
  const fs::path root = test::scratch_dir("figures_cloud_shape");
  fs::remove_all(root);
  for (const auto& [name, half, radius] :
       {std::tuple<const char*, double, double>{"short", 8.0, 6.0}, {"long", 35.0, 7.0}}) {
    Scene s = default_scene();
    s.box = {2.0 * half + 2.0, 2.0 * radius + 1.0, 2.0 * radius + 1.0};
    for (const std::string set : {"cloud.interval=0.5", "cloud.dx=1.0", "cloud.dr=1.0", "cloud.width=0.7"})
      apply_override(s, set);
    apply_override(s, "cloud.behind=" + std::to_string(half));
    apply_override(s, "cloud.ahead=" + std::to_string(half));
    apply_override(s, "cloud.radius=" + std::to_string(radius));
    System sys = test::make_system(s.box, 0.0, 5.0);
    sys.intruder.x = {half + 1.0, radius + 0.5, radius + 0.5};
    sys.grains.resize(200);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (std::size_t i = 0; i < 200; ++i)
      sys.grains.x[i] = s.box[0] * u(rng), sys.grains.y[i] = s.box[1] * u(rng),
      sys.grains.z[i] = s.box[2] * u(rng);
    CloudSums sums(cloud_grid(s));
    add_cloud_sample(sys, {}, std::vector<std::uint8_t>(200, 0), {}, sums);
    const fs::path d = root / name;
    write_fake(d, {0.1, 5.0, 10.0, 1.0, 1.0, 1.0, s.box}, rng, false);
    std::ofstream(d / "ensemble_cloud.csv") << cloud_ensemble_csv(s, {sums});
  }
  FiguresOptions o;
  o.out = (root / "figs").string();
  o.render = false;
  const FiguresResult r = make_figures({(root / "short").string(), (root / "long").string()}, o);
  std::string short_map, long_map;
  for (const auto& f : r.figures) {
    if (f.name.find("_map") == std::string::npos) continue;
    const std::string gp = test::slurp(fs::path(o.out) / (f.name + ".gp"));
    (gp.find("box 18 × 13 × 13") != std::string::npos ? short_map : long_map) = gp;
  }
  ASSERT_FALSE(short_map.empty());
  ASSERT_FALSE(long_map.empty());
  EXPECT_NE(short_map.find("set size ratio -1"), std::string::npos);
  EXPECT_EQ(short_map.find("stretched"), std::string::npos);
  EXPECT_NE(long_map.find("set size ratio 0.25"), std::string::npos);
  // Cells from x = -35 to 35 (centres -34.5 ... 34.5) and r to 6.5: 0.25 x 69 / 6.5 = 2.65.
  EXPECT_NE(long_map.find("stretched 2.65×"), std::string::npos) << long_map;
}
