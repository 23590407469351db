// Scenes: parsing, defaults, overrides and the errors bad input must produce.
#include <gtest/gtest.h>

#include <string>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/io/scene.hpp"

using namespace imd;

namespace {

// Expects an InputError whose message contains every one of `parts`.
void expect_error(const std::string& text, std::initializer_list<std::string> parts) {
  try {
    parse_scene(text, "scene.toml");
    FAIL() << "no error for:\n" << text;
  } catch (const InputError& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " lacks " << p;
  }
}

const char* kMinimal = "[grains]\nphi = 0.3\n[box]\nlengths = [20.0, 10.0, 10.0]\n";

}  // namespace

TEST(Scene, DefaultSceneParsesAndRoundTrips) {
  const Scene s = default_scene();
  EXPECT_EQ(s.name, "default");
  EXPECT_GT(s.grain_count(), 100u);
  // The resolved TOML must read back to the same scene, key for key.
  const Scene t = parse_scene(to_toml(s), "resolved");
  EXPECT_EQ(to_toml(t), to_toml(s));
  EXPECT_EQ(t.box, s.box);
  EXPECT_EQ(t.phi, s.phi);
  EXPECT_EQ(t.dt, s.dt);
  EXPECT_EQ(t.seeds, s.seeds);
}

TEST(Scene, PaperGrainCountsGiveThePhiMODELmdStates) {
  // phi = (N pi/6 + pi k^3/6) / V_box: 0.100, 0.300 and 0.465 (not 0.45) for k = 3.
  Scene s = parse_scene("[grains]\ncount = 12007\n", "s");
  EXPECT_NEAR(s.actual_phi(), 0.100, 5e-4);
  s.count = 36070;
  EXPECT_NEAR(s.actual_phi(), 0.300, 5e-4);
  s.count = 55960;
  EXPECT_NEAR(s.actual_phi(), 0.465, 5e-4);
  // phi = 0.45 exactly needs N = 54118 with the intruder's volume counted (54145 would leave
  // it out; the paper's own counts only fit with it in: 12034 pi/6/63000 = 0.10002).
  Scene p = parse_scene("[grains]\nphi = 0.45\n", "p");
  EXPECT_EQ(p.grain_count(), 54118u);
}

TEST(Scene, UnknownKeysAndSectionsAreErrors) {
  expect_error(std::string(kMinimal) + "[drive]\nforse = 3.0\n",
               {"scene.toml", "drive.forse", "drive.force"});
  expect_error(std::string(kMinimal) + "[drift]\nforce = 3.0\n", {"scene.toml", "[drift]"});
  expect_error(std::string(kMinimal) + "temperature = 3.0\n", {"scene.toml", "temperature"});
}

TEST(Scene, WrongTypesAreErrors) {
  expect_error(std::string(kMinimal) + "[drive]\nforce = \"big\"\n", {"drive.force", "number"});
  expect_error(std::string(kMinimal) + "[drive]\nn_kick = 20.5\n", {"drive.n_kick", "integer"});
  expect_error("[grains]\nphi = 0.3\n[box]\nlengths = [20.0, 10.0]\n", {"box.lengths", "3 numbers"});
}

TEST(Scene, OutOfRangeValuesNameTheKeyAndRange) {
  expect_error("[grains]\nphi = 0.7\n", {"scene.toml", "grains.phi", "0.7", "[0, 0.55]"});
  expect_error(std::string(kMinimal) + "[integration]\ndt = 0.0\n", {"integration.dt", "allowed"});
  expect_error(std::string(kMinimal) + "[integration]\ndt = -0.001\n", {"integration.dt", "allowed"});
  expect_error(std::string(kMinimal) + "[intruder]\nk = 0.5\n", {"intruder.k", "[1, 50]"});
  expect_error(std::string(kMinimal) + "[drive]\nmu = -0.1\n", {"drive.mu"});
  expect_error(std::string(kMinimal) + "[integration]\nbooks = 2\n", {"integration.books", "[0, 1]"});
  expect_error(std::string(kMinimal) + "[integration]\nguard = true\n", {"integration.guard", "integer"});
  expect_error(std::string(kMinimal) + "[integration]\nprune_skin = 0.3\n",
               {"integration.prune_skin", "below integration.skin (0.3)"});
  expect_error(std::string(kMinimal) + "[integration]\nprune_skin = -0.01\n",
               {"integration.prune_skin", "[0, 5]"});
  // A switch takes true / false as well as 1 / 0.
  EXPECT_EQ(imd::parse_scene(std::string(kMinimal) + "[integration]\nbooks = false\n", "s.toml").books, 0);
  EXPECT_EQ(imd::parse_scene(std::string(kMinimal) + "[integration]\nbooks = true\n", "s.toml").books, 1);
}

TEST(Scene, CrossKeyChecks) {
  // phi and count both given and inconsistent.
  expect_error("[grains]\nphi = 0.3\ncount = 10\n", {"grains.phi/grains.count", "inconsistent"});
  // a consistent pair is accepted
  const Scene s = parse_scene("[grains]\nphi = 0.3\n", "s");
  EXPECT_NO_THROW(parse_scene("[grains]\nphi = 0.3\ncount = " + std::to_string(s.grain_count()) + "\n", "s"));
  // box smaller than twice the largest range plus skin: k = 5 gives 3.3 + 0.3
  expect_error("[grains]\nphi = 0.1\n[box]\nlengths = [20.0, 7.0, 10.0]\n[intruder]\nk = 5.0\n",
               {"box.lengths", "7.2"});
  expect_error(std::string(kMinimal) + "[run]\nduration = 10.0\nsteady_start = 20.0\n", {"run.steady_start"});
  expect_error("[box]\nlengths = [20.0, 10.0, 10.0]\n", {"grains.phi"});
  expect_error(std::string(kMinimal) + "[grains]\nshell = 0.9\n", {});  // duplicate table: malformed
  expect_error("[grains]\nphi = 0.3\nshell = 0.9\n", {"grains.shell"});
}

TEST(Scene, MalformedTomlReportsLine) {
  expect_error("[grains]\nphi = 0.3\n[box\n", {"scene.toml:3", "malformed"});
}

TEST(Scene, OverridesFromTheCommandLine) {
  Scene s = default_scene();
  apply_override(s, "drive.force=55.5");
  EXPECT_EQ(s.force, 55.5);
  apply_override(s, "box.lengths=[30.0, 12.0, 12.0]");
  EXPECT_EQ(s.box[0], 30.0);
  apply_override(s, "seeds.count=3");
  EXPECT_EQ(s.seeds, 3);
  EXPECT_THROW(apply_override(s, "drive.forse=1"), InputError);
  EXPECT_THROW(apply_override(s, "drive.force"), InputError);
  EXPECT_THROW(apply_override(s, "drive.force=abc"), InputError);
  EXPECT_THROW(apply_override(s, "grains.phi=0.9"), InputError);
  try {
    apply_override(s, "integration.dt=0");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("integration.dt"), std::string::npos);
  }
}

TEST(Scene, MakeSystemFollowsMODELmd) {
  Scene s =
      parse_scene("[grains]\nphi = 0.1\n[box]\nlengths = [20.0, 10.0, 10.0]\n[intruder]\nk = 5.0\n", "s");
  const System sys = make_system(s);
  EXPECT_DOUBLE_EQ(sys.intruder.mass, 125.0);
  EXPECT_DOUBLE_EQ(sys.intruder.inertia, 125.0 * 25.0 / 10.0);
  EXPECT_DOUBLE_EQ(sys.intruder_law.core, 3.0);
  EXPECT_DOUBLE_EQ(sys.intruder_law.shell, 3.3);
  EXPECT_DOUBLE_EQ(sys.grains.inertia, 0.1);
  s.k = 0.0;
  EXPECT_FALSE(make_system(s).intruder.present);
}

TEST(Scene, CloudKeysAreOffByDefaultAndCheckedAgainstTheBox) {
  // Off (the default), the grid is not checked against the box: the defaults exceed this one.
  const Scene d = parse_scene(kMinimal, "scene.toml");
  EXPECT_EQ(d.cloud_interval, 0.0);
  const std::string box = "[grains]\nphi = 0.3\n[box]\nlengths = [20.0, 12.0, 10.0]\n";
  const std::string on = box + "[cloud]\ninterval = 0.5\n";
  expect_error(on, {"scene.toml", "cloud.behind = 15.0", "[0, 10.0]"});
  const std::string fits = on + "behind = 10.0\nahead = 4.0\nradius = 5.0\n";
  const Scene s = parse_scene(fits, "scene.toml");
  EXPECT_EQ(s.cloud_interval, 0.5);
  EXPECT_EQ(s.cloud_ahead, 4.0);
  expect_error(on + "behind = 10.0\nahead = 10.5\nradius = 5.0\n", {"cloud.ahead = 10.5", "[0, 10.0]"});
  expect_error(on + "behind = 10.0\nahead = 4.0\nradius = 5.5\n", {"cloud.radius = 5.5", "[0.01, 5.0]"});
  expect_error(fits + "width = -1.0\n", {"cloud.width", "[0, 100]"});
  expect_error(fits + "dr = 6.0\n", {"cloud.dr", "cloud.radius"});
  expect_error(fits + "spacing = 1.0\n", {"unknown key cloud.spacing", "cloud.interval"});
  expect_error(box + "[cloud]\ninterval = 0.00075\nbehind = 5.0\nahead = 5.0\nradius = 5.0\n",
               {"cloud.interval", "whole number of time steps"});
  expect_error(
      box + "[intruder]\nk = 0.0\n[cloud]\ninterval = 0.5\nbehind = 5.0\nahead = 5.0\nradius = 5.0\n",
      {"cloud.interval", "needs an intruder"});
}
