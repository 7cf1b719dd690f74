#pragma once
/// The exit codes of `teleop` and the one error hierarchy behind them.
///
/// Every error that can reach the command line derives from TeleopError, which carries the exit
/// code it maps to; `teleop` catches TeleopError once and returns exit_code(). The two branches
/// name the two kinds of failure a user can act on:
///   BadInputError (exit 2)  the input is wrong: a scenario, a trace, a URDF, an MJCF
///                           (ScenarioError, TraceError, ModelError, MujocoLoadError)
///   DeviceIoError (exit 3)  the input is right, the world is not: a device, a file system, the
///                           renderer (DeviceError, OutputError, RenderError)
/// Anything else that reaches the top (a core constructor's std::invalid_argument from a config
/// Validate() the loader did not catch first, a std::bad_alloc) is caught there too, so the stack
/// always unwinds and the destructors run (the hardware backend's hold among them).

#include <stdexcept>
#include <string>

namespace teleop::app {

/// Exit codes of `teleop`; README.md, "Command line", has the same table for users.
enum ExitCode : int {
  kExitOk = 0,
  kExitExpectationFailed = 1,  ///< a scenario expectation failed
  kExitBadInput = 2,           ///< bad input or usage
  kExitDeviceError = 3,        ///< device or I/O failure
  kExitInterrupted = 130,      ///< stopped by SIGINT or SIGTERM (128 + SIGINT, as shells report)
};

/// The base of every error `teleop` reports: what() is the message, exit_code() the exit code.
class TeleopError : public std::runtime_error {
 public:
  TeleopError(ExitCode exit_code, const std::string& what)
      : std::runtime_error(what), exit_code_(exit_code) {}
  ExitCode exit_code() const { return exit_code_; }

 private:
  ExitCode exit_code_;
};

/// Bad input: exit 2.
class BadInputError : public TeleopError {
 public:
  explicit BadInputError(const std::string& what) : TeleopError(kExitBadInput, what) {}
};

/// A device or I/O failure: exit 3.
class DeviceIoError : public TeleopError {
 public:
  explicit DeviceIoError(const std::string& what) : TeleopError(kExitDeviceError, what) {}
};

}  // namespace teleop::app
