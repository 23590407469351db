// A seed's stop message says how long after the signal the seed saw it (the first sighting, not a
// later poll), which check_stop_latency bounds and a batch system's grace period must cover.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <string>
#include <thread>

#include "intrudermd/base/errors.hpp"
#include "intrudermd/base/stop_request.hpp"
#include "intrudermd/protocol/seed_checkpointing.hpp"

namespace imd {
namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(SeedCheckpointing, TheStopMessageSaysWhenTheSignalWasSeen) {
  request_stop(0);
  SeedCheckpointing ck;
  ck.index = 3;
  ck.path = "x/seed_003.ckpt";
  EXPECT_FALSE(ck.stop_now(SeedCheckpointing::Run, 10));
  const auto t0 = std::chrono::steady_clock::now();
  request_stop(SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_TRUE(ck.stop_now(SeedCheckpointing::Run, 11));
  const double first = since(t0);
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  EXPECT_TRUE(ck.stop_now(SeedCheckpointing::Run, 12));
  std::string m;
  try {
    ck.interrupted(1.5);
  } catch (const Interrupted& e) { m = e.what(); }
  request_stop(0);
  EXPECT_NE(m.find("seed 3 stopped by signal 15 at t = 1.5"), std::string::npos) << m;
  const auto at = m.find("seen ");
  ASSERT_NE(at, std::string::npos) << m;
  const double seen = std::stod(m.substr(at + 5));
  EXPECT_GE(seen, 0.020) << m;
  EXPECT_LE(seen, first + 0.001) << m;  // the first sighting; %.3f rounds
  EXPECT_NE(m.find("checkpoint x/seed_003.ckpt written"), std::string::npos) << m;
}

TEST(SeedCheckpointing, AStopAskedForByStepCountHasNoSignalTimes) {
  request_stop(0);
  SeedCheckpointing ck;
  ck.stop_run = 5;
  EXPECT_FALSE(ck.stop_now(SeedCheckpointing::Run, 4));
  EXPECT_TRUE(ck.stop_now(SeedCheckpointing::Run, 5));
  std::string m;
  try {
    ck.interrupted(0.25);
  } catch (const Interrupted& e) { m = e.what(); }
  EXPECT_NE(m.find("stopped as asked at t = 0.25"), std::string::npos) << m;
  EXPECT_EQ(m.find("seen"), std::string::npos) << m;
}

}  // namespace
}  // namespace imd
