#pragma once
/// Ctrl-C for a run: SIGINT and SIGTERM only count, in one async-signal-safe flag; the tick loop
/// reads it once per tick (RunOptions::interrupts) and ends the run the orderly way (the arm
/// holds, the stylus force goes to zero, what ran is written and marked interrupted). A second
/// signal abandons the plots and the video still to be finished.
///
/// The count is a lock-free std::atomic<int>, not a volatile sig_atomic_t: a lock-free atomic
/// may be changed in a signal handler (C++17 [support.signal]) and, unlike a volatile, read
/// from other threads without a data race — a signal lands on any thread of the process, and a
/// viewed run reads the count on two (the tick loop and the window).

#include <atomic>
#include <csignal>

#include "app/teleop_error.h"  // kExitInterrupted, the exit code of a run ended by a signal

namespace teleop::app {

/// Installs the handler for SIGINT and SIGTERM (system calls restart after it).
void InstallInterruptHandler();
/// The count the handler increments (0 until a signal arrives).
const std::atomic<int>* InterruptCount();

}  // namespace teleop::app
