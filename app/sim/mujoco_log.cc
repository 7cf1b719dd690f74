#include "app/sim/mujoco_log.h"

#include <mujoco/mujoco.h>

#include <cstdio>
#include <cstdlib>

namespace teleop::app {
namespace {

void PrintWarning(const char* message) { std::fprintf(stderr, "MuJoCo warning: %s\n", message); }

void PrintErrorAndExit(const char* message) {
  std::fprintf(stderr, "MuJoCo error: %s\n", message);
  std::exit(3);
}

}  // namespace

void RouteMujocoMessagesToStderr() {
  mju_user_warning = PrintWarning;
  mju_user_error = PrintErrorAndExit;
}

}  // namespace teleop::app
