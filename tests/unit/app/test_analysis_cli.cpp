// `intrudermd analyze` on fake run directories written here: V_s(F) from a known crossover at
// four phi (k = 5) with a known 1/mu_m divergence, V(t) with a known transient, d_rms ~ t^(1/2).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <unistd.h>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/app/app.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/analysis/figures.hpp"
#include "intrudermd/io/json_file.hpp"
#include "support.hpp"

using namespace imd::analysis;
namespace fs = std::filesystem;
using json = imd::Json;

namespace {

constexpr double kVc = 2.0, kC = 2.0, kGamma = 1.75, kPhiJ = 0.48, kTau = 5.0;

double mobility(double phi) { return std::pow(kPhiJ - phi, kGamma) / kC; }

fs::path scratch() {
  const fs::path d = fs::temp_directory_path() / ("imd_analysis_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// One fake run directory in the formats of summary.json and ensemble.csv, in a box of length Lx
// (cross-section 15 x 15) whose crossover force is Fc_scale times that of the 30-long box.
std::string write_run(const fs::path& root, double phi, double F, std::mt19937_64& rng, double Lx = 30.0,
                      double Fc_scale = 1.0) {
  const double Fc = Fc_scale * kVc / mobility(phi);
  const double Vs = crossover_model(F, Fc, kVc, 1.0, 0.5, 2.0);
  const fs::path d =
      root / ("L" + std::to_string(Lx) + "_phi" + std::to_string(phi) + "_F" + std::to_string(F));
  fs::create_directories(d);
  {
    std::ofstream(d / "run.json") << "{}\n";  // a complete result has its run.json
    std::ofstream f(d / "summary.json");
    char b[1024];
    std::snprintf(
        b, sizeof b,
        "{\n  \"scene\": \"fake\",\n  \"grains\": 1000,\n  \"intruder_k\": 5,\n  \"phi_given\": %s,\n"
        "  \"phi\": %.6f,\n  \"phi_note\": \"x\",\n  \"box\": [%g, 15, 15],\n  \"force\": %.9g,\n  "
        "\"seeds\": 25,\n"
        "  \"steady_window\": [100, 200],\n  \"V_s\": %.9g,\n  \"V_s_se\": %.6g,\n  \"T_s\": 1,\n"
        "  \"T_s_se\": 0.01,\n  \"a2\": 0.01,\n  \"prepared_state\": \"fluid\"\n}\n",
        phi < 0.15 ? "null" : "0.2", phi, Lx, F, Vs, 0.01 * Vs);
    f << b;
  }
  {
    std::ofstream f(d / "ensemble.csv");
    f << "# mean and standard error over 25 seeds\nt,V_mean,V_se,d_rms,d_rms_se,T_mean,T_se,seeds\n";
    std::normal_distribution<double> g(0.0, 1.0);
    for (int i = 0; i <= 400; ++i) {
      const double t = 0.5 * i;
      const double V = Vs * (1.0 - std::exp(-t / kTau)) + 0.02 * Vs * g(rng);
      char b[256];
      std::snprintf(b, sizeof b, "%.6f,%.9g,%.4g,%.9g,%.4g,1,0.01,25\n", t, V, 0.02 * Vs, 0.3 * std::sqrt(t),
                    0.01);
      f << b;
    }
  }
  return d.string();
}

// The number after the n-th occurrence of `key` in `text`.
double number_after(const std::string& text, const std::string& key, int n = 0) {
  std::size_t p = 0;
  for (int i = 0; i <= n; ++i) {
    p = text.find(key, i ? p + 1 : 0);
    if (p == std::string::npos) return NAN;
  }
  return std::strtod(text.c_str() + p + key.size(), nullptr);
}

// The "value" of an estimate object of analysis.json (null: NaN).
double value(const json& estimate) {
  const json& v = estimate.at("value");
  return v.is_null() ? NAN : v.get<double>();
}

// analyze() with its markdown report captured: the JSON in `js`, the report returned.
std::string analyze_report(const std::vector<std::string>& dirs, const AnalyzeOptions& o, std::string& js) {
  std::FILE* md = std::tmpfile();
  js = analyze(dirs, o, md);
  std::rewind(md);
  std::string table;
  for (int c; (c = std::fgetc(md)) != EOF;) table += static_cast<char>(c);
  std::fclose(md);
  return table;
}

}  // namespace

TEST(AnalysisCli, FitsEachPhiAndTheDivergence) {
  const fs::path root = scratch();
  std::mt19937_64 rng(17);
  std::vector<std::string> dirs;
  const std::vector<double> phis{0.1, 0.2, 0.3, 0.4};
  for (double phi : phis)
    for (int i = 0; i < 25; ++i) dirs.push_back(write_run(root, phi, 0.01 * std::pow(1e6, i / 24.0), rng));
  AnalyzeOptions o;
  o.out = (root / "analysis.json").string();
  std::string js;
  const std::string table = analyze_report(dirs, o, js);
  ASSERT_TRUE(fs::exists(o.out));
  std::ifstream in(o.out);
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(file, js);
  EXPECT_NE(table.find("| phi | k | box | forces | a1 (small F)"), std::string::npos);
  EXPECT_NE(table.find("1/mu_m = C (phi_J - phi)^(-gamma)"), std::string::npos);

  const json j = json::parse(js);

  // Per run: steady state after the transient, the time average, diffusive transverse motion.
  ASSERT_EQ(j["runs"].size(), 100u);
  for (const json& r : j["runs"]) {
    EXPECT_TRUE(r["steady_found"].get<bool>());
    EXPECT_EQ(r["transverse"], "diffusive");
    const double ts = r["t_steady"].get<double>();
    EXPECT_GT(ts, 2.0 * kTau);
    EXPECT_LT(ts, 100.0);
  }

  // Per phi: exact data of the crossover form, so the free fit is exact.
  ASSERT_EQ(j["groups"].size(), 4u);
  for (int g = 0; g < 4; ++g) {
    const json& group = j["groups"][g];
    const json& free = group["crossover_free"];
    EXPECT_NEAR(group["phi"].get<double>(), phis[g], 1e-6);
    EXPECT_NEAR(value(free["small_exponent"]), 1.0, 1e-4);
    EXPECT_NEAR(value(free["large_exponent"]), 0.5, 1e-4);
    EXPECT_NEAR(value(free["V_cross"]), kVc, 1e-3);
    EXPECT_NEAR(value(free["F_cross"]), kVc / mobility(phis[g]), 1e-3 * kVc / mobility(phis[g]));
    // The mobility from the linear regime: within a few per cent (the crossover form bends early).
    EXPECT_NEAR(value(group["mobility"]["mu"]) / mobility(phis[g]), 1.0, 0.03) << "phi " << phis[g];
  }

  // V_cross is the same at every phi here: the weighted mean of the fit of the data's own form
  // (s = 2) finds it, from the fit's own covariance (no per-seed values), and V_cross constant and
  // F_cross linear in phi are not rejected.
  ASSERT_EQ(j["crossover_vs_phi"].size(), 1u);
  const json* s2 = nullptr;
  for (const json& d : j["crossover_vs_phi"][0]["definitions"])
    if (d["definition"] == "fit s = 2") s2 = &d;
  ASSERT_NE(s2, nullptr);
  EXPECT_EQ((*s2)["phi_tested"].size(), 4u);
  EXPECT_NEAR(value((*s2)["V_cross_mean"]), kVc, 1e-3);
  EXPECT_GT((*s2)["p_constant"].get<double>(), 0.01);

  // The divergence: phi_J fixed at 0.48 and free (4 points, 1 dof).
  ASSERT_EQ(j["divergence"].size(), 2u);
  for (const json& d : j["divergence"]) {
    if (d["phi_J_fixed"].get<bool>())
      EXPECT_NEAR(value(d["gamma"]), kGamma, 0.05);
    else
      EXPECT_NEAR(value(d["phi_J"]), kPhiJ, 0.02);
  }
  EXPECT_NE(j["divergence"][0]["phi_J_fixed"], j["divergence"][1]["phi_J_fixed"]);
  fs::remove_all(root);
}

TEST(AnalysisCli, Fig3DrawsTheFixedCrossoverOnlyWithinTheForcesRun) {
  // Exact crossover data at two phi: at 0.1 the forces span the crossover, at 0.3 they stop 30x
  // below it, where the fixed-exponent fit's F_cross is an extrapolation. Fig. 3 marks the first
  // and leaves the second out (analysis.json keeps both), and each x range is its forces'.
  const fs::path root = scratch();
  std::mt19937_64 rng(23);
  std::vector<std::string> dirs;
  const double Fc01 = kVc / mobility(0.1), Fc03 = kVc / mobility(0.3);
  for (int i = 0; i < 9; ++i)
    dirs.push_back(write_run(root, 0.1, Fc01 * std::pow(10.0, -2.0 + 0.5 * i), rng));
  for (int i = 0; i < 9; ++i)
    dirs.push_back(write_run(root, 0.3, Fc03 * std::pow(10.0, -5.5 + 0.5 * i), rng));
  AnalyzeOptions o;
  o.out = (root / "analysis.json").string();
  std::string js;
  analyze_report(dirs, o, js);
  int outside = 0;  // phi 0.3: free and fixed fits
  const json j = json::parse(js);
  for (const json& g : j["groups"])
    outside += !g["crossover_free"]["cross_in_range"].get<bool>() +
               !g["crossover_fixed_exponents"]["cross_in_range"].get<bool>();
  EXPECT_EQ(outside, 2) << js;
  FiguresOptions fo;
  fo.out = (root / "figs").string();
  fo.render = false;
  make_figures(dirs, fo);
  const std::string in = imd::test::slurp(root / "figs" / "fig3_phi0.1.gp");
  const std::string out = imd::test::slurp(root / "figs" / "fig3_phi0.3.gp");
  EXPECT_NE(in.find("F_{cross}"), std::string::npos) << in;
  EXPECT_EQ(out.find("F_{cross}"), std::string::npos) << out;
  const double lo = Fc03 * std::pow(10.0, -5.5) / 2, hi = Fc03 * std::pow(10.0, -1.5) * 2;
  const std::size_t at = out.find("set xrange [");
  ASSERT_NE(at, std::string::npos) << out;
  const std::string range = out.substr(at, out.find('\n', at) - at);
  EXPECT_NEAR(number_after(range, "["), lo, 1e-6 * lo) << range;
  EXPECT_NEAR(number_after(range, ":"), hi, 1e-6 * hi) << range;
  fs::remove_all(root);
}

TEST(AnalysisCli, OneRunThroughTheCommandLine) {
  const fs::path root = scratch();
  std::mt19937_64 rng(3);
  const std::string d = write_run(root, 0.3, 50.0, rng);
  const std::string out = (root / "one.json").string();
  std::vector<std::string> args{"intrudermd", "analyze", d, "--out", out};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  EXPECT_EQ(imd::app_main(static_cast<int>(argv.size()), argv.data()), 0);
  ASSERT_TRUE(fs::exists(out));
  std::ifstream in(out);
  const std::string js((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const json j = json::parse(js);
  ASSERT_EQ(j["runs"].size(), 1u);
  EXPECT_TRUE(j["runs"][0]["steady_found"].get<bool>());
  const RunData r = read_run(d);
  EXPECT_EQ(r.t.size(), 401u);
  EXPECT_EQ(r.seeds, 25u);
  EXPECT_EQ(r.steady_from, 100.0);
  EXPECT_NEAR(value(j["runs"][0]["V_time_average"]), r.V_s, 0.01 * r.V_s);
  EXPECT_TRUE(j["groups"].empty());  // one force: no V_s(F) fit

  // Errors: a missing directory, no directory, an unknown option, a bad phi_J.
  auto run = [](std::vector<std::string> a) {
    std::vector<char*> v;
    for (auto& s : a) v.push_back(s.data());
    return imd::app_main(static_cast<int>(v.size()), v.data());
  };
  EXPECT_THROW(run({"intrudermd", "analyze", (root / "nothing").string()}), imd::InputError);
  EXPECT_THROW(run({"intrudermd", "analyze"}), imd::InputError);
  EXPECT_THROW(run({"intrudermd", "analyze", d, "--bogus"}), imd::InputError);
  EXPECT_THROW(run({"intrudermd", "analyze", d, "--phi-j", "2"}), imd::InputError);
  fs::remove_all(root);
}

namespace {

// A fake run at phi = 0.465 whose V_s(F) has a threshold at F = F_c (V = 0.02 (F - F_c)^0.6
// above it, and V = 0 at F <= held_below whatever the law says; `lift` multiplies V), with `seeds`
// per-seed series (seed_NNN.csv: random-walk dy, dz) and the ensemble.csv they give.
std::string write_creep_run(const fs::path& root, double F, int seeds, std::mt19937_64& rng,
                            double F_c = 40.0, double held_below = 0.0, double lift = 1.0) {
  const double Vs = F <= held_below ? 0.0 : lift * creep_model(F, F_c, 0.02, 0.6), se = 0.002 + 0.03 * Vs;
  const fs::path d = root / ("Fc" + std::to_string(F_c) + "_F" + std::to_string(F));
  fs::create_directories(d);
  {
    std::ofstream(d / "run.json") << "{}\n";  // a complete result has its run.json
    std::ofstream f(d / "summary.json");
    char b[512];
    std::snprintf(b, sizeof b,
                  "{\n  \"intruder_k\": 5,\n  \"phi\": 0.465,\n  \"box\": [30, 15, 15],\n  \"force\": "
                  "%.9g,\n  \"seeds\": %d,\n"
                  "  \"steady_window\": [50, 100],\n  \"V_s\": %.9g,\n  \"V_s_se\": %.6g\n}\n",
                  F, seeds, Vs, se);
    f << b;
  }
  std::normal_distribution<double> g(0.0, 1.0);
  constexpr int rows = 201;
  std::vector<double> r2sum(rows, 0.0);
  for (int s = 0; s < seeds; ++s) {
    char name[32];
    std::snprintf(name, sizeof name, "seed_%03d.csv", s);
    std::ofstream f(d / name);
    f << "# fake seed\nt,V_x,V_y,V_z,dy,dz,T_trans,T_rot,E_total,E_residual\n";
    double y = 0, z = 0;
    for (int i = 0; i < rows; ++i) {
      if (i > 0) y += 0.3 * g(rng), z += 0.3 * g(rng);
      r2sum[i] += y * y + z * z;
      char b[256];
      std::snprintf(b, sizeof b, "%.6f,%.9g,0,0,%.9g,%.9g,1,1,0,0\n", 0.5 * i, Vs, y, z);
      f << b;
    }
  }
  std::ofstream f(d / "ensemble.csv");
  f << "t,V_mean,V_se,d_rms,d_rms_se,T_mean,T_se,seeds\n";
  for (int i = 0; i < rows; ++i) {
    char b[256];
    std::snprintf(b, sizeof b, "%.6f,%.9g,%.4g,%.9g,0.01,1,0.01,%d\n", 0.5 * i, Vs, se,
                  std::sqrt(r2sum[i] / seeds), seeds);
    f << b;
  }
  return d.string();
}

}  // namespace

TEST(AnalysisCli, CreepBracketAndBootstrapExponentsInTheReport) {
  const fs::path root = scratch();
  std::mt19937_64 rng(465);
  std::vector<std::string> dirs;
  for (double F : {1.0, 3.0, 10.0, 30.0, 50.0, 100.0, 300.0, 1000.0})
    dirs.push_back(write_creep_run(root, F, 6, rng));
  // Two phi with the crossover form (same k = 5), so that the comparison across phi runs.
  for (double phi : {0.1, 0.2})
    for (int i = 0; i < 8; ++i) dirs.push_back(write_run(root, phi, 0.1 * std::pow(1e5, i / 7.0), rng));
  AnalyzeOptions o;
  o.out = (root / "analysis.json").string();
  std::string js;
  const std::string table = analyze_report(dirs, o, js);
  EXPECT_NE(table.find("## Creep: critical force"), std::string::npos);
  EXPECT_NE(table.find("## Late-time d_rms exponent, bootstrap over seeds"), std::string::npos);
  const json j = json::parse(js);
  // Exact creep data: stuck up to 30, moving from 50, and the fit finds F_c = 40.
  std::vector<json> creep;
  for (const json& g : j["groups"])
    if (g["critical"]["creep"].get<bool>()) creep.push_back(g);
  ASSERT_EQ(creep.size(), 1u);
  const json& cr = creep[0]["critical"];
  EXPECT_EQ(cr["F_stuck"].get<double>(), 30.0);
  EXPECT_EQ(cr["F_moving"].get<double>(), 50.0);
  EXPECT_NEAR(value(cr["F_c"]), 40.0, 1e-3);
  EXPECT_NEAR(value(cr["beta"]), 0.6, 1e-5);
  // The creep group is kept out of V_cross and F_cross against phi: two phi there, not three.
  EXPECT_FALSE(creep[0]["crossover_applies"].get<bool>());
  ASSERT_EQ(j["crossover_vs_phi"].size(), 1u);
  EXPECT_EQ(j["crossover_vs_phi"][0]["phis"], 2);
  EXPECT_NE(table.find("creep: the crossover form does not apply"), std::string::npos);
  // Every creep run (the first 8) has its bootstrap over its 6 seeds (the others have no seed
  // files), and the full-ensemble exponent is the regression's.
  ASSERT_EQ(j["runs"].size(), 24u);
  std::vector<json> booted;  // the runs with a bootstrap, in force order
  for (std::size_t r = 0; r < j["runs"].size(); ++r) {
    const json& run = j["runs"][r];
    const json& b = run["d_rms_bootstrap"];
    EXPECT_EQ(b["ok"].get<bool>(), r < 8) << r;
    EXPECT_EQ(b["seeds"], r < 8 ? 6 : 0) << r;
    if (r < 8) {
      EXPECT_NEAR(b["all_seeds"].get<double>(), value(run["d_rms_exponent"]), 1e-6);
      booted.push_back(run);
    }
  }

  // Fig. 3 of a creeping group draws the threshold law, not a crossover at absurd forces.
  {
    FiguresOptions fo;
    fo.out = (root / "figs").string();
    fo.render = false;  // scripts and tables only
    make_figures(std::vector<std::string>(dirs.begin(), dirs.begin() + 8), fo);
    const std::string gp = imd::test::slurp(root / "figs" / "fig3_phi0.465.gp");
    EXPECT_NE(gp.find("creep fit: F_c = 40"), std::string::npos) << gp;
    EXPECT_EQ(gp.find("rejected"), std::string::npos) << gp;  // exact data: the law fits
    // The axes span the forces run (1 to 1000), a factor 2 either side, not the fitted lines.
    EXPECT_NE(gp.find("set xrange [0.5:2000]"), std::string::npos) << gp;
    EXPECT_EQ(gp.find("F_{cross}"), std::string::npos) << gp;
    // Fig. 5's legend gives each force's bootstrap exponent with its interval, as analysis.json.
    const std::string g5 = imd::test::slurp(root / "figs" / "fig5_phi0.465_k5.gp");
    const json& b = booted[0]["d_rms_bootstrap"];
    char want[64];
    const double median = value(b["percentile"]);
    const double lo = b["expanded"]["ci"][0].get<double>();
    std::snprintf(want, sizeof want, "%.2f [%.2f, ", median, lo);
    EXPECT_NE(g5.find(want), std::string::npos) << want << "\n" << g5;
    // The exponent panel draws the late-time bootstrap, not the regression: its table holds, per
    // force (the 8 creep runs, in force order as in analysis.json), analysis.json's median and
    // intervals, and the script draws it.
    EXPECT_NE(g5.find("fig5_phi0.465_k5_late.dat"), std::string::npos) << g5;
    EXPECT_EQ(g5.find("w yerrorlines"), std::string::npos) << g5;
    EXPECT_NE(g5.find("fig5_phi0.465_k5_late.dat' every ::7::7 u 11:6:9:10 w yerrorbars"), std::string::npos)
        << g5;
    std::istringstream late(imd::test::slurp(root / "figs" / "fig5_phi0.465_k5_late.dat"));
    int row = 0;
    for (std::string line; std::getline(late, line);) {
      if (line.empty() || line[0] == '#') continue;
      double v[11];
      ASSERT_EQ(std::sscanf(line.c_str(), "%lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &v[0], &v[1], &v[2],
                            &v[3], &v[4], &v[5], &v[6], &v[7], &v[8], &v[9], &v[10]),
                11)
          << line;
      ASSERT_LT(static_cast<std::size_t>(row), booted.size()) << row;
      const json& jr = booted[row];
      const json& jb = jr["d_rms_bootstrap"];
      const json& ex = jb["expanded"];
      const json& pc = jb["percentile"];
      auto near = [](double a, const json& b) {
        return std::fabs(a - b.get<double>()) <= 1e-5 * std::max(1.0, std::fabs(b.get<double>()));
      };
      EXPECT_TRUE(near(v[0], jr["force"])) << line;
      EXPECT_TRUE(near(v[1], jb["t_from"])) << line;
      EXPECT_EQ(v[3], 6.0);
      EXPECT_TRUE(near(v[4], jb["all_seeds"])) << line;
      EXPECT_TRUE(near(v[5], pc["value"])) << line;
      EXPECT_TRUE(near(v[6], pc["ci"][0])) << line;
      EXPECT_TRUE(near(v[8], ex["ci"][0])) << line;
      EXPECT_TRUE(near(v[9], ex["ci"][1])) << line;
      EXPECT_GE(v[10], v[1]);  // the bar sits inside the late window
      EXPECT_LE(v[10], v[2]);
      EXPECT_LT(v[8], v[5]);
      EXPECT_GT(v[9], v[5]);
      ++row;
    }
    EXPECT_EQ(row, 8);
  }
  // A seed file off the ensemble's time grid is an error naming the file.
  {
    std::ofstream f(fs::path(dirs[0]) / "seed_099.csv");
    f << "t,dy,dz\n0,0,0\n0.7,1,1\n";
  }
  try {
    read_run(dirs[0]);
    ADD_FAILURE() << "no error for a short seed file";
  } catch (const imd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("seed_099.csv"), std::string::npos) << e.what();
  }
  fs::remove_all(root);
}

TEST(AnalysisCli, CreepFitOutsideItsBracketIsLabelled) {
  // Held (V = 0) up to F = 30, and above it a creep law whose threshold is F_c = 5: the fit over
  // the moving forces finds F_c = 5, below the largest stuck force. A law that puts F_c where the
  // intruder is seen held does not describe these forces, and the report must say so.
  const fs::path root = scratch();
  std::mt19937_64 rng(5);
  std::vector<std::string> dirs;
  for (double F : {1.0, 3.0, 10.0, 30.0, 50.0, 100.0, 300.0, 1000.0})
    dirs.push_back(write_creep_run(root, F, 2, rng, 5.0, 30.0));
  AnalyzeOptions o;
  o.out = (root / "analysis.json").string();
  std::string js;
  const std::string table = analyze_report(dirs, o, js);
  const json cr = json::parse(js)["groups"].at(0)["critical"];
  EXPECT_TRUE(cr["creep"].get<bool>()) << cr;
  EXPECT_EQ(cr["F_stuck"].get<double>(), 30.0);
  EXPECT_EQ(cr["F_moving"].get<double>(), 50.0);
  EXPECT_NEAR(value(cr["F_c"]), 5.0, 1e-3);
  EXPECT_FALSE(cr["F_c_in_bracket"].get<bool>()) << cr;
  const std::size_t row = table.find("\n| 0.465 | 5 | 30 x 15 x 15 | 8 | 4 / 4 / 0 | 30 | 50 |");
  ASSERT_NE(row, std::string::npos) << table;
  const std::string line = table.substr(row + 1, table.find('\n', row + 1) - row - 1);
  EXPECT_NE(line.find("(outside the bracket: the law does not fit these forces)"), std::string::npos) << line;

  // The same law with its threshold inside the bracket (F_c = 40) carries no such label.
  const fs::path inside = root / "inside";
  std::vector<std::string> in_dirs;
  for (double F : {1.0, 3.0, 10.0, 30.0, 50.0, 100.0, 300.0, 1000.0})
    in_dirs.push_back(write_creep_run(inside, F, 2, rng));
  o.out = (root / "inside.json").string();
  std::string js_in;
  const std::string table_in = analyze_report(in_dirs, o, js_in);
  EXPECT_TRUE(json::parse(js_in)["groups"].at(0)["critical"]["F_c_in_bracket"].get<bool>());
  EXPECT_NE(table_in.find("## Creep: critical force"), std::string::npos);
  EXPECT_EQ(table_in.find("outside the bracket"), std::string::npos) << table_in;
  fs::remove_all(root);
}

TEST(AnalysisCli, CreepFitTheDataRejectIsDrawnDashedAndSaysSo) {
  // The law of the test above with its threshold in the bracket (F_c = 40), but the point at
  // F = 300 30% faster than the law (10 standard errors): a fit with a bracketed F_c that the chi2 rejects. Fig. 3
  // draws it dashed and says "rejected" rather than showing a good-looking F_c and beta.
  const fs::path root = scratch();
  std::mt19937_64 rng(7);
  std::vector<std::string> dirs;
  for (double F : {1.0, 3.0, 10.0, 30.0, 50.0, 100.0, 300.0, 1000.0})
    dirs.push_back(write_creep_run(root, F, 2, rng, 40.0, 0.0, F == 300.0 ? 1.3 : 1.0));
  AnalyzeOptions o;
  o.out = (root / "analysis.json").string();
  std::string js;
  analyze_report(dirs, o, js);
  const json cr = json::parse(js)["groups"].at(0)["critical"];
  ASSERT_TRUE(cr["F_c_in_bracket"].get<bool>()) << cr;
  FiguresOptions fo;
  fo.out = (root / "figs").string();
  fo.render = false;
  make_figures(dirs, fo);
  const std::string gp = imd::test::slurp(root / "figs" / "fig3_phi0.465.gp");
  const std::size_t at = gp.find("creep fit: F_c = ");
  ASSERT_NE(at, std::string::npos) << gp;
  const std::string curve = gp.substr(gp.rfind("w l", at), gp.find('\n', at) - gp.rfind("w l", at));
  EXPECT_NE(curve.find("rejected by χ²"), std::string::npos) << curve;
  EXPECT_NE(curve.find("dt 2"), std::string::npos) << curve;
  fs::remove_all(root);
}

TEST(AnalysisCli, BoxLengthsKeptApartInTheReportAndTheFigures) {
  // phi = 0.3, k = 5 in a 30-long box and a 120-long one whose crossover force is 3x larger (as
  // if the wake had moved it), 8 forces each; phi = 0.1 in the 30-long box only.
  const fs::path root = scratch();
  std::mt19937_64 rng(120);
  std::vector<std::string> dirs;
  std::vector<double> forces;
  for (int i = 0; i < 8; ++i) forces.push_back(0.1 * std::pow(1e5, i / 7.0));
  for (double F : forces) dirs.push_back(write_run(root, 0.3, F, rng, 30.0));
  for (double F : forces) dirs.push_back(write_run(root, 0.3, F, rng, 120.0, 3.0));
  for (double F : forces) dirs.push_back(write_run(root, 0.1, F, rng, 30.0));
  AnalyzeOptions o;
  o.out = (root / "analysis.json").string();
  std::string js;
  const std::string table = analyze_report(dirs, o, js);

  const json j = json::parse(js);
  // Three groups, each with its own exact crossover.
  ASSERT_EQ(j["groups"].size(), 3u);
  int long_boxes = 0, short_boxes = 0;
  for (const json& g : j["groups"]) {
    EXPECT_EQ(g["forces"], 8);
    if (g["box"] == json({120, 15, 15})) {
      ++long_boxes;
      EXPECT_NEAR(value(g["crossover_free"]["F_cross"]), 3.0 * kVc / mobility(0.3),
                  1e-3 * 3.0 * kVc / mobility(0.3));
    }
    short_boxes += g["box"] == json({30, 15, 15});
  }
  EXPECT_EQ(long_boxes, 1);
  EXPECT_EQ(short_boxes, 2);
  EXPECT_NE(table.find("| 0.3 | 5 | 120 x 15 x 15 | 8 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| 0.3 | 5 | 30 x 15 x 15 | 8 |"), std::string::npos) << table;
  // V_cross against phi: the 30-long box has two phi, the 120-long one a single phi (no row).
  ASSERT_EQ(j["crossover_vs_phi"].size(), 1u);
  EXPECT_EQ(j["crossover_vs_phi"][0]["k"], 5);
  EXPECT_EQ(j["crossover_vs_phi"][0]["box"], json({30, 15, 15}));
  EXPECT_EQ(j["crossover_vs_phi"][0]["phis"], 2);

  // The box-length comparison: phi = 0.3 only, two lengths, every force in both.
  EXPECT_NE(table.find("## V_s(F) against the box length Lx"), std::string::npos) << table;
  EXPECT_NE(table.find("### phi = 0.3, k = 5, xi = unknown, cross-section 15 x 15: Lx = 30, 120"),
            std::string::npos)
      << table;
  ASSERT_EQ(j["box_lengths"].size(), 1u);
  const json& bl = j["box_lengths"][0];
  EXPECT_EQ(bl["cross_section"], json({15, 15}));
  ASSERT_EQ(bl["lengths"].size(), 2u);
  // Its local exponents are those of the runs written: between the two largest forces of the
  // 120-long box, ln(V2/V1)/ln(F2/F1) of the crossover form.
  const double Fc = 3.0 * kVc / mobility(0.3);
  const double V1 = crossover_model(forces[6], Fc, kVc, 1.0, 0.5, 2.0),
               V2 = crossover_model(forces[7], Fc, kVc, 1.0, 0.5, 2.0);
  const json& l120 = bl["lengths"][1];
  EXPECT_EQ(l120["Lx"], 120);
  EXPECT_NEAR(value(l120["local_slopes"].at(6)["slope"]), std::log(V2 / V1) / std::log(forces[7] / forces[6]),
              1e-6);
  EXPECT_NEAR(value(l120["local_slopes"].at(6)["slope"]), 0.5, 0.1);
  for (double F : forces) {
    char want[64];
    std::snprintf(want, sizeof want, "\n| %.6g | ", F);
    EXPECT_NE(table.find(want), std::string::npos) << want;
  }

  // Figures: where one phi has two boxes the names carry the box; elsewhere they stay.
  FiguresOptions fo;
  fo.out = (root / "figs").string();
  fo.render = false;
  const FiguresResult fr = make_figures(dirs, fo);
  std::vector<std::string> names;
  for (const auto& f : fr.figures) names.push_back(f.name);
  for (const char* want : {"fig3_phi0.3_L30x15x15", "fig3_phi0.3_L120x15x15", "fig2_phi0.3_k5_L120x15x15",
                           "fig5_phi0.3_k5_L30x15x15", "fig3_phi0.1", "fig2_phi0.1_k5"})
    EXPECT_NE(std::find(names.begin(), names.end(), want), names.end()) << want;
  EXPECT_EQ(std::find(names.begin(), names.end(), "fig3_phi0.3"), names.end());
  const std::string gp = imd::test::slurp(root / "figs" / "fig3_phi0.3_L120x15x15.gp");
  EXPECT_NE(gp.find("φ = 0.3, box 120 × 15 × 15"), std::string::npos) << gp;
  fs::remove_all(root);
}

TEST(AnalysisCli, OneSeedRunsCarryNullAndStayOutOfTheFits) {
  // A sweep of one seed per force: its summaries say V_s_se = null. analyze reads them, reports
  // each V_s without an error ("n/a"), fits nothing, says why, and keeps null in analysis.json.
  const fs::path root = scratch();
  std::mt19937_64 rng(1);
  std::vector<std::string> dirs;
  for (double F : {1.0, 10.0, 100.0, 1000.0}) {
    dirs.push_back(write_run(root, 0.3, F, rng));
    const fs::path sp = fs::path(dirs.back()) / "summary.json";
    json s = imd::read_json_file(sp.string());
    s["V_s_se"] = nullptr, s["T_s_se"] = nullptr, s["seeds"] = 1;
    imd::write_json_file(sp.string(), s);
  }
  AnalyzeOptions o;
  o.out = (root / "analysis.json").string();
  std::string js;
  std::string table;
  ASSERT_NO_THROW(table = analyze_report(dirs, o, js));
  const json j = json::parse(js);
  EXPECT_EQ(j["without_standard_error"].size(), 4u);
  for (const json& r : j["runs"]) EXPECT_TRUE(r["V_s_se"].is_null()) << r["dir"];
  ASSERT_EQ(j["groups"].size(), 1u);
  EXPECT_EQ(j["groups"][0]["left_out_of_weighted_fits"].size(), 4u);
  EXPECT_FALSE(j["groups"][0]["crossover_free"]["ok"].get<bool>());
  EXPECT_NE(table.find("have no standard error (one seed)"), std::string::npos) << table;
  EXPECT_NE(table.find(" +- n/a |"), std::string::npos) << table;
  EXPECT_EQ(table.find("nan"), std::string::npos) << table;
  fs::remove_all(root);
}
