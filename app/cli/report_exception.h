#pragma once
/// The one place an exception becomes a message and an exit code.

#include <ostream>
#include <string_view>

#include "app/teleop_error.h"

namespace teleop::app {

/// Call only inside a catch block (`catch (...) { return ReportException("teleop run", err); }`).
/// Writes "<command>: <what>" and a newline to `err` and returns the exit code of the exception
/// being handled:
///   TeleopError                its exit_code()
///   std::invalid_argument      kExitBadInput, named as an internal configuration check (a core
///                              constructor's Validate() that the scenario check should have met
///                              first)
///   any other std::exception   kExitDeviceError
///   anything else              kExitDeviceError, "unknown error"
/// Catching at all is the point: the C++ standard leaves it to the implementation whether the
/// stack is unwound before std::terminate when no handler exists ([except.handle]/9), so only a
/// caught exception is sure to run the destructors (the hardware backend's hold among them).
ExitCode ReportException(std::string_view command, std::ostream& err);

}  // namespace teleop::app
