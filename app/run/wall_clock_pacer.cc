#include "app/run/wall_clock_pacer.h"

#include <thread>

namespace teleop::app {

void WallClockPacer::WaitUntil(double t_s) {
  if (!started_) {
    // the first call is t = 0 of the loop, whatever t_s says
    start_ = Clock::now() -
             std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t_s));
    started_ = true;
    return;
  }
  const Clock::time_point deadline =
      start_ + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t_s));
  const Clock::time_point now = Clock::now();
  if (now > deadline + std::chrono::milliseconds(1)) {
    ++overruns_;
    return;
  }
  std::this_thread::sleep_until(deadline);
}

double WallClockPacer::Elapsed() const {
  if (!started_) return 0.0;
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

}  // namespace teleop::app
