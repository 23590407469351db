// Sweeps end to end on a tiny scene: every point runs, complete seeds are skipped, an
// interrupted seed reruns and gives what an uninterrupted sweep gives, typos fail up front.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "intrudermd/base/errors.hpp"
#include "support.hpp"
#include "intrudermd/ensemble/sweep.hpp"

using namespace imd;
namespace fs = std::filesystem;

namespace {

fs::path scratch() { return test::scratch_dir("sweep"); }

using test::slurp;

fs::path write_files(const fs::path& d, const std::string& vary) {
  std::ofstream(d / "tiny.toml") << test::tiny_scene_toml(0.3, 0.1);
  std::ofstream(d / "sweep.toml")
      << "name = \"tiny\"\nscene = \"tiny.toml\"\n[set]\n\"drive.n_kick\" = 50\n[vary]\n"
      << vary;
  return d / "sweep.toml";
}

SweepOptions options(const fs::path& out, const fs::path& cache) {
  SweepOptions o;
  o.out = out.string();
  o.ensemble.cache = cache.string();
  o.ensemble.threads = 1;
  o.ensemble.jobs = 2;
  o.ensemble.quiet = true;
  return o;
}

}  // namespace

TEST(Sweep, RunsEveryPointSkipsCompleteOnesAndResumes) {
  const fs::path d = scratch() / "resume";
  fs::remove_all(d);
  fs::create_directories(d);
  const Sweep sw = load_sweep(write_files(d, "\"drive.force\" = [5.0, 50.0]\n").string());
  ASSERT_EQ(sw.points.size(), 2u);
  EXPECT_EQ(sw.points[0].label, "drive.force=5.0");
  const fs::path out = d / "out", cache = d / "cache";
  EXPECT_EQ(run_sweep(sw, options(out, cache), "test"), 2);
  const std::string first = slurp(out / "drive.force=50.0" / "seed_001.csv");
  EXPECT_NE(slurp(out / "sweep.csv").find("drive.force=50.0,50.0,1"), std::string::npos);
  // The two forces share their prepared states: one file per seed in the cache, not per point.
  std::size_t files = 0;
  for (auto& e : fs::directory_iterator(cache)) files += e.path().extension() == ".xyz";
  EXPECT_EQ(files, 2u);
  // Nothing to do the second time.
  EXPECT_EQ(run_sweep(sw, options(out, cache), "test"), 0);
  // Kill one seed of the second point before it finished (as kill -9 without a checkpoint would
  // leave it: no result file, no summary, a partial series) and resume: that seed alone reruns.
  fs::remove(out / "drive.force=50.0" / "summary.json");
  fs::remove(out / "drive.force=50.0" / "seed_001.result");
  std::ofstream(out / "drive.force=50.0" / "seed_001.csv", std::ios::app) << "garbage\n";
  EXPECT_EQ(run_sweep(sw, options(out, cache), "test"), 1);
  EXPECT_EQ(slurp(out / "drive.force=50.0" / "seed_001.csv"), first);
  EXPECT_TRUE(fs::exists(out / "drive.force=50.0" / "summary.json"));
}

// A point is merged as soon as its seeds are done, not when the whole sweep ends: a sweep that
// fails on its second point (here a stale scene.toml there, refused) leaves the first analysable.
TEST(Sweep, MergesEachPointWhenItsSeedsAreDone) {
  const fs::path d = scratch() / "per_point";
  fs::remove_all(d);
  fs::create_directories(d);
  const Sweep sw = load_sweep(write_files(d, "\"drive.force\" = [5.0, 50.0]\n").string());
  const fs::path out = d / "out";
  fs::create_directories(out / "drive.force=50.0");
  std::ofstream(out / "drive.force=50.0" / "scene.toml") << "# another scene\n";
  SweepOptions o = options(out, d / "cache");
  o.ensemble.jobs = 1;                                 // point 0's seeds first, then point 1's
  EXPECT_THROW(run_sweep(sw, o, "test"), InputError);  // the class of the point's own error
  EXPECT_TRUE(fs::exists(out / "drive.force=5.0" / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "drive.force=50.0" / "summary.json"));
}

TEST(Sweep, CartesianProductAndUpFrontChecks) {
  const fs::path d = scratch() / "checks";
  fs::remove_all(d);
  fs::create_directories(d);
  const Sweep sw =
      load_sweep(write_files(d, "\"drive.force\" = [1.0, 2.0]\n\"drive.xi\" = [0.5, 1.0, 2.0]\n").string());
  EXPECT_EQ(sw.points.size(), 6u);
  EXPECT_EQ(sw.points[5].label, "drive.force=2.0_drive.xi=2.0");
  EXPECT_EQ(point_scene(sw, sw.points[5]).xi, 2.0);
  EXPECT_EQ(point_scene(sw, sw.points[5]).n_kick, 50);
  EXPECT_THROW(load_sweep(write_files(d, "\"drive.forse\" = [1.0]\n").string()), InputError);
  EXPECT_THROW(load_sweep(write_files(d, "\"grains.phi\" = [0.2, 0.9]\n").string()), InputError);
  EXPECT_THROW(load_sweep(write_files(d, "\"drive.force\" = []\n").string()), InputError);
}

TEST(Sweep, CommittedSweepFilesAreValid) {
  // Every sweep in data/sweeps reads and every point's scene validates (keys, ranges, box).
  std::size_t files = 0;
  for (auto& e : fs::directory_iterator(fs::path(INTRUDERMD_SOURCE_DIR) / "data" / "sweeps")) {
    if (e.path().extension() != ".toml") continue;
    ++files;
    const fs::path cwd = fs::current_path();
    fs::current_path(INTRUDERMD_SOURCE_DIR);  // scenes resolve against data/scenes/
    EXPECT_NO_THROW({
      const Sweep sw = load_sweep(e.path().string());
      EXPECT_GT(sw.points.size(), 0u);
    }) << e.path();
    fs::current_path(cwd);
  }
  EXPECT_GT(files, 0u);
}
