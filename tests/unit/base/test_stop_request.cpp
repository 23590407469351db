// The stop request's clock: a seed reports how long after the signal it saw the stop.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <thread>

#include "intrudermd/base/stop_request.hpp"

namespace imd {
namespace {

TEST(StopRequest, ItsClockRunsFromTheRequest) {
  request_stop(0);
  EXPECT_EQ(seconds_since_stop_request(), -1.0);
  const auto t0 = std::chrono::steady_clock::now();
  request_stop(SIGTERM);
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  const double since = seconds_since_stop_request();
  const double outside = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  request_stop(0);
  EXPECT_GE(since, 0.030);
  EXPECT_LE(since, outside);
  EXPECT_EQ(seconds_since_stop_request(), -1.0);
}

}  // namespace
}  // namespace imd
