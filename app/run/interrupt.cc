#include "app/run/interrupt.h"

namespace teleop::app {
namespace {

// the one flag a signal may touch
volatile std::sig_atomic_t g_interrupts = 0;

extern "C" void CountInterrupt(int /*signal*/) {
  if (g_interrupts < 1000) g_interrupts = g_interrupts + 1;
}

}  // namespace

void InstallInterruptHandler() {
  struct sigaction action {};
  action.sa_handler = CountInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

const volatile std::sig_atomic_t* InterruptCount() { return &g_interrupts; }

}  // namespace teleop::app
