#include "app/run/wall_clock_pacer.h"

#include <cmath>
#include <thread>

namespace teleop::app {
namespace {

template <typename Duration>
Duration Seconds(double s) {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(s));
}

}  // namespace

WallClockPacer::WallClockPacer(double speed) : speed_(speed) {}

void WallClockPacer::WaitUntil(double t_s) {
  if (paused_.load()) HoldWhilePaused();
  if (std::isinf(speed_)) return;
  const double wall_s = t_s / speed_;
  if (!started_) {
    // the first call is t = 0 of the loop, whatever t_s says
    start_ = Clock::now() - Seconds<Clock::duration>(wall_s);
    started_ = true;
    return;
  }
  const Clock::time_point deadline = start_ + Seconds<Clock::duration>(wall_s);
  const Clock::time_point now = Clock::now();
  if (now > deadline + std::chrono::milliseconds(1)) {
    ++overruns_;
    return;
  }
  std::this_thread::sleep_until(deadline);
}

void WallClockPacer::HoldWhilePaused() {
  const Clock::time_point began = Clock::now();
  {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [this] { return !paused_.load() || steps_ > 0 || released_; });
    if (steps_ > 0 && paused_.load()) --steps_;
  }
  // the pause is taken out of the schedule: the loop goes on from where it was
  const Clock::duration held = Clock::now() - began;
  paused_s_ += std::chrono::duration<double>(held).count();
  if (started_) start_ += held;
}

double WallClockPacer::Elapsed() const {
  if (!started_) return 0.0;
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

void WallClockPacer::SetPaused(bool paused) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    paused_.store(paused);
    steps_ = 0;
  }
  changed_.notify_all();
}

void WallClockPacer::Step() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!paused_.load()) return;
    ++steps_;
  }
  changed_.notify_all();
}

void WallClockPacer::Release() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    released_ = true;
    paused_.store(false);
  }
  changed_.notify_all();
}

}  // namespace teleop::app
