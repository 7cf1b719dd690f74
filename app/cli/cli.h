#pragma once
/// The `teleop` command line: parses, dispatches to one subcommand, and maps every failure to an
/// exit code. Streams are injected so tests run the real command in-process.

#include <ostream>

#include "app/teleop_error.h"  // ExitCode: the exit codes, also tabled in README.md "Command line"

namespace teleop::app {

/// Runs `teleop` with argv[0..argc). Writes results to `out`, diagnostics to `err`; a progress
/// line is drawn on `out` only if `out_is_terminal`. Never throws: a usage error is kExitBadInput
/// with a hint ("did you mean 'run'?", "Run 'teleop run --help'"), and an exception from a
/// command is reported and mapped by ReportException (app/cli/report_exception.h).
int RunCli(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
           bool out_is_terminal = false);

}  // namespace teleop::app
