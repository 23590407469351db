// Fig. 1 in both frames on a run with a known answer: two seeds' field files in the grains' COM
// frame with the lab COM velocity noted in run.json; the table states the aligned fraction in
// each frame over the seeds and the drift-alone fraction of drift_aligned_fraction, the figure
// draws a lab-frame panel under the COM one, and with the per-seed series the table adds the
// steady-window estimate of the lab-frame fraction (steady_lab_fraction).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "intrudermd/analysis/figures.hpp"
#include "support.hpp"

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
                        {"intruder_k", 3}, {"box", {30, 15, 15}}, {"steady_window", {2, 4}},
                        {"grains", 73}}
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
  // Series with v_g = (10 t - 27 V_x) / (73 + 27) = 0, 1.2, 2 at the window's rows t = 2, 3, 4.
  // Seed 1's COM velocities shifted by these: 1/3, 2/3 ((1.2,1,0) at 39.8 deg is not), 3/3:
  // mean 2/3; seed 2's: 0, 0, 1 ((2,1,0) at 26.6 deg): mean 1/3.
  for (const char* name : {"seed_001.csv", "seed_002.csv"}) {
    std::ofstream f(d / name);
    f.precision(17);
    f << "t,V_x,dy,dz\n0,0,0,0\n1,0,0,0\n2," << 20.0 / 27 << ",0,0\n3," << -90.0 / 27 << ",0,0\n4,"
      << -160.0 / 27 << ",0,0\n";
  }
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
  // Pooled over the seeds: 1 of 5 aligned in the COM frame, 3 of 5 in the lab frame; seed 1's rows
  // carry both frames' unit velocities, the lab one of (0,1,0) + (2,0,0) being (2,1,0)/sqrt 5.
  EXPECT_NE(dat.find("# aligned over all 2 seeds: 1 of 5; in the lab frame: 3 of 5"), std::string::npos)
      << dat;
  EXPECT_NE(dat.find("\n1 1 0 1 0 0.894427191 0.4472135955 1\n"), std::string::npos) << dat;
  // The steady-window estimate: seeds 2/3 and 1/3 (t_1 12.71 x se 16.7%), the drift alone the
  // closed form's mean over v_g = 0, 1.2, 2, the same for both seeds.
  const double steady_alone = (drift_aligned_fraction(0.0, 3.0, 0.2 * std::numbers::pi) +
                               drift_aligned_fraction(1.2, 3.0, 0.2 * std::numbers::pi) +
                               drift_aligned_fraction(2.0, 3.0, 0.2 * std::numbers::pi)) /
                              3.0;
  std::snprintf(want, sizeof want,
                "seeds): 50.0%% [-161.8, 261.8]; drift alone over the same rows: %.1f%% [%.1f, %.1f]",
                100 * steady_alone, 100 * steady_alone, 100 * steady_alone);
  EXPECT_NE(dat.find("steady-window estimate, lab frame"), std::string::npos) << dat;
  EXPECT_NE(dat.find(want), std::string::npos) << dat;
  // The figure: the grains' frame above, the lab frame below, each panel titled with its count
  // (gnuplot's quoting doubles the apostrophe).
  const std::string gp = imd::test::slurp(fs::path(o.out) / "fig1_phi0.1_k3.gp");
  EXPECT_NE(gp.find("set multiplot layout 2,1"), std::string::npos) << gp;
  EXPECT_NE(gp.find("(a) F = 10, grains'' frame: 20.0% aligned (2 seeds)"), std::string::npos) << gp;
  char lab[96];
  std::snprintf(lab, sizeof lab, "(b) F = 10, lab: 60.0%% aligned, drift alone %.1f%%", 100 * alone);
  EXPECT_NE(gp.find(lab), std::string::npos) << gp;
  EXPECT_NE(gp.find("u 1:2:($8 > 0.5 ? 0.8*$6 : 1/0):(0.8*$7)"), std::string::npos) << gp;
  // One column is 600 px wide: the figure's title comes in lines its ',13' font fits there (at
  // most 55 characters; "φ", "×" and "–" count as one).
  const auto at = gp.find("title \"");
  ASSERT_NE(at, std::string::npos) << gp;
  const std::string title = gp.substr(at + 7, gp.find('"', at + 7) - at - 7);
  std::size_t from = 0;
  for (;;) {
    const auto to = title.find("\\n", from);
    const std::string line = title.substr(from, to == std::string::npos ? std::string::npos : to - from);
    std::size_t chars = 0;
    for (const unsigned char c : line) chars += (c & 0xC0) != 0x80;  // UTF-8 code points
    EXPECT_LE(chars, 55u) << line;
    if (to == std::string::npos) break;
    from = to + 2;
  }
  fs::remove_all(root);
}

TEST(SteadyLabFraction, AveragesTheShiftedShareOverTheWindowsRows) {
  // k = 1, N = 9: v_g = (t - V_x) / 10. Rows t = 10, 20, 30 with V_x = 10, 8, 10 give v_g = 0,
  // 1.2, 2: the shares of (1,0,0), (0,1,0), (-1,0,0) shifted by them are 1/3, 2/3, 3/3. The row
  // t = 5 (before the window, v_g 0.5 - 10) is left out.
  const std::vector<std::array<double, 3>> com{{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}};
  const double cone = 0.2 * std::numbers::pi;
  const SteadyLabFraction s =
      steady_lab_fraction(com, {5, 10, 20, 30}, {100, 10, 8, 10}, 10.0, 1.0, 1.0, 9.0, 2.0, cone);
  EXPECT_EQ(s.rows, 3u);
  EXPECT_NEAR(s.aligned, 2.0 / 3.0, 1e-12);
  const double alone = (drift_aligned_fraction(0.0, 2.0, cone) + drift_aligned_fraction(1.2, 2.0, cone) +
                        drift_aligned_fraction(2.0, 2.0, cone)) /
                       3.0;
  EXPECT_NEAR(s.drift_alone, alone, 1e-12);
  // No row in the window: no estimate.
  const SteadyLabFraction none = steady_lab_fraction(com, {5}, {0}, 10.0, 1.0, 1.0, 9.0, 2.0, cone);
  EXPECT_EQ(none.rows, 0u);
  EXPECT_TRUE(std::isnan(none.aligned));
  EXPECT_THROW(steady_lab_fraction(com, {5, 6}, {0}, 0.0, 1.0, 1.0, 9.0, 2.0, cone), std::invalid_argument);
}
