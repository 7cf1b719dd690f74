// The stand-in for builds with TELEOP_WITH_VIEWER=OFF: asking for a window is a clear error.
#include "app/viewer/viewer_window.h"

namespace teleop::app {

bool ViewerAvailable() { return false; }

struct ViewerWindow::Impl {};

ViewerWindow::ViewerWindow(const mjModel&, const ViewerConfig&, LiveView*) {
  throw ViewerError(
      "--view: this build has no viewer (configured with TELEOP_WITH_VIEWER=OFF); install "
      "libglfw3-dev (scripts/setup.sh) and configure with -DTELEOP_WITH_VIEWER=ON");
}
ViewerWindow::~ViewerWindow() = default;
// unreachable: no window is ever constructed in this build
bool ViewerWindow::Run(const std::atomic<int>*) { return false; }

}  // namespace teleop::app
