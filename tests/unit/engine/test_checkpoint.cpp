// Checkpoints: the file format refuses torn and corrupted files and falls back to the previous
// one, and a Simulation restored from a checkpoint continues bit for bit as if never stopped
// (friction, noise, intruder, guard; 1 and 2 threads; a stop between noise kicks and inside a
// stretch of guard sub-steps).
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/protocol/preparation.hpp"
#include "intrudermd/protocol/protocol.hpp"
#include "intrudermd/io/scene.hpp"
#include "intrudermd/engine/simulation.hpp"
#include "support.hpp"

namespace {

namespace fs = std::filesystem;
using imd::ByteReader;
using imd::ByteWriter;
using imd::Simulation;
using imd::StepParams;
using imd::System;

std::string bytes_of(const System& s) {
  // The whole dynamical state, as bytes: equal strings mean bit-identical states.
  ByteWriter w;
  const imd::Grains& g = s.grains;
  for (const imd::Array* a :
       {&g.x, &g.y, &g.z, &g.vx, &g.vy, &g.vz, &g.wx, &g.wy, &g.wz, &g.fx, &g.fy, &g.fz})
    w.put(*a);
  w.put(g.ix), w.put(g.id);
  // Field by field: the struct's padding bytes are not part of the state.
  const imd::Intruder& in = s.intruder;
  w.put(in.x), w.put(in.v), w.put(in.w), w.put(in.f), w.put(in.t), w.put(in.image);
  return w.bytes();
}

System heated_scene(std::uint32_t seed) {
  System s = imd::test::random_fluid(0.30, {12.0, 8.0, 8.0}, 0.1, seed, 3.0, 1.0);
  imd::assign_maxwell_spins(s, 1.0, seed);
  s.external_force = 400.0;  // fast enough that the guard sub-steps some impacts
  return s;
}

StepParams params(int threads) {
  StepParams p;
  p.n_kick = 20;
  p.seed = 11;
  p.threads = threads;
  return p;
}

TEST(CheckpointFile, RoundTripsAndRefusesDamage) {
  const fs::path dir = imd::test::scratch_dir("ckfile");
  const std::string path = (dir / "a.ckpt").string();
  ByteWriter w;
  w.put(3.25), w.put(std::string("hello")), w.put(std::vector<int>{1, 2, 3});
  imd::write_checkpoint(path, "test", w.bytes());
  ByteReader r = imd::read_checkpoint(path, "test");
  EXPECT_EQ(r.get<double>(), 3.25);
  std::string s;
  r.get(s);
  EXPECT_EQ(s, "hello");
  std::vector<int> v;
  r.get(v);
  EXPECT_EQ(v, (std::vector<int>{1, 2, 3}));
  EXPECT_TRUE(r.done());
  EXPECT_THROW(imd::read_checkpoint(path, "seed"), imd::CheckpointError);  // wrong kind

  // A second write keeps the first as .prev; then tear the newest: the reader falls back.
  ByteWriter w2;
  w2.put(7.5);
  imd::write_checkpoint(path, "test", w2.bytes());
  ASSERT_TRUE(fs::exists(path + ".prev"));
  fs::resize_file(path, fs::file_size(path) - 3);
  EXPECT_THROW(imd::read_checkpoint(path, "test"), imd::CheckpointError);
  ByteReader latest;
  std::string note;
  ASSERT_TRUE(imd::read_latest_checkpoint(path, "test", latest, note));
  EXPECT_EQ(latest.get<double>(), 3.25);
  EXPECT_NE(note.find("truncated"), std::string::npos) << note;

  // Flip one payload byte of the (good) previous file: the checksum catches it.
  {
    std::fstream f(path + ".prev", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(-2, std::ios::end);
    f.put('\x5a');
  }
  EXPECT_THROW(imd::read_latest_checkpoint(path, "test", latest, note), imd::CheckpointError);
  try {
    imd::read_checkpoint(path + ".prev", "test");
  } catch (const imd::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("a.ckpt.prev"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

void expect_restore_continues_bitwise(int threads, std::int64_t stop) {
  const std::int64_t total = 3000;
  Simulation ref(heated_scene(5), params(threads));
  ref.advance(total);

  Simulation first(heated_scene(5), params(threads));
  first.advance(stop);
  ByteWriter w;
  first.save(w);
  ByteReader r(w.bytes(), "memory");
  Simulation second = Simulation::restore(r, params(threads));
  EXPECT_TRUE(r.done());
  second.advance(total - stop);

  EXPECT_EQ(bytes_of(second.system()), bytes_of(ref.system())) << "stop at " << stop;
  EXPECT_EQ(second.step(), ref.step());
  EXPECT_EQ(std::memcmp(&second.books(), &ref.books(), sizeof(imd::EnergyBooks)), 0);
  EXPECT_EQ(second.neighbours().builds, ref.neighbours().builds);
  EXPECT_EQ(second.guard_stats().substeps, ref.guard_stats().substeps);
  // The test means something only if the run met the features it claims to restore.
  EXPECT_GT(ref.neighbours().builds, 3);
}

// A neighbour list whose row offsets cannot index its entries (the owners are derived from them
// on load) is refused with the checkpoint named, not read out of bounds.
TEST(CheckpointFile, RefusesNeighbourListWithBadOffsets) {
  imd::NeighbourList nl;
  nl.offset = {0, 5, 3};  // decreasing, though it ends at the list's length
  nl.list = {1, 2, 2};
  ByteWriter w;
  nl.save(w);
  ByteReader r(w.bytes(), "ck_bad_offsets.bin");
  imd::NeighbourList back;
  try {
    back.load(r);
    ADD_FAILURE() << "bad offsets were accepted";
  } catch (const imd::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("ck_bad_offsets.bin"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("row offsets"), std::string::npos) << e.what();
  }
}

TEST(CheckpointSimulation, RestoreContinuesBitwiseOneThread) {
  for (std::int64_t stop : {1, 137, 1410})
    expect_restore_continues_bitwise(1, stop);  // 137, 1410: between kicks
}

TEST(CheckpointSimulation, RestoreContinuesBitwiseTwoThreads) { expect_restore_continues_bitwise(2, 777); }

TEST(CheckpointSimulation, GuardSubstepsAreExercised) {
  Simulation ref(heated_scene(5), params(1));
  ref.advance(3000);
  EXPECT_GT(ref.guard_stats().substeps, 0) << "raise the force: the restore tests should cross guarded steps";
}

// A checkpoint at any step boundary, here just before steps the guard sub-steps (where an
// uninterrupted run has joined the closing kick to the opening one and taken that back), resumes
// the uninterrupted run bit for bit.
TEST(CheckpointSimulation, RestoreBeforeASubSteppedStepContinuesBitwise) {
  System start = imd::test::random_fluid(0.45, {16.0, 11.0, 11.0}, 0.1, 11, 3.0, 1.5);
  start.external_force = 5000.0;
  const std::int64_t total = 200;
  for (const int threads : {1, 2}) {
    Simulation ref(start, params(threads));
    ref.advance(total);
    // The boundaries after a plain step that precede a sub-stepped one.
    std::vector<std::int64_t> stops;
    Simulation probe(start, params(threads));
    std::int64_t guarded = 0;
    bool last_plain = true;
    while (probe.step() < total) {
      probe.advance(1);
      const bool plain = probe.guard_stats().guarded_steps == guarded;
      if (!plain && last_plain && probe.step() > 1) stops.push_back(probe.step() - 1);
      guarded = probe.guard_stats().guarded_steps, last_plain = plain;
    }
    ASSERT_GE(stops.size(), 2u) << "the scene must alternate plain and sub-stepped steps";
    for (const std::int64_t stop : {stops[0], stops[1]}) {
      Simulation first(start, params(threads));
      first.advance(stop);
      ByteWriter w;
      first.save(w);
      ByteReader r(w.bytes(), "memory");
      Simulation second = Simulation::restore(r, params(threads));
      second.advance(total - stop);
      EXPECT_EQ(bytes_of(second.system()), bytes_of(ref.system()))
          << threads << " thread(s), stop at " << stop;
      EXPECT_EQ(std::memcmp(&second.books(), &ref.books(), sizeof(imd::EnergyBooks)), 0);
      EXPECT_EQ(second.guard_stats().substeps, ref.guard_stats().substeps);
    }
  }
}

TEST(CheckpointSimulation, RefusesOtherStepParameters) {
  Simulation a(heated_scene(5), params(1));
  a.advance(10);
  ByteWriter w;
  a.save(w);
  StepParams other = params(1);
  other.dt = 0.00025;
  ByteReader r(w.bytes(), "memory");
  try {
    Simulation::restore(r, other);
    FAIL() << "a checkpoint made with dt = 0.0005 restored with dt = 0.00025";
  } catch (const imd::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("dt"), std::string::npos) << e.what();
  }
  StepParams two = params(2);
  ByteReader r2(w.bytes(), "memory");
  EXPECT_THROW(Simulation::restore(r2, two), imd::CheckpointError);
}

// One seed of a small scene through the whole protocol (elastic phase and production run).
imd::Scene small_scene() {
  imd::Scene s = imd::default_scene();
  for (const char* set :
       {"box.lengths=[10.0,8.0,8.0]", "preparation.duration=2.0", "run.duration=4.0", "run.steady_start=1.0",
        "drive.force=50.0", "output.series_interval=0.25", "output.snapshot_interval=0.75"})
    imd::apply_override(s, set);
  return s;
}

// The files a finished seed leaves, as bytes (the result file holds wall times: compared by field).
std::string outputs(const fs::path& dir) {
  std::string all;
  for (const char* f : {"seed_000.csv", "seed_000_final.xyz", "seed_000_field.csv", "seed_000_traj.xyz"})
    all += std::string(f) + ":" + imd::test::slurp(dir / f);
  return all;
}

void expect_same_result(const imd::SeedResult& a, const imd::SeedResult& b) {
  EXPECT_EQ(a.vs, b.vs);
  EXPECT_EQ(a.T_s, b.T_s);
  EXPECT_EQ(a.a2, b.a2);
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_EQ(std::memcmp(a.rows.data(), b.rows.data(), a.rows.size() * sizeof(imd::SeriesRow)), 0);
  EXPECT_EQ(a.builds, b.builds);
  EXPECT_EQ(a.prep.temperature, b.prep.temperature);
  EXPECT_EQ(a.prep.msd, b.prep.msd);
}

class SeedRestart : public ::testing::Test {
 protected:
  void SetUp() override {
    root = imd::test::scratch_dir("seedrestart");
    fs::create_directories(root / "ref");
    ref = imd::run_seed(scene, 0, imd::test::resumable_seed_output(root / "ref"));
  }
  void TearDown() override { fs::remove_all(root); }
  imd::Scene scene = small_scene();
  fs::path root;
  imd::SeedResult ref;
};

TEST_F(SeedRestart, StopsInThePreparationAndBetweenKicksResumeBitwise) {
  const fs::path dir = root / "stopped";
  fs::create_directories(dir);
  imd::SeedOutput o = imd::test::resumable_seed_output(dir);
  o.stop_after_prep_steps = 1234;
  EXPECT_THROW(imd::run_seed(scene, 0, o), imd::Interrupted);
  ASSERT_TRUE(fs::exists(dir / "seed_000.ckpt"));
  o.stop_after_prep_steps = -1;
  o.stop_after_run_steps = 2345;  // n_kick = 200: between two kicks, and between series rows
  EXPECT_THROW(imd::run_seed(scene, 0, o), imd::Interrupted);
  o.stop_after_run_steps = 5001;
  EXPECT_THROW(imd::run_seed(scene, 0, o), imd::Interrupted);
  o.stop_after_run_steps = -1;
  std::vector<std::string> said;
  o.log = [&](const std::string& m) { said.push_back(m); };
  const imd::SeedResult r = imd::run_seed(scene, 0, o);
  expect_same_result(r, ref);
  EXPECT_EQ(outputs(dir), outputs(root / "ref"));
  EXPECT_FALSE(fs::exists(dir / "seed_000.ckpt")) << "a finished seed removes its checkpoints";
  ASSERT_EQ(said.size(), 1u);
  EXPECT_NE(said[0].find("resumed from its checkpoint at t = 2.5"), std::string::npos) << said[0];

  // Finished: a further resume reads the result back instead of running again.
  const imd::SeedResult again = imd::run_seed(scene, 0, o);
  expect_same_result(again, ref);
}

TEST_F(SeedRestart, AfterACrashTheSeriesIsCutBackToTheCheckpointAndATornFileIsRefused) {
  const fs::path dir = root / "crashed";
  fs::create_directories(dir);
  imd::SeedOutput o = imd::test::resumable_seed_output(dir);
  o.checkpoint_every = 1.0;       // every 2000 steps
  o.stop_after_run_steps = 5100;  // newest checkpoint at 5100, the one before at 4000
  EXPECT_THROW(imd::run_seed(scene, 0, o), imd::Interrupted);
  ASSERT_TRUE(fs::exists(dir / "seed_000.ckpt.prev"));
  // A crash while writing the newest checkpoint: it is torn; rows up to t = 2.5 are in the series.
  fs::resize_file(dir / "seed_000.ckpt", fs::file_size(dir / "seed_000.ckpt") / 2);
  o.stop_after_run_steps = -1;
  o.checkpoint_every = 0.0;
  std::vector<std::string> said;
  o.log = [&](const std::string& m) { said.push_back(m); };
  o.warn = o.log;  // the torn checkpoint is a warning, the rest are notes: one list, in order
  const imd::SeedResult r = imd::run_seed(scene, 0, o);
  expect_same_result(r, ref);
  EXPECT_EQ(outputs(dir), outputs(root / "ref")) << "rows lost or duplicated by the restart";
  ASSERT_EQ(said.size(), 3u);
  EXPECT_NE(said[0].find("truncated"), std::string::npos) << said[0];
  EXPECT_NE(said[1].find("at t = 2;"), std::string::npos) << said[1];
  EXPECT_NE(said[1].find("2 series rows"), std::string::npos) << said[1];  // t = 2.25 and 2.5 redone
  EXPECT_NE(said[2].find("1 trajectory frame written after it is redone"), std::string::npos)
      << said[2];  // t = 2.25
}

// The trajectory on disk must hold the frames the checkpoint counts (t = 0, 0.75 and 1.5 before
// step 3100): one cut short or gone is refused, never continued with frames missing.
TEST_F(SeedRestart, ATrajectoryShorterThanItsCheckpointIsRefused) {
  const fs::path dir = root / "short_traj";
  fs::create_directories(dir);
  imd::SeedOutput o = imd::test::resumable_seed_output(dir);
  o.stop_after_run_steps = 3100;
  EXPECT_THROW(imd::run_seed(scene, 0, o), imd::Interrupted);
  const fs::path traj = dir / "seed_000_traj.xyz";
  const auto size = fs::file_size(traj);
  fs::resize_file(traj, size * 2 / 3);  // the last of the three frames torn
  o.stop_after_run_steps = -1;
  try {
    imd::run_seed(scene, 0, o);
    FAIL() << "resumed with a frame missing";
  } catch (const imd::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "seed_000_traj.xyz: holds 2 frame(s) up to the checkpoint's step 3100, the "
                  "checkpoint expects 3"),
              std::string::npos)
        << e.what();
  }
  fs::remove(traj);
  EXPECT_THROW(imd::run_seed(scene, 0, o), imd::CheckpointError);
}

TEST_F(SeedRestart, ACheckpointOfAnotherSceneIsRefused) {
  const fs::path dir = root / "other";
  fs::create_directories(dir);
  imd::SeedOutput o = imd::test::resumable_seed_output(dir);
  o.stop_after_run_steps = 100;
  EXPECT_THROW(imd::run_seed(scene, 0, o), imd::Interrupted);
  imd::Scene other = scene;
  imd::apply_override(other, "drive.force=60.0");
  o.stop_after_run_steps = -1;
  try {
    imd::run_seed(other, 0, o);
    FAIL() << "resumed a F = 50 checkpoint as F = 60";
  } catch (const imd::CheckpointError& e) {
    EXPECT_NE(std::string(e.what()).find("another scene"), std::string::npos) << e.what();
  }
}

}  // namespace
