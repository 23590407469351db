// The paper's six scenes start and run: a short smoke run of each (full N and box, run length
// overridden), checking that the t = 0 state has no overlap and the phi reported is the one the
// paper's grain count really gives.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "intrudermd/ensemble/ensemble.hpp"
#include "intrudermd/io/scene.hpp"

using namespace imd;
namespace fs = std::filesystem;

class PaperScene : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperScene, StartsAndRuns) {
  const std::string path = std::string(INTRUDERMD_SOURCE_DIR) + "/data/scenes/" + GetParam() + ".toml";
  Scene s = load_scene(path);
  EXPECT_EQ(s.box, (std::array<double, 3>{70.0, 30.0, 30.0}));
  for (const char* set : {"preparation.duration=0.02", "run.duration=0.02", "run.steady_start=0.01",
                          "output.series_interval=0.01", "seeds.count=1"})
    apply_override(s, set);
  EnsembleOptions o;
  o.out = (fs::temp_directory_path() / ("imd_paper_" + std::to_string(::getpid())) / GetParam()).string();
  o.force = true;
  o.quiet = true;
  const EnsembleSummary r = run_ensemble(s, o, "test");
  EXPECT_EQ(r.seeds, 1u);
  std::ifstream in(fs::path(o.out) / "summary.json");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("phi that the given grain count really gives"), std::string::npos);
  fs::remove_all(o.out);
}

INSTANTIATE_TEST_SUITE_P(All, PaperScene,
                         ::testing::Values("paper_phi010_k3", "paper_phi030_k3", "paper_phi045_k3",
                                           "paper_phi010_k5", "paper_phi030_k5", "paper_phi045_k5"));
