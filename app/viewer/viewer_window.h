#pragma once
/// ViewerWindow: a live window on a run (GLFW, MuJoCo's mjv_/mjr_ renderer on the window's own
/// OpenGL context). It draws the newest ViewFrame of a LiveView at the display's rate (at most
/// ViewerConfig::max_fps) from its own mjData, never touching the loop's: the arm, the box, the
/// target marker, the contact force and the rendered stylus force as arrows, a bar for the
/// stylus force against the device limit, and an overlay (time, forces, real-time factor,
/// overruns, pace).
///
/// Controls
///   left drag          orbit the free camera (Shift: about the vertical)
///   right drag         pan;  wheel, middle drag: zoom
///   Tab / Shift+Tab    next / previous camera: the free one, then the model's named cameras
///   Space              pause / resume the run;  Right arrow: one tick while paused
///   Esc or closing     ends the run (as Ctrl-C does)
///   with master.source: mouse —
///   Ctrl + left drag   moves the stylus in the camera's image plane (the target follows the
///                      pointer);  Ctrl + wheel: moves it in depth;  C: toggles the clutch
///
/// Create, run and destroy on the main thread (GLFW's rule for windows and events).

#include <mujoco/mujoco.h>

#include <atomic>
#include <csignal>
#include <memory>
#include <string>

#include "app/render/offscreen_recorder.h"  // CameraSpec
#include "app/teleop_error.h"
#include "app/viewer/live_view.h"

namespace teleop::app {

/// No display, a display that refuses the window, or a build without the viewer: exit 2.
class ViewerError : public BadInputError {
 public:
  explicit ViewerError(const std::string& what) : BadInputError(what) {}
};

/// True if this build has the viewer (TELEOP_WITH_VIEWER=ON).
bool ViewerAvailable();

struct ViewerConfig {
  int width{960};  ///< window size [screen pixels]
  int height{540};
  std::string title{"teleop"};
  CameraSpec camera;     ///< the free camera's start (as the video's)
  double max_fps{60.0};  ///< frame-rate cap where the display does not pace the swaps (Xvfb)
  /// Scene quality: off by default, which is what a software renderer can draw at 30+ fps.
  bool shadows{false};
  bool reflections{false};
  int multisamples{0};
};

class ViewerWindow {
 public:
  /// Opens the window on $DISPLAY. `model` and `live` must outlive the window. Throws ViewerError
  /// (DISPLAY unset, the server refuses, no OpenGL context; a build without the viewer).
  ViewerWindow(const mjModel& model, const ViewerConfig& config, LiveView* live);
  ~ViewerWindow();
  ViewerWindow(const ViewerWindow&) = delete;
  ViewerWindow& operator=(const ViewerWindow&) = delete;

  /// Draws and handles input until the loop finishes (live->loop_finished), the user closes the
  /// window (or presses Esc), or `interrupts` counts a signal. Closing or a signal sets
  /// live->stop_requested and releases a paused pacer. Returns true if the user closed it.
  bool Run(const std::atomic<int>* interrupts);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace teleop::app
