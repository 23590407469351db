// A seed's output files besides its series (seed_outputs.hpp): the velocity field around the
// intruder (minimum image, the grains' centre-of-mass frame, the alignment cone), the result file
// (bit-exact, framed like a checkpoint of its own kind, written atomically) and the trajectory's
// frames (every interval from step 0; a resume cuts the frames after its step).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/io/seed_outputs.hpp"
#include "support.hpp"

namespace {

namespace fs = std::filesystem;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// The last column (aligned) of the row of grain `id`.
char aligned_column(const std::string& text, unsigned id) {
  const std::size_t row = text.find("\n" + std::to_string(id) + ",");
  if (row == std::string::npos) return '?';
  return text[text.find('\n', row + 1) - 1];
}

// An intruder near the box's low x face and four grains around it.
imd::System field_scene() {
  imd::System s = imd::test::make_system({20.0, 10.0, 10.0}, 0.1, 3.0);
  s.intruder.x = {1.0, 5.0, 5.0};
  s.grains.resize(4);
  imd::Grains& g = s.grains;
  g.x[0] = 19.5, g.y[0] = 5.0, g.z[0] = 5.0, g.vx[0] = 2.0;  // across the face: rx = -1.5
  g.x[1] = 4.0, g.y[1] = 5.0, g.z[1] = 5.0;                  // rx = 3: outside a radius of 2
  g.x[2] = 1.0, g.y[2] = 6.0, g.z[2] = 5.0, g.vx[2] = 1.0, g.vy[2] = 1.0;
  g.x[3] = 1.0, g.y[3] = 5.0, g.z[3] = 5.5, g.vx[3] = 1.0;  // at rest in the COM frame
  return s;
}

TEST(FieldFile, HoldsTheGrainsWithinTheRadiusInTheGrainsCentreOfMassFrame) {
  const fs::path dir = imd::test::scratch_dir("field_file");
  const std::string path = (dir / "seed_000_field.csv").string();
  imd::write_field_file(path, field_scene(), 2.0, {1.0, 0.0, 0.0});
  // Grain 0 is reached through the periodic face; grain 2 moves at 90 degrees to +x in the COM
  // frame (45 in the lab), grain 3 not at all: neither is aligned.
  EXPECT_EQ(imd::test::slurp(path),
            "id,rx,ry,rz,vx,vy,vz,aligned\n"
            "0,-1.5,0,0,1,0,0,1\n"
            "2,0,1,0,0,1,0,0\n"
            "3,0,0,0.5,0,0,0,0\n");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // no temporary left
  fs::remove_all(dir);
}

TEST(FieldFile, AlignedMeansWithinThirtySixDegreesOfTheForce) {
  const fs::path dir = imd::test::scratch_dir("field_cone");
  const std::string path = (dir / "field.csv").string();
  imd::System s = imd::test::make_system({20.0, 10.0, 10.0}, 0.1, 3.0);
  s.intruder.x = {10.0, 5.0, 5.0};
  s.grains.resize(2);
  const double in = 35.0 * std::numbers::pi / 180.0, out = 37.0 * std::numbers::pi / 180.0;
  for (std::size_t i = 0; i < 2; ++i) s.grains.x[i] = 11.0, s.grains.y[i] = 5.0, s.grains.z[i] = 5.0 + i;
  s.grains.vx[0] = std::cos(in), s.grains.vy[0] = std::sin(in);
  s.grains.vx[1] = std::cos(out), s.grains.vz[1] = std::sin(out);
  imd::write_field_file(path, s, 3.0, {0.0, 0.0, 0.0});
  const std::string text = imd::test::slurp(path);
  EXPECT_EQ(aligned_column(text, 0), '1') << text;
  EXPECT_EQ(aligned_column(text, 1), '0') << text;
  fs::remove_all(dir);
}

TEST(SeedResultFile, ReadsBackBitExactAndIsACheckpointOfItsOwnKind) {
  const fs::path dir = imd::test::scratch_dir("seed_result");
  const std::string path = (dir / "seed_003.result").string();
  imd::SeedResult r;
  r.index = 3, r.seed = 123456789u;
  r.prep.key = "v1 key", r.prep.temperature = 0.1 + 0.2, r.prep.from_cache = true;
  r.rows.push_back({0.5, 1.0 / 3.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 1e-17});
  r.vs = 2.0 / 3.0, r.T_s = 0.7, r.a2 = -0.01, r.wall = 1.25, r.particle_steps = 4e6;
  r.builds = 17, r.dangerous = 1, r.guard.substeps = 9, r.books.max_abs_residual = 3e-9;
  r.field = {true, 200.0, 7.5, {0.25, -0.5, 1e-300}};
  imd::write_seed_result(path, r);
  const imd::SeedResult back = imd::read_seed_result(path);
  EXPECT_EQ(back.index, 3u);
  EXPECT_EQ(back.seed, r.seed);
  EXPECT_EQ(back.prep.key, r.prep.key);
  EXPECT_EQ(back.prep.temperature, r.prep.temperature);
  EXPECT_TRUE(back.prep.from_cache);
  ASSERT_EQ(back.rows.size(), 1u);
  EXPECT_EQ(back.rows[0].vx, 1.0 / 3.0);
  EXPECT_EQ(back.rows[0].residual, 1e-17);
  EXPECT_EQ(back.vs, r.vs);
  EXPECT_EQ(back.builds, 17);
  EXPECT_EQ(back.guard.substeps, 9);
  EXPECT_EQ(back.books.max_abs_residual, 3e-9);
  EXPECT_TRUE(back.field.written);
  EXPECT_EQ(back.field.lab_com_velocity[2], 1e-300);
  // The frame of a checkpoint, of the kind "seed-result": never mistaken for a seed's checkpoint.
  EXPECT_EQ(imd::test::slurp(path).substr(0, 8), "IMDCKPT\n");
  EXPECT_THROW(imd::read_checkpoint(path, "seed"), imd::CheckpointError);
  EXPECT_FALSE(fs::exists(path + ".prev"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(SeedTrajectory, AFrameEveryIntervalFromStepZeroAndAResumeCutsTheLaterOnes) {
  const fs::path dir = imd::test::scratch_dir("seed_trajectory");
  const std::string path = (dir / "seed_000_traj.xyz").string();
  const imd::System s = field_scene();
  {
    imd::SeedTrajectory t = imd::SeedTrajectory::create(path, 3, 42u);
    EXPECT_EQ(t.steps_to_frame(0, 99), 3);
    EXPECT_EQ(t.steps_to_frame(4, 99), 2);
    for (std::int64_t step = 0; step <= 7; ++step) t.record(s, 0.1 * step, step);
    t.close();
  }
  std::string text = imd::test::slurp(path);
  EXPECT_EQ(count(text, " step="), 3u) << text;
  EXPECT_NE(text.find(" step=6"), std::string::npos);
  EXPECT_NE(text.find("seed=42"), std::string::npos);
  {
    std::string note;
    imd::SeedTrajectory t = imd::SeedTrajectory::resume(path, 3, 42u, 4, note);
    EXPECT_EQ(note, "1 trajectory frame written after it is redone");
    t.close();
  }
  text = imd::test::slurp(path);
  EXPECT_EQ(count(text, " step="), 2u) << text;
  EXPECT_EQ(text.find(" step=6"), std::string::npos);
  fs::remove_all(dir);
}

TEST(SeedTrajectory, NoneWithoutASnapshotInterval) {
  const fs::path dir = imd::test::scratch_dir("seed_no_trajectory");
  const std::string path = (dir / "seed_000_traj.xyz").string();
  imd::SeedTrajectory t = imd::SeedTrajectory::create(path, 0, 1u);
  EXPECT_EQ(t.steps_to_frame(5, 11), 11);
  t.record(field_scene(), 0.0, 0);
  t.close();
  EXPECT_FALSE(fs::exists(path));
  fs::remove_all(dir);
}

}  // namespace
