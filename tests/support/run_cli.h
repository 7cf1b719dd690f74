#pragma once
/// Runs the real `teleop` command line in-process and captures what it prints.
///
/// Tests never open a real device: a `teleop run` that would drive the arm (robot.backend hardware)
/// on a port outside the test's temporary directory and the pseudo-terminals of the Dynamixel
/// emulator (/dev/pts/N) is not run; the test fails instead, naming the port. Without this guard a
/// test that forgot robot.port would power the arm at /dev/ttyDXL on a lab PC with it plugged in.

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "app/cli/cli.h"
#include "app/scenario/scenario_loader.h"

namespace teleop::testing {

struct CliResult {
  int code;
  std::string out, err;
};

/// A serial port a test may open: a file in gtest's temporary directory or a pseudo-terminal.
inline bool IsTestPort(const std::string& port) {
  const std::string temp = ::testing::TempDir();
  return (!temp.empty() && port.compare(0, temp.size(), temp) == 0) ||
         port.compare(0, 9, "/dev/pts/") == 0;
}

/// The port `teleop args...` would open for a hardware run that is not IsTestPort, or "". Reads
/// each *.yaml argument with the --set and --backend overrides as `run` would; a file that does not
/// load opens nothing (the command fails before it could).
inline std::string RealDevicePort(const std::vector<std::string>& args) {
  if (args.empty() || args[0] != "run") return "";
  std::vector<std::string> overrides, scenarios;
  std::string backend;  // `run` applies --backend after every --set
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    const bool has_next = i + 1 < args.size();
    if (a == "--set" && has_next) {
      overrides.push_back(args[++i]);
    } else if (a.rfind("--set=", 0) == 0) {
      overrides.push_back(a.substr(6));
    } else if (a == "--backend" && has_next) {
      backend = args[++i];
    } else if (a.rfind("--backend=", 0) == 0) {
      backend = a.substr(10);
    } else if (a.size() > 5 && a.compare(a.size() - 5, 5, ".yaml") == 0) {
      scenarios.push_back(a);
    }
  }
  if (!backend.empty()) overrides.push_back("robot.backend=" + backend);
  for (const std::string& path : scenarios) {
    try {
      const app::Scenario scenario = app::LoadScenario(path, overrides);
      if (scenario.robot.backend == app::RobotBackendKind::kHardware &&
          !IsTestPort(scenario.robot.port)) {
        return scenario.robot.port;
      }
    } catch (...) {
    }
  }
  return "";
}

/// `teleop args...`; refused (a test failure, code -1) if it would open a real device.
inline CliResult RunTeleop(std::vector<std::string> args) {
  if (const std::string port = RealDevicePort(args); !port.empty()) {
    ADD_FAILURE() << "this test would open the real device " << port
                  << "; give robot.port a path in its temporary directory or an emulator's port";
    return {-1, "", ""};
  }
  args.insert(args.begin(), "teleop");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = app::RunCli(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

}  // namespace teleop::testing
