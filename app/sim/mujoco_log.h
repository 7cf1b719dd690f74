#pragma once
/// MuJoCo reports warnings and errors through two process-wide function pointers, and by default
/// writes a MUJOCO_LOG.TXT into the working directory and exits on errors. The executable routes
/// both to stderr instead; a MuJoCo error is then fatal with exit code 3.

namespace teleop::app {

/// Installs the stderr handlers. Call once from main(), before any MuJoCo call.
void RouteMujocoMessagesToStderr();

}  // namespace teleop::app
