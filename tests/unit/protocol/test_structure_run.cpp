// The structure recorder in a seed's run (a scene without intruder): it changes no bit of the
// trajectory, a run stopped and resumed (or resumed after a crash from an older checkpoint)
// writes the same bytes, and the seeds' files merge into the ensemble's with their errors.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "intrudermd/ensemble/ensemble.hpp"
#include "intrudermd/io/json_file.hpp"
#include "intrudermd/io/scene.hpp"
#include "intrudermd/protocol/protocol.hpp"
#include "support.hpp"

namespace {

namespace fs = std::filesystem;

imd::Scene scene(bool structure) {
  imd::Scene s = imd::default_scene();
  for (const char* set : {"box.lengths=[10.0,8.0,8.0]", "grains.phi=0.3", "intruder.k=0.0",
                          "preparation.duration=2.0", "run.duration=4.0", "run.steady_start=1.0",
                          "output.series_interval=0.25", "output.snapshot_interval=0.75"})
    imd::apply_override(s, set);
  if (structure) {
    imd::apply_override(s, "structure.msd_interval=0.5");
    imd::apply_override(s, "structure.msd_per_decade=4");
    imd::apply_override(s, "structure.crystal_interval=0.3");
  }
  return s;
}

std::string files(const fs::path& dir, const std::vector<std::string>& names) {
  std::string all;
  for (const std::string& f : names) all += f + ":" + imd::test::slurp(dir / f);
  return all;
}

const std::vector<std::string> kTrajectory{"seed_000.csv", "seed_000_final.xyz", "seed_000_traj.xyz"};
const std::vector<std::string> kStructure{"seed_000_msd.csv", "seed_000_crystal.csv"};

std::vector<std::vector<double>> read_csv(const fs::path& p, std::string& header) {
  std::istringstream in(imd::test::slurp(p));
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::istringstream f(line);
    for (std::string v; std::getline(f, v, ',');) row.push_back(v.empty() ? NAN : std::stod(v));
    rows.push_back(row);
  }
  return rows;
}

class StructureRun : public ::testing::Test {
 protected:
  void SetUp() override {
    root = imd::test::scratch_dir("structure_run");
    fs::create_directories(root / "ref");
    ref = imd::run_seed(scene(true), 0, imd::test::resumable_seed_output(root / "ref"));
  }
  void TearDown() override { fs::remove_all(root); }
  fs::path root;
  imd::SeedResult ref;
};

TEST_F(StructureRun, WritesItsRowsAndChangesNoBitOfTheTrajectory) {
  fs::create_directories(root / "off");
  imd::run_seed(scene(false), 0, imd::test::resumable_seed_output(root / "off"));
  EXPECT_EQ(files(root / "off", kTrajectory), files(root / "ref", kTrajectory));
  EXPECT_FALSE(fs::exists(root / "off" / "seed_000_msd.csv")) << "off writes nothing";
  EXPECT_FALSE(fs::exists(root / "off" / "seed_000_crystal.csv"));

  std::string header;
  const auto msd = read_csv(root / "ref" / "seed_000_msd.csv", header);
  EXPECT_EQ(header, "t,msd,msd_x,alpha2,F_s");
  // 1000 steps per 0.5: 4 per decade from one step (1, 2, 3, 6, 10, 18, 32, 56, 100, 178, 316,
  // 562), then 1000, 2000, ..., 8000.
  ASSERT_EQ(msd.size(), 12u + 8u);
  EXPECT_DOUBLE_EQ(msd[0][0], 0.0005);
  EXPECT_DOUBLE_EQ(msd.back()[0], 4.0);
  for (std::size_t i = 1; i < msd.size(); ++i) {
    EXPECT_GT(msd[i][0], msd[i - 1][0]);
    EXPECT_GT(msd[i][1], 0.0);
    EXPECT_LE(msd[i][4], 1.0);
  }
  EXPECT_LT(msd[0][1], 1e-3) << "one step: nearly no displacement";
  const auto crystal = read_csv(root / "ref" / "seed_000_crystal.csv", header);
  EXPECT_EQ(header, "t,q6,solid_fraction,neighbours");
  ASSERT_EQ(crystal.size(), 14u);  // t = 0, 0.3, ..., 3.9
  EXPECT_EQ(crystal[0][0], 0.0);
  EXPECT_DOUBLE_EQ(crystal[13][0], 3.9);
}

TEST_F(StructureRun, StoppedAndResumedWritesTheSameBytes) {
  const fs::path dir = root / "stopped";
  fs::create_directories(dir);
  imd::SeedOutput o = imd::test::resumable_seed_output(dir);
  o.stop_after_run_steps = 2345;
  EXPECT_THROW(imd::run_seed(scene(true), 0, o), imd::Interrupted);
  o.stop_after_run_steps = 5001;
  EXPECT_THROW(imd::run_seed(scene(true), 0, o), imd::Interrupted);
  o.stop_after_run_steps = -1;
  imd::run_seed(scene(true), 0, o);
  EXPECT_EQ(files(dir, kStructure), files(root / "ref", kStructure));
  EXPECT_EQ(files(dir, kTrajectory), files(root / "ref", kTrajectory));
}

TEST_F(StructureRun, AfterACrashTheRowsPastTheCheckpointAreCutAndRedone) {
  const fs::path dir = root / "crashed";
  fs::create_directories(dir);
  imd::SeedOutput o = imd::test::resumable_seed_output(dir);
  o.checkpoint_every = 1.0;       // every 2000 steps
  o.stop_after_run_steps = 5100;  // newest checkpoint at 5100, the one before at 4000
  EXPECT_THROW(imd::run_seed(scene(true), 0, o), imd::Interrupted);
  fs::resize_file(dir / "seed_000.ckpt", fs::file_size(dir / "seed_000.ckpt") / 2);  // torn
  o.stop_after_run_steps = -1;
  o.checkpoint_every = 0.0;
  o.warn = [](const std::string&) {};
  imd::run_seed(scene(true), 0, o);
  EXPECT_EQ(files(dir, kStructure), files(root / "ref", kStructure)) << "rows lost or duplicated";

  // A structure file shorter than its checkpoint says is refused, never continued with rows lost.
  const fs::path cut = root / "cut";
  fs::create_directories(cut);
  imd::SeedOutput c = imd::test::resumable_seed_output(cut);
  c.stop_after_run_steps = 3100;
  EXPECT_THROW(imd::run_seed(scene(true), 0, c), imd::Interrupted);
  fs::resize_file(cut / "seed_000_crystal.csv", 40);
  c.stop_after_run_steps = -1;
  try {
    imd::run_seed(scene(true), 0, c);
    FAIL() << "resumed with rows missing";
  } catch (const imd::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("seed_000_crystal.csv: shorter"), std::string::npos) << e.what();
  }
}

// Two seeds merged: each column's mean and standard error at every row, listed in run.json.
TEST_F(StructureRun, SeedsMergeIntoTheEnsembleFiles) {
  const fs::path dir = root / "ensemble";
  fs::create_directories(dir);
  std::vector<imd::SeedResult> results;
  for (std::size_t i = 0; i < 2; ++i)
    results.push_back(imd::run_seed(scene(true), i, imd::test::resumable_seed_output(dir)));
  imd::write_ensemble_outputs(scene(true), dir.string(), results, 1, 1, 1.0, "test");
  std::string h0, h1, he;
  const auto a = read_csv(dir / "seed_000_msd.csv", h0);
  const auto b = read_csv(dir / "seed_001_msd.csv", h1);
  const auto e = read_csv(dir / "msd_ensemble.csv", he);
  EXPECT_EQ(he, "t,msd,msd_se,msd_x,msd_x_se,alpha2,alpha2_se,F_s,F_s_se,seeds");
  ASSERT_EQ(e.size(), a.size());
  for (std::size_t k = 0; k < e.size(); ++k) {
    EXPECT_EQ(e[k][0], a[k][0]);
    for (std::size_t c = 1; c <= 4; ++c) {
      const double mean = 0.5 * (a[k][c] + b[k][c]);
      EXPECT_NEAR(e[k][2 * c - 1], mean, 1e-8 * std::abs(mean)) << "row " << k << " column " << c;
      // Two seeds: se = |x0 - x1| / 2.
      EXPECT_NEAR(e[k][2 * c], 0.5 * std::abs(a[k][c] - b[k][c]), 1e-3 * std::abs(a[k][c] - b[k][c]) + 1e-12);
    }
    EXPECT_EQ(e[k][9], 2.0);
  }
  const auto crystal = read_csv(dir / "crystal_ensemble.csv", he);
  EXPECT_EQ(he, "t,q6,q6_se,solid_fraction,solid_fraction_se,neighbours,neighbours_se,seeds");
  EXPECT_EQ(crystal.size(), 14u);
  const imd::Json run = imd::read_json_file((dir / "run.json").string());
  for (const char* f :
       {"seed_NNN_msd.csv", "msd_ensemble.csv", "seed_NNN_crystal.csv", "crystal_ensemble.csv"})
    EXPECT_TRUE(run["files"].contains(f)) << f;

  // Seeds sampled at other times are refused, not averaged.
  std::string text = imd::test::slurp(dir / "seed_001_msd.csv");
  text.replace(text.find("\n5e-04,") + 1, 5, "6e-04");
  std::ofstream(dir / "seed_001_msd.csv") << text;
  try {
    imd::write_ensemble_outputs(scene(true), dir.string(), results, 1, 1, 1.0, "test");
    FAIL() << "merged rows of different times";
  } catch (const imd::IoError& e) {
    EXPECT_NE(std::string(e.what()).find("seed_001_msd.csv: its row 1 is at t = 6e-04"), std::string::npos)
        << e.what();
  }
}

}  // namespace
