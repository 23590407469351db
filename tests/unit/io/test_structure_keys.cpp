// The [structure] section of a scene: off by default, its ranges and whole-step intervals
// checked with errors naming the file, the key and what is allowed.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/scene.hpp"

namespace {

const char* kMinimal = "[grains]\nphi = 0.3\n";

void expect_error(const std::string& text, const std::vector<std::string>& parts) {
  try {
    imd::parse_scene(std::string(kMinimal) + text, "scene.toml");
    FAIL() << "accepted: " << text;
  } catch (const imd::InputError& e) {
    for (const std::string& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
  }
}

TEST(StructureKeys, OffByDefaultAndReadBack) {
  const imd::Scene d = imd::parse_scene(kMinimal, "scene.toml");
  EXPECT_EQ(d.msd_interval, 0.0);
  EXPECT_EQ(d.crystal_interval, 0.0);
  const imd::Scene s = imd::parse_scene(
      std::string(kMinimal) + "[structure]\nmsd_interval = 0.5\nmsd_per_decade = 8\ncrystal_interval = 2\n",
      "s");
  EXPECT_EQ(s.msd_interval, 0.5);
  EXPECT_EQ(s.msd_per_decade, 8);
  EXPECT_EQ(s.crystal_interval, 2.0);
  const imd::Scene t = imd::parse_scene(imd::to_toml(s), "resolved");
  EXPECT_EQ(t.msd_interval, 0.5);
  EXPECT_EQ(t.msd_per_decade, 8);
  EXPECT_EQ(t.crystal_interval, 2.0);
  EXPECT_NE(imd::key_table_markdown().find("`structure.msd_interval`"), std::string::npos);
}

TEST(StructureKeys, BadValuesNameTheFileKeyAndRange) {
  expect_error("[structure]\nmsd_interval = -1.0\n", {"scene.toml", "structure.msd_interval", "[0, 1e+07]"});
  expect_error("[structure]\nmsd_per_decade = 2.5\n",
               {"scene.toml", "structure.msd_per_decade", "[0, 1000]"});
  expect_error("[structure]\nmsd_per_decade = 5000\n", {"structure.msd_per_decade", "[0, 1000]"});
  expect_error(
      "[structure]\ncrystal_interval = 0.0003\n",
      {"scene.toml", "structure.crystal_interval", "whole number of time steps", "integration.dt = 5e-04"});
  expect_error("[structure]\nmsd_interval = 0.00075\n", {"structure.msd_interval", "whole number"});
  expect_error("[structure]\nmsd = 1.0\n", {"unknown key structure.msd", "structure.msd_interval"});
  imd::Scene s = imd::parse_scene(kMinimal, "scene.toml");
  EXPECT_THROW(imd::apply_override(s, "structure.crystal_interval=-2"), imd::InputError);
}

}  // namespace
