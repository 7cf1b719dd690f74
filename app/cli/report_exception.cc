#include "app/cli/report_exception.h"

#include <exception>
#include <stdexcept>

namespace teleop::app {

ExitCode ReportException(std::string_view command, std::ostream& err) {
  try {
    throw;
  } catch (const TeleopError& e) {
    err << command << ": " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::invalid_argument& e) {
    err << command << ": internal configuration check failed (the scenario check should have "
        << "caught this first; please report it): " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    err << command << ": " << e.what() << "\n";
  } catch (...) {
    err << command << ": unknown error\n";
  }
  return kExitDeviceError;
}

}  // namespace teleop::app
