// The files of a run directory read back: CSV files start with their header (files of earlier
// versions, such as the committed results, with one '#' line before it), empty fields are
// unknown values, and JSON is read strictly.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "intrudermd/analysis/analysis.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/json_file.hpp"
#include "support.hpp"

using namespace imd;
using namespace imd::analysis;
namespace fs = std::filesystem;

namespace {

const fs::path kCommitted =
    fs::path(INTRUDERMD_SOURCE_DIR) / "data/results/fig3_phi030_k3_reduced/drive.force=1000.0";

// A run directory with the given ensemble.csv and seeds.csv text.
fs::path run_dir(const std::string& tag, const std::string& ensemble, const std::string& seeds) {
  const fs::path d = test::scratch_dir("run_files") / tag;
  fs::remove_all(d);
  fs::create_directories(d);
  std::ofstream(d / "run.json") << "{}\n";
  std::ofstream(d / "summary.json")
      << "{\"phi\": 0.3, \"force\": 10, \"V_s\": 1.5, \"V_s_se\": null, \"seeds\": 1, "
         "\"box\": [30, 15, 15]}\n";
  std::ofstream(d / "ensemble.csv") << ensemble;
  if (!seeds.empty()) std::ofstream(d / "seeds.csv") << seeds;
  return d;
}

std::string error_of(const fs::path& d) {
  try {
    read_run(d.string());
  } catch (const InputError& e) { return e.what(); }
  return "";
}

}  // namespace

TEST(RunFiles, ReadsTheCommittedResultsWithTheirOldFirstLine) {
  ASSERT_TRUE(fs::exists(kCommitted / "ensemble.csv")) << kCommitted;
  const RunData r = read_run(kCommitted.string());
  EXPECT_EQ(r.seeds, 8u);
  EXPECT_EQ(r.t.size(), 201u);  // 0 to 100 every 0.5
  EXPECT_EQ(r.t.front(), 0.0);
  EXPECT_EQ(r.V.front(), -0.0827668992);
  EXPECT_EQ(r.seed_V.size(), 8u);
  EXPECT_EQ(r.fields.size(), 8u);
  // Their field files say "lab frame" in that line.
  EXPECT_FALSE(field_in_com_frame(r.fields[0]));
}

TEST(RunFiles, HeaderFirstAndEmptyFieldsUnknown) {
  const std::string header = "t,V_mean,V_se,d_rms,d_rms_se,T_mean,T_se,seeds\n";
  const fs::path d = run_dir("header_first", header + "0,0.5,,0,,1,,1\n0.5,0.75,,0.1,,1,,1\n",
                             "index,seed,V_s,books_residual\n0,7,1.5,\n");
  const RunData r = read_run(d.string());
  ASSERT_EQ(r.t.size(), 2u);
  EXPECT_EQ(r.V[1], 0.75);
  EXPECT_TRUE(std::isnan(r.V_se[0]));             // one seed: no standard error
  EXPECT_TRUE(std::isnan(r.V_s_se));              // null in summary.json
  EXPECT_EQ(r.seed_V, std::vector<double>{1.5});  // a trailing empty field is a field
  // A field file of this version starts with its header: its velocities are in the COM frame.
  std::ofstream(d / "seed_000_field.csv") << "id,rx,ry,rz,vx,vy,vz,aligned\n0,1,0,0,1,0,0,1\n";
  EXPECT_TRUE(field_in_com_frame((d / "seed_000_field.csv").string()));
  std::ofstream(d / "seed_001_field.csv")
      << "# grains within 7.5 of the intruder at t = 100.000; velocities in the "
         "grains' centre-of-mass frame\nid,rx,ry,rz,vx,vy,vz,aligned\n";
  EXPECT_TRUE(field_in_com_frame((d / "seed_001_field.csv").string()));
}

TEST(RunFiles, RefusesWhatIsNotTheLayout) {
  const std::string header = "t,V_mean,V_se,d_rms,d_rms_se,T_mean,T_se,seeds\n";
  // One '#' line at the top, no more: a second would be read as the header.
  std::string e = error_of(run_dir("two_comments", "# a\n# b\n" + header + "0,1,,0,,1,,1\n", ""));
  EXPECT_NE(e.find("ensemble.csv: no header line"), std::string::npos) << e;
  e = error_of(run_dir("comment_inside", header + "0,1,,0,,1,,1\n# late\n", ""));
  EXPECT_NE(e.find("ensemble.csv:3: 1 fields, header has 8"), std::string::npos) << e;
  e = error_of(run_dir("word", header + "0,fast,,0,,1,,1\n", ""));
  EXPECT_NE(e.find("ensemble.csv:2: column V_mean: 'fast' is not a number"), std::string::npos) << e;
  e = error_of(run_dir("no_column", "t,V_mean,d_rms,d_rms_se\n0,1,0,0\n", ""));
  EXPECT_NE(e.find("ensemble.csv:1: no column V_se"), std::string::npos) << e;
}

TEST(RunFiles, JsonIsReadStrictly) {
  EXPECT_EQ(parse_json("{\"a\": [1, null, 2.5]}", "x.json")["a"][2], 2.5);
  for (const char* bad : {"{\"a\": 1, \"a\": 2}", "{\"a\": {\"b\": 1, \"b\": 1}}", "{\"a\": NaN}",
                          "{\"a\": 1,}", "{\"a\": 1", "{\"a\": Infinity}"}) {
    try {
      parse_json(bad, "x.json");
      ADD_FAILURE() << "accepted " << bad;
    } catch (const InputError& e) { EXPECT_EQ(std::string(e.what()).rfind("x.json: ", 0), 0u) << e.what(); }
  }
  // The same key in two objects is not a repeat.
  EXPECT_NO_THROW(
      parse_json("{\"a\": {\"k\": 1}, \"b\": {\"k\": 2}, \"c\": [{\"k\": 3}, {\"k\": 4}]}", "x.json"));
  // Numbers round-trip, NaN is written as null.
  const double third = 1.0 / 3.0, tiny = 4.9406564584124654e-324;
  const Json back = parse_json(json_text(Json{{"x", third}, {"y", tiny}, {"z", std::nan("")}}), "x.json");
  EXPECT_EQ(back["x"].get<double>(), third);
  EXPECT_EQ(back["y"].get<double>(), tiny);
  EXPECT_TRUE(back["z"].is_null());
}
