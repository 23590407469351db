// analyze's structure table on synthetic msd_ensemble.csv and crystal_ensemble.csv with known
// answers: MSD = 0.3 t^1.5 (late exponent 1.5), an alpha2 peak at a chosen row, a solid fraction
// of 0.1 at the first row and 0.4 at the last.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "intrudermd/analysis/seed_stats.hpp"
#include "intrudermd/analysis/structure_summary.hpp"
#include "intrudermd/base/errors.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using namespace imd::analysis;

namespace {

// A run directory without an intruder, 4 seeds, its structure tables from t = 0.5 to 200.
fs::path structure_run(const std::string& name) {
  const fs::path d = imd::test::scratch_dir(name);
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "summary.json") << nlohmann::json{{"phi", 0.4},         {"force", 0.0},    {"V_s", 0.0},
                                                      {"V_s_se", 0.0},      {"intruder_k", 0}, {"seeds", 4},
                                                      {"box", {30, 15, 15}}}
                                           .dump();
  std::ofstream(d / "run.json") << "{}";
  std::ofstream(d / "ensemble.csv") << "t,V_mean,V_se,d_rms,d_rms_se\n0,0,0,0,0\n1,0,0,0,0\n";
  std::ofstream m(d / "msd_ensemble.csv");
  m.precision(17);
  m << "t,msd,msd_se,msd_x,msd_x_se,alpha2,alpha2_se,F_s,F_s_se,seeds\n";
  // alpha2 peaks at t = 12 with 0.8 +- 0.05.
  for (double t : {0.5, 1.0, 9.0, 12.0, 19.0, 21.0, 48.0, 90.0, 110.0, 200.0}) {
    const double msd = 0.3 * std::pow(t, 1.5);
    m << t << ',' << msd << ',' << 0.01 * msd << ",0,0," << (t == 12.0 ? 0.8 : 0.1) << ",0.05,1,0,4\n";
  }
  m.close();
  std::ofstream(d / "crystal_ensemble.csv")
      << "t,q6,q6_se,solid_fraction,solid_fraction_se,neighbours,neighbours_se,seeds\n"
      << "0,0.02,0.001,0.1,0.01,8,0.1,4\n100,0.03,0.001,0.25,0.02,8,0.1,4\n200,0.05,0.001,0.4,0.02,8,0.1,4\n";
  return d;
}

}  // namespace

TEST(StructureSummary, ReadsTheMsdItsLateExponentTheAlpha2PeakAndTheSolidFraction) {
  const fs::path d = structure_run("structure_summary");
  const StructureSummary s = structure_summary(d.string());
  ASSERT_TRUE(s.msd);
  ASSERT_TRUE(s.crystal);
  // The rows nearest 10, 50, 100 and 200: 9, 48, 90 (110 is as near; the first is kept), 200.
  ASSERT_EQ(s.msd_at.size(), 4u);
  const double want_t[] = {9.0, 48.0, 90.0, 200.0};
  const double q = t_quantile(0.95, 4);  // 4 seeds: 3.18
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(s.msd_at[i].t, want_t[i]);
    const double msd = 0.3 * std::pow(want_t[i], 1.5);
    EXPECT_NEAR(s.msd_at[i].value.value, msd, 1e-12 * msd);
    EXPECT_NEAR(s.msd_at[i].value.hi - s.msd_at[i].value.value, q * 0.01 * msd, 1e-9 * msd);
  }
  // The last decade: t = 19 (nearest 20) to 200; exponent 1.5, error 0.01 sqrt 2 / ln(200/19).
  EXPECT_EQ(s.exponent_from, 19.0);
  EXPECT_EQ(s.exponent_to, 200.0);
  EXPECT_NEAR(s.late_exponent.value, 1.5, 1e-12);
  EXPECT_NEAR(s.late_exponent.se, 0.01 * std::sqrt(2.0) / std::log(200.0 / 19.0), 1e-12);
  EXPECT_EQ(s.late_exponent.dof, 3.0);
  EXPECT_EQ(s.alpha2_peak.t, 12.0);
  EXPECT_DOUBLE_EQ(s.alpha2_peak.value.value, 0.8);
  EXPECT_NEAR(s.alpha2_peak.value.lo, 0.8 - q * 0.05, 1e-12);
  EXPECT_EQ(s.solid_first.t, 0.0);
  EXPECT_DOUBLE_EQ(s.solid_first.value.value, 0.1);
  EXPECT_NEAR(s.solid_first.value.hi, 0.1 + q * 0.01, 1e-12);
  EXPECT_EQ(s.solid_last.t, 200.0);
  EXPECT_DOUBLE_EQ(s.solid_last.value.value, 0.4);
  EXPECT_NEAR(s.solid_last.value.lo, 0.4 - q * 0.02, 1e-12);
  fs::remove_all(d);
}

TEST(StructureSummary, AnalyzePrintsTheTableAndWritesTheJson) {
  const fs::path d = structure_run("structure_analyze");
  AnalyzeOptions o;
  o.out = (d / "analysis.json").string();
  std::FILE* md = std::tmpfile();
  ASSERT_NE(md, nullptr);
  const nlohmann::json j = nlohmann::json::parse(analyze({d.string()}, o, md));
  std::rewind(md);
  std::string text;
  for (int c; (c = std::fgetc(md)) != EOF;) text.push_back(static_cast<char>(c));
  std::fclose(md);
  EXPECT_NE(text.find("## Structure against time"), std::string::npos) << text;
  EXPECT_NE(text.find("| 1.500 +- "), std::string::npos) << text;
  EXPECT_NE(text.find("(t 19 to 200)"), std::string::npos) << text;
  EXPECT_NE(text.find("0.4 +- 0.02 ["), std::string::npos) << text;
  const auto& st = j["runs"][0]["structure"];
  EXPECT_NEAR(st["late_exponent"]["value"].get<double>(), 1.5, 1e-9);
  EXPECT_EQ(st["alpha2_peak"]["t"].get<double>(), 12.0);
  EXPECT_EQ(st["msd_at"].size(), 4u);
  fs::remove_all(d);
}

TEST(StructureSummary, NothingWithoutTheTablesAndAClearErrorOnAMissingColumn) {
  const fs::path d = structure_run("structure_missing");
  fs::remove(d / "msd_ensemble.csv");
  fs::remove(d / "crystal_ensemble.csv");
  const StructureSummary none = structure_summary(d.string());
  EXPECT_FALSE(none.msd);
  EXPECT_FALSE(none.crystal);
  std::ofstream(d / "crystal_ensemble.csv") << "t,q6,seeds\n0,0.1,4\n";
  try {
    structure_summary(d.string());
    FAIL() << "no error on a table without solid_fraction";
  } catch (const imd::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("crystal_ensemble.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("solid_fraction"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}
