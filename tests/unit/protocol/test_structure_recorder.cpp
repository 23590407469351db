// The structure recorder's sample times and its crystallinity series on known structures: a
// perfect fcc crystal (Q6 = 0.5745, every grain solid-like) and an ideal gas (none).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "intrudermd/io/scene.hpp"
#include "intrudermd/protocol/structure_recorder.hpp"
#include "support.hpp"

namespace {

namespace fs = std::filesystem;

TEST(MsdSampleSteps, LogSpacedBelowTheIntervalThenLinear) {
  // dt = 0.0005, interval 1 (2000 steps), 10 per decade, a run of 5 time units.
  const std::vector<std::int64_t> s = imd::msd_sample_steps(2000, 10, 10000);
  const std::vector<std::int64_t> head{1, 2, 3, 4, 5, 6, 8, 10, 13, 16, 20, 25, 32, 40, 50, 63, 79, 100};
  ASSERT_GT(s.size(), head.size());
  EXPECT_EQ(std::vector<std::int64_t>(s.begin(), s.begin() + head.size()), head);
  for (std::size_t i = 1; i < s.size(); ++i) EXPECT_LT(s[i - 1], s[i]) << "at " << i;
  // Below 2000: 10^(j/10) for j <= 33 (10^3.3 = 1995), 3 of them rounding onto a step already kept
  // (10^0.1, 10^0.3, 10^0.5 onto 1, 2, 3).
  const auto linear = std::find(s.begin(), s.end(), 2000);
  ASSERT_NE(linear, s.end());
  EXPECT_EQ(linear - s.begin(), 34 - 3);
  EXPECT_EQ(std::vector<std::int64_t>(linear, s.end()),
            (std::vector<std::int64_t>{2000, 4000, 6000, 8000, 10000}));
  EXPECT_EQ(imd::msd_sample_steps(0, 10, 10000).size(), 0u) << "interval 0: off";
  EXPECT_EQ(imd::msd_sample_steps(2000, 0, 5000), (std::vector<std::int64_t>{2000, 4000}));
  EXPECT_EQ(imd::msd_sample_steps(2000, 1, 50), (std::vector<std::int64_t>{1, 10}))
      << "a run shorter than the interval keeps its log-spaced samples";
}

// The next sample from any step, with the MSD's and the crystal's samples interleaved.
TEST(StructureRecorder, StepsToTheNextSample) {
  imd::Scene s = imd::default_scene();
  imd::apply_override(s, "structure.msd_interval=0.01");        // 20 steps
  imd::apply_override(s, "structure.msd_per_decade=1");         // 1, 10
  imd::apply_override(s, "structure.crystal_interval=0.0075");  // 15 steps
  const fs::path dir = imd::test::scratch_dir("structure_steps");
  imd::System sys = imd::test::random_fluid(0.1, {10.0, 10.0, 10.0}, 0.0, 3);
  imd::StructureRecorder r(s, 100, dir.string(), 0, sys);
  EXPECT_EQ(r.steps_to_sample(0, 1000), 1);
  EXPECT_EQ(r.steps_to_sample(1, 1000), 9);
  EXPECT_EQ(r.steps_to_sample(10, 1000), 5);  // the crystal at 15
  EXPECT_EQ(r.steps_to_sample(15, 1000), 5);  // the MSD at 20
  EXPECT_EQ(r.steps_to_sample(20, 3), 3);     // otherwise, when nearer
  EXPECT_EQ(r.steps_to_sample(95, 1000), 5);  // the MSD at 100
  r.close();
  fs::remove_all(dir);
}

// The crystal series of one state: its t = 0 row, read back.
std::vector<double> crystal_row(const imd::System& sys) {
  imd::Scene s = imd::default_scene();
  imd::apply_override(s, "structure.crystal_interval=1.0");
  const fs::path dir = imd::test::scratch_dir("structure_crystal");
  imd::StructureRecorder r(s, 100, dir.string(), 0, sys);
  r.record(sys, 0.0, 0);
  r.close();
  std::istringstream in(imd::test::slurp(dir / "seed_000_crystal.csv"));
  fs::remove_all(dir);
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header, "t,q6,solid_fraction,neighbours");
  std::getline(in, line);
  std::vector<double> row;
  std::istringstream fields(line);
  for (std::string f; std::getline(fields, f, ',');) row.push_back(std::stod(f));
  EXPECT_FALSE(std::getline(in, line)) << "one row expected";
  return row;
}

TEST(StructureRecorder, CrystalSeriesOfFccAndOfAnIdealGas) {
  const int cells = 6;
  const double a = 1.1 * std::numbers::sqrt2;  // nearest neighbours at 1.1 < 1.3 R1 < a
  imd::System fcc = imd::test::make_system({cells * a, cells * a, cells * a}, 0.0);
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  fcc.grains.resize(4 * cells * cells * cells);
  std::size_t n = 0;
  for (int i = 0; i < cells; ++i)
    for (int j = 0; j < cells; ++j)
      for (int k = 0; k < cells; ++k)
        for (const auto& b : basis) {
          fcc.grains.x[n] = (i + b[0]) * a, fcc.grains.y[n] = (j + b[1]) * a,
          fcc.grains.z[n] = (k + b[2]) * a;
          fcc.grains.id[n] = static_cast<std::uint32_t>(n);
          ++n;
        }
  const std::vector<double> crystal = crystal_row(fcc);
  ASSERT_EQ(crystal.size(), 4u);
  EXPECT_EQ(crystal[0], 0.0);
  EXPECT_NEAR(crystal[1], 0.57452, 5e-5);  // Steinhardt, Nelson & Ronchetti 1983
  EXPECT_EQ(crystal[2], 1.0);
  EXPECT_NEAR(crystal[3], 12.0, 1e-6);

  imd::System gas = imd::test::make_system(fcc.box.L, 0.0);
  imd::place_random(gas, fcc.grains.size(), 9, 0.0);
  const std::vector<double> ideal = crystal_row(gas);
  ASSERT_EQ(ideal.size(), 4u);
  EXPECT_LT(ideal[2], 0.01);
  EXPECT_LT(ideal[1], 0.1);
}

}  // namespace
