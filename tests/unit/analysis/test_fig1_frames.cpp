// Fig. 1 in both frames on a run with a known answer: two seeds' field files in the grains' COM
// frame with the lab COM velocity noted in run.json; the table states the aligned fraction in
// each frame over the seeds and the drift-alone fraction of drift_aligned_fraction.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "intrudermd/analysis/figures.hpp"

namespace fs = std::filesystem;
using namespace imd::analysis;

TEST(Fig1Frames, TableStatesTheAlignedFractionInBothFramesAndFromTheDrift) {
  const fs::path root = fs::temp_directory_path() / ("imd_fig1_frames_" + std::to_string(::getpid()));
  fs::remove_all(root);
  const fs::path d = root / "run";
  fs::create_directories(d);
  std::ofstream(d / "summary.json")
      << nlohmann::json{{"phi", 0.1},      {"force", 10.0},       {"V_s", 1.0},
                        {"V_s_se", 0.1},   {"T_s", 3.0},          {"seeds", 2},
                        {"intruder_k", 3}, {"box", {30, 15, 15}}, {"steady_window", {0, 4}}}
             .dump();
  std::ofstream e(d / "ensemble.csv");
  e << "t,V_mean,V_se,d_rms,d_rms_se\n";
  for (int i = 0; i <= 4; ++i) e << i << ",1,0.1," << 0.1 * i << ",0.01\n";
  e.close();
  // COM-frame velocities: seed 1 has (1,0,0) aligned and (0,1,0), (-1,0,0) not: 1/3 in the COM
  // frame; with the lab COM velocity (2, 0, 0) added, (3,0,0) and (1,0,0) are aligned, (2,1,0) at
  // 26.6 deg (< 36 deg) too: 3/3. Seed 2: (0,1,0), (0,0,1): 0/2; lab (1,0,0) added: (1,1,0) at
  // 45 deg not, (1,0,1) not: 0/2.
  auto field = [&](const char* name, const std::vector<std::array<double, 3>>& v) {
    std::ofstream f(d / name);
    f << "id,rx,ry,rz,vx,vy,vz,aligned\n";
    for (std::size_t i = 0; i < v.size(); ++i)
      f << i << ",1,1,0," << v[i][0] << "," << v[i][1] << "," << v[i][2] << ",0\n";
  };
  field("seed_001_field.csv", {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}});
  field("seed_002_field.csv", {{0, 1, 0}, {0, 0, 1}});
  nlohmann::json files = {{"seed_001_field.csv", {{"seed", 1}, {"t", 4}, {"lab_com_velocity", {2, 0, 0}}}},
                          {"seed_002_field.csv", {{"seed", 2}, {"t", 4}, {"lab_com_velocity", {1, 0, 0}}}}};
  std::ofstream(d / "run.json")
      << nlohmann::json{{"files", {{"seed_NNN_field.csv", {{"files", files}}}}}}.dump();
  FiguresOptions o;
  o.out = (root / "fig").string();
  o.render = false;
  make_figures({d.string()}, o);
  std::string dat;
  for (const auto& p : fs::directory_iterator(o.out))
    if (p.path().filename().string().rfind("fig1", 0) == 0 && p.path().extension() == ".dat") {
      std::ifstream in(p.path());
      std::ostringstream s;
      s << in.rdbuf();
      dat = s.str();
    }
  ASSERT_FALSE(dat.empty());
  // Lab: 100% and 0% (mean 50%, t_1 12.71 x se 50%: [-585.3, 685.3]); COM: 33.3% and 0%; drift:
  // the seeds' mean v_x 1.5 at T_s 3.
  const double alone = drift_aligned_fraction(1.5, 3.0, 0.2 * std::numbers::pi);
  char want[128];
  std::snprintf(want, sizeof want, "drift alone (v_x 1.5, T_s 3): %.1f%%", 100 * alone);
  EXPECT_NE(dat.find("lab frame 50.0% [-585.3, 685.3]"), std::string::npos) << dat;
  EXPECT_NE(dat.find("grains' frame 16.7% [-195.1, 228.4]"), std::string::npos) << dat;
  EXPECT_NE(dat.find(want), std::string::npos) << dat;
  fs::remove_all(root);
}
