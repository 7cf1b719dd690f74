#include "tests/support/x_display.h"

#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <memory>
#include <thread>
#include <utility>

namespace teleop::testing {
namespace {

using Clock = std::chrono::steady_clock;

struct DisplayCloser {
  void operator()(Display* d) const { XCloseDisplay(d); }
};
using DisplayPtr = std::unique_ptr<Display, DisplayCloser>;

DisplayPtr Open() { return DisplayPtr(XOpenDisplay(nullptr)); }

// a test must not die of a window that vanished between two calls
int IgnoreXErrors(Display*, XErrorEvent*) { return 0; }

unsigned long FindIn(Display* d, Window parent, const std::string& title) {
  Window root = 0, up = 0, *children = nullptr;
  unsigned int n = 0;
  if (!XQueryTree(d, parent, &root, &up, &children, &n)) return 0;
  unsigned long found = 0;
  for (unsigned int i = 0; i < n && found == 0; ++i) {
    char* name = nullptr;
    if (XFetchName(d, children[i], &name) && name != nullptr) {
      if (title == name) found = children[i];
      XFree(name);
    }
    if (found == 0) found = FindIn(d, children[i], title);
  }
  if (children != nullptr) XFree(children);
  return found;
}

}  // namespace

XvfbServer::XvfbServer(int width, int height) {
  int ready[2];
  if (pipe(ready) != 0) {
    error_ = "pipe failed";
    return;
  }
  const std::string screen = std::to_string(width) + "x" + std::to_string(height) + "x24";
  const std::string fd = std::to_string(ready[1]);
  pid_ = fork();
  if (pid_ == 0) {
    close(ready[0]);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    execlp("Xvfb", "Xvfb", "-displayfd", fd.c_str(), "-screen", "0", screen.c_str(), "-nolisten",
           "tcp", "-noreset", static_cast<char*>(nullptr));
    _exit(127);
  }
  close(ready[1]);
  // the server writes its display number, then a newline, once it accepts connections
  std::string number;
  const Clock::time_point deadline = Clock::now() + std::chrono::seconds(20);
  while (Clock::now() < deadline) {
    pollfd p{ready[0], POLLIN, 0};
    if (poll(&p, 1, 100) <= 0) continue;
    char c;
    if (read(ready[0], &c, 1) != 1) break;
    if (c == '\n') break;
    number += c;
  }
  close(ready[0]);
  if (number.empty()) {
    error_ = "Xvfb did not start (is Debian's xvfb installed? scripts/setup.sh)";
    return;
  }
  display_ = ":" + number;
  if (const char* old = std::getenv("DISPLAY")) {
    had_display_ = true;
    previous_display_ = old;
  }
  setenv("DISPLAY", display_.c_str(), 1);
  XSetErrorHandler(IgnoreXErrors);
}

XvfbServer::~XvfbServer() {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  if (had_display_) {
    setenv("DISPLAY", previous_display_.c_str(), 1);
  } else {
    unsetenv("DISPLAY");
  }
}

unsigned long FindWindow(const std::string& title, double timeout_s) {
  const Clock::time_point deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  while (Clock::now() < deadline) {
    if (DisplayPtr d = Open()) {
      if (const unsigned long w = FindIn(d.get(), DefaultRootWindow(d.get()), title)) {
        XWindowAttributes a;
        // mapped: GLFW has shown it
        if (XGetWindowAttributes(d.get(), w, &a) && a.map_state == IsViewable) return w;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return 0;
}

bool WindowExists(unsigned long window) {
  DisplayPtr d = Open();
  XWindowAttributes a;
  return d && XGetWindowAttributes(d.get(), window, &a) != 0;
}

Capture CaptureWindow(unsigned long window) {
  Capture capture;
  DisplayPtr d = Open();
  XWindowAttributes a;
  if (!d || !XGetWindowAttributes(d.get(), window, &a)) return capture;
  XImage* image = XGetImage(d.get(), window, 0, 0, a.width, a.height, AllPlanes, ZPixmap);
  if (image == nullptr) return capture;
  capture.width = a.width;
  capture.height = a.height;
  capture.rgb.resize(static_cast<std::size_t>(a.width) * a.height * 3);
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const unsigned long p = XGetPixel(image, x, y);
      unsigned char* out = &capture.rgb[(static_cast<std::size_t>(y) * a.width + x) * 3];
      out[0] = static_cast<unsigned char>((p & image->red_mask) >> 16);
      out[1] = static_cast<unsigned char>((p & image->green_mask) >> 8);
      out[2] = static_cast<unsigned char>(p & image->blue_mask);
    }
  }
  XDestroyImage(image);
  return capture;
}

bool WaitForChangingPicture(unsigned long window, double timeout_s) {
  const Clock::time_point deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                        std::chrono::duration<double>(timeout_s));
  const auto blank = [](const Capture& shot) {
    for (std::size_t i = 3; i < shot.rgb.size(); ++i) {
      if (shot.rgb[i] != shot.rgb[i % 3]) return false;
    }
    return true;
  };
  Capture previous;
  while (Clock::now() < deadline) {
    Capture shot = CaptureWindow(window);
    if (!blank(shot)) {
      if (!previous.rgb.empty() && shot.rgb != previous.rgb) return true;
      previous = std::move(shot);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

bool CloseWindow(unsigned long window) {
  DisplayPtr d = Open();
  if (!d) return false;
  XEvent event{};
  event.xclient.type = ClientMessage;
  event.xclient.window = window;
  event.xclient.message_type = XInternAtom(d.get(), "WM_PROTOCOLS", False);
  event.xclient.format = 32;
  event.xclient.data.l[0] = static_cast<long>(XInternAtom(d.get(), "WM_DELETE_WINDOW", False));
  event.xclient.data.l[1] = CurrentTime;
  const bool sent = XSendEvent(d.get(), window, False, NoEventMask, &event) != 0;
  XFlush(d.get());
  return sent;
}

int Xdotool(const std::string& args) {
  const int status = std::system(("xdotool " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace teleop::testing
