#pragma once
/// A deliberate crash for tests of what survives one (a study's worker, a run's job).

#include <csignal>
#include <cstdlib>

namespace teleop::testing {

/// Ends the process by SIGSEGV, as a wild pointer would. The default action is restored first:
/// AddressSanitizer (the sanitized build of this suite) installs a SIGSEGV handler that reports
/// and exits with a status, which is not the death by signal the caller tests for.
[[noreturn]] inline void CrashWithSigsegv() {
  std::signal(SIGSEGV, SIG_DFL);
  std::raise(SIGSEGV);
  std::abort();
}

}  // namespace teleop::testing
