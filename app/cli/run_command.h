#pragma once
/// `teleop run SCENARIO...` and `teleop validate SCENARIO...`.

#include <CLI/CLI.hpp>
#include <limits>
#include <ostream>
#include <string>
#include <vector>

#include "app/report/mcap_writer.h"

namespace teleop::app {

struct RunCommandOptions {
  std::vector<std::string> scenario_paths;  ///< one or more scenario files, in order
  std::string out_dir;  ///< one scenario: its output folder; several: the parent of <name>/
  std::string backend;  ///< "" keeps the scenario's robot.backend
  std::vector<std::string> set;  ///< --set key=value, in order
  bool quiet{false};
  bool render{false};           ///< --render
  bool no_plots{false};         ///< --no-plots
  bool no_report{false};        ///< --no-report
  bool no_mcap{false};          ///< --no-mcap
  McapCompression mcap_compression{McapCompression::kZstd};  ///< --mcap-compression
  std::string telemetry;        ///< --telemetry udp://host:port
  bool telemetry_given{false};  ///< --telemetry appeared (maybe without a value)
  int telemetry_every{10};      ///< --telemetry-every N
  std::string record_trace;     ///< --record-trace FILE
  bool view{false};             ///< --view: a live window
  /// --speed: simulated s per wall s (+inf for "max"); NaN when not given (1 with --view)
  double speed{std::numeric_limits<double>::quiet_NaN()};
  bool until_stopped{false};  ///< --until-stopped: duration_s = .inf
  int view_width{960};        ///< --view-size WxH
  int view_height{540};
  double view_fps{60.0};  ///< --view-fps
};

CLI::App* AddRunCommand(CLI::App* root, RunCommandOptions* options);
CLI::App* AddValidateCommand(CLI::App* root, RunCommandOptions* options);

/// Runs the scenarios one after the other; prints for each where its outputs went and each
/// expectation. All files are loaded first: if any is bad, each bad one is reported and nothing
/// runs (kExitBadInput). Each scenario goes to --out (one file), to --out/<name>/ (several), or to
/// renders/<name>/ (no --out); two scenarios of one name are refused. Returns the worst (highest)
/// ExitCode of the runs: 1 if an expectation failed, 2 for bad input, 3 for a device or I/O
/// failure; a run that ends with kExitInterrupted stops the rest.
int RunRun(const RunCommandOptions& options, bool terminal, std::ostream& out, std::ostream& err);
/// Loads and checks every file, reporting each ("PATH: ok (...)" on `out`, or its error on `err`),
/// runs nothing. Returns kExitOk if all are good, else the worst exit code (kExitBadInput).
int RunValidate(const RunCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace teleop::app
