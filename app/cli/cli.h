#pragma once
/// The `teleop` command line: parses, dispatches to one subcommand, and maps every failure to an
/// exit code. Streams are injected so tests run the real command in-process.

#include <ostream>

namespace teleop::app {

/// Exit codes of `teleop` (DESIGN §7).
enum ExitCode : int {
  kExitOk = 0,
  kExitExpectationFailed = 1,  ///< a scenario expectation failed
  kExitBadInput = 2,           ///< bad input or usage
  kExitDeviceError = 3,        ///< device or I/O failure
};

/// Runs `teleop` with argv[0..argc). Writes results to `out`, diagnostics to `err`; a progress
/// line is drawn on `out` only if `out_is_terminal`.
int RunCli(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
           bool out_is_terminal = false);

}  // namespace teleop::app
