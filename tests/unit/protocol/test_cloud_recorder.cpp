// The cloud recorder in a seed's run (cloud_recorder.hpp): sampling the cloud changes no bit of
// the trajectory; it samples every cloud.interval over the steady window; a run stopped and resumed
// from its checkpoints writes the same cloud file, byte for byte, as an uninterrupted one; the
// ensemble merges the seeds' clouds and run.json lists the files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "intrudermd/analysis/cloud_table.hpp"
#include "intrudermd/base/errors.hpp"
#include "intrudermd/ensemble/ensemble.hpp"
#include "intrudermd/io/scene.hpp"
#include "intrudermd/io/seed_outputs.hpp"
#include "intrudermd/protocol/protocol.hpp"
#include "support.hpp"

namespace fs = std::filesystem;

namespace {

imd::Scene cloud_scene(bool on) {
  imd::Scene s = imd::default_scene();
  for (const char* set :
       {"box.lengths=[10.0,8.0,8.0]", "preparation.duration=2.0", "run.duration=3.0", "run.steady_start=1.0",
        "drive.force=50.0", "output.series_interval=0.25", "cloud.behind=5.0", "cloud.ahead=5.0",
        "cloud.radius=4.0", "cloud.dx=1.0", "cloud.dr=1.0", "cloud.width=0.5"})
    imd::apply_override(s, set);
  if (on) imd::apply_override(s, "cloud.interval=0.25");
  imd::validate(s);
  return s;
}

class CloudRun : public ::testing::Test {
 protected:
  void SetUp() override {
    root = imd::test::scratch_dir("cloudrun");
    fs::create_directories(root / "ref");
    ref = imd::run_seed(on, 0, imd::test::resumable_seed_output(root / "ref"));
  }
  void TearDown() override { fs::remove_all(root); }
  imd::Scene on = cloud_scene(true);
  fs::path root;
  imd::SeedResult ref;
};

}  // namespace

TEST_F(CloudRun, SamplingChangesNoBitOfTheTrajectory) {
  fs::create_directories(root / "off");
  const imd::SeedResult off =
      imd::run_seed(cloud_scene(false), 0, imd::test::resumable_seed_output(root / "off"));
  ASSERT_EQ(off.rows.size(), ref.rows.size());
  EXPECT_EQ(std::memcmp(off.rows.data(), ref.rows.data(), ref.rows.size() * sizeof(imd::SeriesRow)), 0);
  EXPECT_EQ(imd::test::slurp(root / "off" / "seed_000_final.xyz"),
            imd::test::slurp(root / "ref" / "seed_000_final.xyz"));
  EXPECT_FALSE(off.cloud.written);
  EXPECT_FALSE(fs::exists(root / "off" / "seed_000_cloud.csv")) << "off: no recorder, no file";
  // t = 1, 1.25, ..., 3: nine samples.
  ASSERT_TRUE(ref.cloud.written);
  EXPECT_EQ(ref.cloud.samples, 9);
  const std::string csv = imd::test::slurp(root / "ref" / "seed_000_cloud.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "method,x,r,samples,grains,n,phi,u_x,u_r,T,contact_fraction,s_xx_kin,s_rr_kin,s_tt_kin,s_xr_kin,"
            "s_xx_con,s_rr_con,s_tt_con,s_xr_con");
  // 10 x 4 cells, bins and gaussian.
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 40);
  EXPECT_EQ(csv, imd::cloud_seed_csv(on, imd::cloud_sums(on, ref.cloud)));
}

TEST_F(CloudRun, AResumedRunWritesTheSameCloudFile) {
  const fs::path dir = root / "stopped";
  fs::create_directories(dir);
  imd::SeedOutput o = imd::test::resumable_seed_output(dir);
  o.stop_after_run_steps = 2345;  // before the window
  EXPECT_THROW(imd::run_seed(on, 0, o), imd::Interrupted);
  o.stop_after_run_steps = 3210;  // inside the window, between two samples
  EXPECT_THROW(imd::run_seed(on, 0, o), imd::Interrupted);
  o.stop_after_run_steps = -1;
  const imd::SeedResult r = imd::run_seed(on, 0, o);
  EXPECT_EQ(r.cloud.samples, ref.cloud.samples);
  EXPECT_EQ(r.cloud.sum, ref.cloud.sum);
  EXPECT_EQ(imd::test::slurp(dir / "seed_000_cloud.csv"),
            imd::test::slurp(root / "ref" / "seed_000_cloud.csv"));
  // The result file holds the sums bit for bit.
  const imd::SeedResult back = imd::read_seed_result((dir / "seed_000.result").string());
  EXPECT_EQ(back.cloud.sum, ref.cloud.sum);
}

TEST(CloudEnsemble, TheSeedsCloudsAreMergedAndListedInRunJson) {
  const fs::path root = imd::test::scratch_dir("cloudens");
  imd::Scene s = cloud_scene(true);
  imd::apply_override(s, "seeds.count=2");
  imd::EnsembleOptions opt;
  opt.out = (root / "run").string();
  opt.threads = 1, opt.jobs = 1, opt.quiet = true;
  imd::run_ensemble(s, opt, "test");
  const fs::path run = root / "run";
  std::ifstream jf(run / "run.json");
  const nlohmann::json j = nlohmann::json::parse(jf);
  const auto& files = j.at("files");
  ASSERT_TRUE(files.contains("seed_NNN_cloud.csv"));
  EXPECT_EQ(files["seed_NNN_cloud.csv"]["files"].size(), 2u);
  EXPECT_EQ(files["seed_NNN_cloud.csv"]["files"]["seed_001_cloud.csv"]["samples"], 9);
  EXPECT_EQ(files["ensemble_cloud.csv"]["seeds"], 2);
  // One cell's n: the mean of the two seeds' and their standard error.
  auto cell = [](const fs::path& p, int line, int column) {
    std::istringstream in(imd::test::slurp(p));
    std::string l;
    for (int k = 0; k <= line; ++k) std::getline(in, l);
    std::istringstream fields(l);
    std::string f;
    for (int k = 0; k <= column; ++k) std::getline(fields, f, ',');
    return std::stod(f);
  };
  // A gaussian cell beside the intruder (x = 0.5, r = 2.5): n is column 5 of a seed's file, and
  // n, n_se columns 6, 7 of the ensemble's.
  const int row = 1 + 40 + 5 * 4 + 2;
  const double a = cell(run / "seed_000_cloud.csv", row, 5), b = cell(run / "seed_001_cloud.csv", row, 5);
  EXPECT_GT(a + b, 0.0);
  EXPECT_NEAR(cell(run / "ensemble_cloud.csv", row, 6), 0.5 * (a + b), 1e-8 * (a + b));
  EXPECT_NEAR(cell(run / "ensemble_cloud.csv", row, 7), 0.5 * std::abs(a - b), 1e-6 * (a + b));
  fs::remove_all(root);
}
