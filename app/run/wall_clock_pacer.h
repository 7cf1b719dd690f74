#pragma once
/// Paces a control loop on the wall clock, for runs with a live device (the real arm, the Touch,
/// a UDP stylus): WaitUntil(t_s) returns when t_s seconds have passed since the first call. A
/// simulated run never uses it and runs as fast as it can.

#include <chrono>

namespace teleop::app {

class WallClockPacer {
 public:
  /// Sleeps until t_s [s] after the first call (which starts the clock and returns at once).
  /// A tick that is already late returns at once and counts as an overrun.
  void WaitUntil(double t_s);

  /// Seconds of wall time since the first call (0 before it).
  double Elapsed() const;
  /// Ticks that found the deadline already more than one millisecond past.
  long overruns() const { return overruns_; }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_{};
  bool started_{false};
  long overruns_{0};
};

}  // namespace teleop::app
