#include "app/run/interrupt.h"

namespace teleop::app {
namespace {

// the one flag a signal may touch
std::atomic<int> g_interrupts{0};
static_assert(std::atomic<int>::is_always_lock_free, "the handler needs a lock-free atomic");

extern "C" void CountInterrupt(int /*signal*/) {
  const int count = g_interrupts.load();
  if (count < 1000) g_interrupts.store(count + 1);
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

const std::atomic<int>* InterruptCount() { return &g_interrupts; }

}  // namespace teleop::app
