#include "app/run/wall_clock_pacer.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace teleop::app {
namespace {

TEST(WallClockPacer, WaitsUntilTheDeadlineMeasuredFromTheFirstCall) {
  WallClockPacer pacer;
  EXPECT_EQ(pacer.Elapsed(), 0.0);
  pacer.WaitUntil(0.0);
  const auto before = std::chrono::steady_clock::now();
  for (int k = 1; k <= 20; ++k) pacer.WaitUntil(k * 0.001);
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count();
  EXPECT_GE(waited, 0.0195);
  EXPECT_LT(waited, 0.2);
  EXPECT_GE(pacer.Elapsed(), 0.020);
  // a loaded machine may wake a sleeper late; that is counted, never a failure here
  EXPECT_LE(pacer.overruns(), 20);
}

TEST(WallClockPacer, ALateTickReturnsAtOnceAndCountsAsAnOverrun) {
  WallClockPacer pacer;
  pacer.WaitUntil(0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const auto before = std::chrono::steady_clock::now();
  pacer.WaitUntil(0.002);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count(),
            0.002);
  EXPECT_EQ(pacer.overruns(), 1);
}

}  // namespace
}  // namespace teleop::app
