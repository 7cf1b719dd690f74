#pragma once
/// `teleop run SCENARIO` and `teleop validate SCENARIO`.

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace teleop::app {

struct RunCommandOptions {
  std::string scenario_path;
  std::string out_dir;
  std::string backend;           ///< "" keeps the scenario's robot.backend
  std::vector<std::string> set;  ///< --set key=value, in order
  bool quiet{false};
  bool render{false};           ///< --render
  bool no_plots{false};         ///< --no-plots
  std::string telemetry;        ///< --telemetry udp://host:port
  bool telemetry_given{false};  ///< --telemetry appeared (maybe without a value)
  int telemetry_every{10};      ///< --telemetry-every N
  std::string record_trace;     ///< --record-trace FILE
};

CLI::App* AddRunCommand(CLI::App* root, RunCommandOptions* options);
CLI::App* AddValidateCommand(CLI::App* root, RunCommandOptions* options);

/// Runs the scenario; prints where the outputs went and each expectation. Returns an ExitCode:
/// 1 if an expectation failed, 2 for bad input, 3 for a device or I/O failure.
int RunRun(const RunCommandOptions& options, bool terminal, std::ostream& out, std::ostream& err);
/// Loads and checks only. Returns kExitOk or kExitBadInput.
int RunValidate(const RunCommandOptions& options, std::ostream& out, std::ostream& err);

}  // namespace teleop::app
