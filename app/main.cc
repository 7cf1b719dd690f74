// teleop: the command-line entry point. Parsing and dispatch live in app/cli.
#include <unistd.h>

#include <csignal>
#include <iostream>

#include "app/cli/cli.h"
#include "app/run/interrupt.h"
#include "app/sim/mujoco_log.h"

int main(int argc, char** argv) {
  // a video encoder that dies must surface as an error, not kill us through SIGPIPE
  std::signal(SIGPIPE, SIG_IGN);
  teleop::app::RouteMujocoMessagesToStderr();
  // Ctrl-C and SIGTERM end a run the orderly way (app/run/interrupt.h)
  teleop::app::InstallInterruptHandler();
  return teleop::app::RunCli(argc, argv, std::cout, std::cerr, isatty(STDOUT_FILENO) == 1);
}
