#pragma once
/// Paces a control loop on the wall clock: WaitUntil(t_s) returns when t_s / speed seconds have
/// passed since the first call. Runs with a live device (the real arm, the Touch, a UDP stylus)
/// are paced at speed 1; a viewed simulated run at the --speed asked for (+inf: as fast as it
/// can, but still pausable). An unviewed simulated run has no pacer and runs as fast as it can.
///
/// Threads: WaitUntil, Elapsed, overruns and paused_s belong to the loop's thread. SetPaused,
/// Step, Release, paused and speed may be called from any thread (the viewer's): while paused,
/// WaitUntil blocks until resumed, stepped (one tick through) or released; the time spent
/// paused is taken out of the schedule, so a resumed loop does not race to catch up and its
/// ticks do not count as overruns.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>

namespace teleop::app {

class WallClockPacer {
 public:
  /// `speed`: simulated seconds per wall second, > 0; +inf does not wait.
  explicit WallClockPacer(double speed = 1.0);

  /// Sleeps until t_s / speed [s] after the first call (which starts the clock and returns at
  /// once). A tick that is already late returns at once and counts as an overrun.
  void WaitUntil(double t_s);

  /// Seconds of wall time since the first call (0 before it).
  double Elapsed() const;
  /// Ticks that found the deadline already more than one millisecond past.
  long overruns() const { return overruns_; }
  /// Wall time spent paused [s].
  double paused_s() const { return paused_s_; }
  /// Whether the loop's thread runs under real-time scheduling (app/run/realtime_priority.h).
  bool realtime() const { return realtime_; }
  void set_realtime(bool realtime) { realtime_ = realtime; }

  double speed() const { return speed_; }
  /// Pauses or resumes the loop (at its next WaitUntil).
  void SetPaused(bool paused);
  bool paused() const { return paused_.load(); }
  /// While paused: lets exactly one more tick through.
  void Step();
  /// Ends every wait for good (the run is stopping): WaitUntil returns at once from now on.
  void Release();

 private:
  using Clock = std::chrono::steady_clock;
  // blocks while paused, unless a step is granted or the pacer is released
  void HoldWhilePaused();

  const double speed_;
  Clock::time_point start_{};
  bool started_{false};
  long overruns_{0};
  double paused_s_{0.0};
  bool realtime_{false};

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::atomic<bool> paused_{false};
  long steps_{0};  // granted, guarded by mutex_
  bool released_{false};  // guarded by mutex_
};

}  // namespace teleop::app
