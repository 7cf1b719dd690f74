#pragma once
/// LiveView: what a viewed run's tick loop (its own thread) and the viewer window (the main
/// thread) share. Every member is safe to use from both threads as documented; neither side ever
/// waits for the other: the loop publishes a ViewFrame per tick, the window takes the newest.

#include <atomic>

#include "app/hardware/latest_value.h"
#include "app/viewer/view_frame.h"

namespace teleop::app {

class WallClockPacer;
class MouseStylus;

struct LiveView {
  /// loop → window: the newest tick (one producer, the loop; one consumer, the window)
  LatestValue<ViewFrame> frames;
  /// window → loop: the window was closed; the loop ends the run as an interrupted one
  std::atomic<bool> stop_requested{false};
  /// loop → window: the loop has ended (all ticks ran, or it stopped); the window closes
  std::atomic<bool> loop_finished{false};
  /// the window's count of frames drawn (ViewerSink reports it as viewer.frames)
  std::atomic<long> frames_drawn{0};
  /// the loop's pacer: the window pauses, steps and releases it (its thread-safe members)
  WallClockPacer* pacer{nullptr};
  /// master.source: mouse: the stylus the window moves (its window-thread members); else null
  MouseStylus* mouse{nullptr};
};

}  // namespace teleop::app
