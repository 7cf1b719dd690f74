#pragma once
/// `teleop check RESULTS.csv|SUMMARY.json --baseline FILE [--rtol R] [--atol A] [--junit OUT.xml]
/// [--update-baseline]`: compares every figure of a study's results.csv or a run's summary.json
/// (app/study/results_table.h) with a baseline (app/study/check.h).
///
/// Prints the table of what changed, the runs that failed or ended in error, and a count line.
/// Exit codes: 0 nothing changed and every run is ok; 1 a change (a figure outside its tolerance,
/// null against a number, a figure or run that appeared or disappeared), a failed expectation or
/// a run in error; 2 bad input or usage (a missing or malformed results file or baseline, named
/// FILE:LINE); 3 the JUnit file or the baseline cannot be written.
/// --junit OUT.xml writes the JUnit XML (app/report/junit_writer.h) atomically, whatever the
/// outcome. --update-baseline writes the baseline from the results instead (atomically, keeping
/// the tolerances block of the existing file, if any) and exits 0.

#include <CLI/CLI.hpp>
#include <optional>
#include <ostream>
#include <string>

namespace teleop::app {

struct CheckCommandOptions {
  std::string results_path;
  std::string baseline_path;
  std::optional<double> rtol;
  std::optional<double> atol;
  std::string junit_path;  ///< "" writes none
  bool update_baseline{false};
};

CLI::App* AddCheckCommand(CLI::App* root, CheckCommandOptions* options);

/// Runs the check; returns an ExitCode. Throws TeleopError for bad input or output failures (the
/// caller reports it, app/cli/report_exception.h).
int RunCheck(const CheckCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace teleop::app
