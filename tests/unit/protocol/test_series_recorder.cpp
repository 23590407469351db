// A seed's time series (series_recorder.hpp): the row's transverse displacement is measured in
// the grains' centre-of-mass frame; the CSV is written row by row; a resume cuts the rows written
// after its checkpoint (a torn last line too), says what it redoes, and refuses a file shorter
// than the checkpoint says.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "intrudermd/io/checkpoint.hpp"
#include "intrudermd/protocol/series_recorder.hpp"
#include "support.hpp"

namespace {

namespace fs = std::filesystem;

imd::SeriesRow row_at(double t) {
  imd::SeriesRow r{};
  r.t = t, r.vx = 0.5, r.T_trans = 0.8, r.energy = 100.0, r.residual = 1e-9;
  return r;
}

TEST(SeriesRow, TransverseDisplacementIsRelativeToTheGrainsCentreOfMass) {
  imd::System sys = imd::test::make_system({12.0, 12.0, 12.0}, 0.0, 3.0);
  sys.intruder.x = {6.0, 6.3, 6.0};
  sys.intruder.v = {1.5, 0.0, 0.0};
  sys.grains.resize(2);
  for (std::size_t i = 0; i < 2; ++i)
    sys.grains.x[i] = 1.0 + 9.0 * i, sys.grains.y[i] = 6.0, sys.grains.z[i] = 2.0;
  sys.grains.vx[0] = 1.0, sys.grains.vx[1] = 0.0;  // the grains' centre of mass moves at 0.5
  imd::StepParams p;
  p.threads = 1, p.xi = 0.0;
  imd::Simulation sim(sys, p);
  // The intruder and the grains' centre of mass both at y = 6 at t = 0: the intruder moved 0.3.
  imd::SeriesRow r = imd::measure_series_row(sim, {5.5, 6.0, 2.0}, {6.0, 6.0, 6.0}, true);
  EXPECT_NEAR(r.dy, 0.3, 1e-12);
  EXPECT_NEAR(r.dz, 0.0, 1e-12);
  EXPECT_NEAR(r.vx, 1.0, 1e-12);  // 1.5 in the lab, 0.5 of it the grains' drift
  EXPECT_TRUE(std::isfinite(r.residual));
  // The whole packing drifted by 0.3 (the grains' centre of mass started 0.3 lower): dy = 0.
  r = imd::measure_series_row(sim, {5.5, 5.7, 2.0}, {6.0, 6.0, 6.0}, false);
  EXPECT_NEAR(r.dy, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(r.residual));  // no books, no residual
}

TEST(SeriesRecorder, ResumeCutsTheRowsAfterTheCheckpointAndWritesOnFromThere) {
  const fs::path dir = imd::test::scratch_dir("series_recorder");
  const std::string path = (dir / "seed_000.csv").string();
  std::uint64_t at_checkpoint = 0;
  {
    imd::SeriesRecorder s(path);
    s.append(row_at(0.0));
    s.append(row_at(0.25));
    at_checkpoint = s.bytes();
    s.append(row_at(0.5));
    s.append(row_at(0.75));
    s.close();
  }
  const std::string whole = imd::test::slurp(path);
  EXPECT_EQ(whole.substr(0, whole.find('\n')), "t,V_x,V_y,V_z,dy,dz,T_trans,T_rot,E_total,E_residual");
  EXPECT_EQ(whole.substr(whole.find("\n0.25,")),
            "\n0.25,0.5,0,0,0,0,0.8,0,100,1e-09\n0.5,0.5,0,0,0,0,0.8,0,100,1e-09\n"
            "0.75,0.5,0,0,0,0,0.8,0,100,1e-09\n");
  EXPECT_EQ(imd::last_series_time(path), "0.75");
  std::ofstream(path, std::ios::app) << "1,0.5,0";  // a row torn by a kill
  {
    std::string note;
    imd::SeriesRecorder s(path, {row_at(0.0), row_at(0.25)}, at_checkpoint, 0.25, note);
    EXPECT_EQ(note,
              "resumed from its checkpoint at t = 0.25; 2 series rows written after it (up to t = 0.75, "
              "0.5 time units) are redone");
    EXPECT_EQ(fs::file_size(path), at_checkpoint);
    s.append(row_at(0.5));
    EXPECT_EQ(s.rows().size(), 3u);
    s.close();
  }
  const std::string resumed = imd::test::slurp(path);
  EXPECT_EQ(resumed, whole.substr(0, whole.find("0.75,")));
  fs::remove_all(dir);
}

TEST(SeriesRecorder, RefusesASeriesShorterThanItsCheckpointSays) {
  const fs::path dir = imd::test::scratch_dir("series_short");
  const std::string path = (dir / "seed_000.csv").string();
  {
    imd::SeriesRecorder s(path);
    s.close();
  }
  std::string note;
  EXPECT_THROW(imd::SeriesRecorder(path, {}, fs::file_size(path) + 1, 0.0, note), imd::CheckpointError);
  fs::remove_all(dir);
}

TEST(SeriesRecorder, LastTimeOfASeriesWithoutRowsIsEmpty) {
  const fs::path dir = imd::test::scratch_dir("series_last");
  const std::string path = (dir / "seed_000.csv").string();
  EXPECT_EQ(imd::last_series_time(path), "");
  {
    imd::SeriesRecorder s(path);
    s.close();
  }
  EXPECT_EQ(imd::last_series_time(path), "");
  fs::remove_all(dir);
}

}  // namespace
