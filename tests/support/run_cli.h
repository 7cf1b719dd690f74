#pragma once
/// Runs the real `teleop` command line in-process and captures what it prints.

#include <sstream>
#include <string>
#include <vector>

#include "app/cli/cli.h"

namespace teleop::testing {

struct CliResult {
  int code;
  std::string out, err;
};

/// `teleop args...`
inline CliResult RunTeleop(std::vector<std::string> args) {
  args.insert(args.begin(), "teleop");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = app::RunCli(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

}  // namespace teleop::testing
