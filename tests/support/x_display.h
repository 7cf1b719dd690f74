#pragma once
/// Test support for the viewer: a private X server (Xvfb with Mesa's software GLX) started and
/// stopped by the test itself, and what a test does to a window from outside the program — find
/// it by title, capture its pixels, close it as a window manager would, and drive the mouse and
/// keyboard through xdotool (XTEST).

#include <sys/types.h>

#include <string>
#include <vector>

namespace teleop::testing {

/// An Xvfb server on a free display number (-displayfd: the server picks it and says so when it
/// is ready to accept clients). DISPLAY is set for this process and its children while it runs.
class XvfbServer {
 public:
  /// Starts Xvfb with one screen of width×height×24 and waits (up to 20 s) until it is ready.
  /// ok() is false (and error() says why) if it could not.
  XvfbServer(int width = 1280, int height = 800);
  ~XvfbServer();
  XvfbServer(const XvfbServer&) = delete;
  XvfbServer& operator=(const XvfbServer&) = delete;

  bool ok() const { return !display_.empty(); }
  const std::string& error() const { return error_; }
  const std::string& display() const { return display_; }  ///< ":N"

 private:
  pid_t pid_{-1};
  std::string display_;
  std::string error_;
  std::string previous_display_;
  bool had_display_{false};
};

/// An RGB capture of a window, rows top-down.
struct Capture {
  int width{0};
  int height{0};
  std::vector<unsigned char> rgb;
  const unsigned char* At(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

/// The top-level window whose title is `title`, waiting up to `timeout_s`; 0 if none appeared.
unsigned long FindWindow(const std::string& title, double timeout_s);
/// Whether the window still exists.
bool WindowExists(unsigned long window);
/// Captures the window's pixels from the X server (as xwd would). Empty on failure.
Capture CaptureWindow(unsigned long window);
/// Waits (up to `timeout_s`) until the window shows a picture that changes: a capture unlike the
/// one before it. A window is mapped before its first frame (blank), and a viewed run's first
/// frames are all alike until its loop ticks (the overlay's clock then moves), so this is the
/// moment input reaches a running session. False if the picture never changed.
bool WaitForChangingPicture(unsigned long window, double timeout_s);
/// Asks the window to close (WM_DELETE_WINDOW, what a window manager's close button sends).
bool CloseWindow(unsigned long window);
/// Runs `xdotool ARGS` with the test's DISPLAY; returns its exit code.
int Xdotool(const std::string& args);

}  // namespace teleop::testing
