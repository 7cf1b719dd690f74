#include "app/run/wall_clock_pacer.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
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

// the loop of a run at speed max: it never waits for the clock, only for a pause
class PacedLoop {
 public:
  explicit PacedLoop(WallClockPacer* pacer)
      : pacer_(pacer), thread_([this, pacer] {
          for (long k = 0; !stop_; ++k) {
            pacer->WaitUntil(k * 0.001);
            ticks_ = k + 1;
          }
        }) {}
  ~PacedLoop() {
    stop_ = true;
    pacer_->Release();  // a paused loop must get out to see the stop
    thread_.join();
  }
  long ticks() const { return ticks_; }
  // waits (up to 10 s) until the tick count has not changed for 50 ms, and returns it
  long Settled() const {
    long seen = ticks_;
    for (int i = 0; i < 200; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (ticks_ == seen) return seen;
      seen = ticks_;
    }
    return -1;
  }
  // waits (up to 10 s) until the count passes `ticks`
  bool PassedBy(long ticks) const {
    for (int i = 0; i < 10000 && ticks_ <= ticks; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return ticks_ > ticks;
  }

 private:
  WallClockPacer* pacer_;
  std::atomic<bool> stop_{false};
  std::atomic<long> ticks_{0};
  std::thread thread_;
};

constexpr double kMax = std::numeric_limits<double>::infinity();

TEST(WallClockPacer, PauseHoldsTheLoopAndAStepLetsExactlyOneTickThrough) {
  WallClockPacer pacer(kMax);
  PacedLoop loop(&pacer);
  ASSERT_TRUE(loop.PassedBy(100));
  pacer.SetPaused(true);
  EXPECT_TRUE(pacer.paused());
  const long held = loop.Settled();
  ASSERT_GT(held, 0);
  pacer.Step();
  EXPECT_EQ(loop.Settled(), held + 1);
  pacer.Step();
  pacer.Step();
  EXPECT_EQ(loop.Settled(), held + 3);
  pacer.SetPaused(false);
  EXPECT_TRUE(loop.PassedBy(held + 100));
  EXPECT_GT(pacer.paused_s(), 0.0);
  EXPECT_EQ(pacer.overruns(), 0);
}

TEST(WallClockPacer, AStepWhileRunningIsIgnored) {
  WallClockPacer pacer(kMax);
  pacer.Step();  // not paused: nothing is granted for later
  PacedLoop loop(&pacer);
  ASSERT_TRUE(loop.PassedBy(10));
  pacer.SetPaused(true);
  const long held = loop.Settled();
  EXPECT_EQ(loop.Settled(), held);
}

TEST(WallClockPacer, ReleaseEndsAPauseForGood) {
  WallClockPacer pacer(kMax);
  PacedLoop loop(&pacer);
  pacer.SetPaused(true);
  const long held = loop.Settled();
  pacer.Release();
  EXPECT_FALSE(pacer.paused());
  EXPECT_TRUE(loop.PassedBy(held + 100));
}

TEST(WallClockPacer, TheTimePausedIsTakenOutOfTheSchedule) {
  // at speed 1 a resumed loop would otherwise find every tick of the pause overdue
  WallClockPacer pacer(1.0);
  // the resuming thread exists before the clock starts (starting a thread may take a while)
  std::thread resume([&pacer] {
    while (!pacer.paused()) std::this_thread::yield();
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    pacer.SetPaused(false);
  });
  pacer.WaitUntil(0.0);
  pacer.SetPaused(true);
  pacer.WaitUntil(0.001);  // held for the pause
  resume.join();
  EXPECT_GE(pacer.paused_s(), 0.025);
  for (int k = 2; k <= 5; ++k) pacer.WaitUntil(k * 0.001);
  // the clock does not count the pause, and the ticks after it are on time (without the shift
  // all four would be some 30 ms late; a loaded machine may still wake one late)
  EXPECT_LT(pacer.Elapsed(), pacer.paused_s());
  EXPECT_LT(pacer.overruns(), 4);
}

TEST(WallClockPacer, SpeedScalesTheWallTimeOfEachTick) {
  WallClockPacer pacer(4.0);
  pacer.WaitUntil(0.0);
  const auto before = std::chrono::steady_clock::now();
  pacer.WaitUntil(0.08);  // 20 ms of wall time at 4x
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count();
  EXPECT_GE(waited, 0.0195);
  EXPECT_LT(waited, 0.07);
}

}  // namespace
}  // namespace teleop::app
