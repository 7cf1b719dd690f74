#include "app/cli/cli.h"

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <string>
#include <vector>

#include "app/build_info.h"
#include "app/cli/check_command.h"
#include "app/cli/filter_command.h"
#include "app/cli/fk_command.h"
#include "app/cli/report_exception.h"
#include "app/cli/run_command.h"
#include "app/cli/seiko_command.h"
#include "app/cli/suggest.h"
#include "app/cli/sweep_command.h"

namespace teleop::app {
namespace {

std::string VersionLine() {
  return std::string("teleop ") + BuildVersion() + " (commit " + BuildCommit() + ")";
}

bool IsNumber(const std::string& token) {
  char* end = nullptr;
  std::strtod(token.c_str(), &end);
  return !token.empty() && end == token.c_str() + token.size();
}

/// "--out=x" -> "--out"
std::string OptionName(const std::string& token) { return token.substr(0, token.find('=')); }

/// Every spelling of every option of `command` ("--out", "-h", "--help", ...).
std::vector<std::string> OptionNames(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* option : command.get_options()) {
    for (const std::string& name : option->get_lnames()) names.push_back("--" + name);
    for (const std::string& name : option->get_snames()) names.push_back("-" + name);
  }
  return names;
}

/// `token` is an option `command` does not have: says so, with the nearest it does have.
std::string UnknownOption(const CLI::App& command, const std::string& token) {
  const std::string name = OptionName(token);
  std::string message = "unknown option '" + name + "'";
  const std::string nearest = NearestName(name, OptionNames(command));
  if (!nearest.empty()) message += "; did you mean '" + nearest + "'?";
  return message;
}

bool HasOption(const CLI::App& command, const std::string& token) {
  const std::string name = OptionName(token);
  for (const std::string& known : OptionNames(command)) {
    if (known == name) return true;
  }
  return false;
}

/// The diagnostic for a command line CLI11 rejected with `error`: an unknown command or option
/// named with the nearest known one, otherwise CLI11's message; then where to read the usage.
std::string UsageError(const CLI::App& app, const CLI::ParseError& error, int argc,
                       const char* const* argv) {
  std::vector<std::string> commands;
  for (const CLI::App* command : app.get_subcommands({})) commands.push_back(command->get_name());
  // the root has only flags, so its first non-option word is the command
  std::string command_name;
  for (int i = 1; i < argc; ++i) {
    const std::string token = argv[i];
    if (token.empty() || token[0] != '-') {
      command_name = token;
      break;
    }
    if (!HasOption(app, token)) {
      return "teleop: " + UnknownOption(app, token) + "\nRun 'teleop --help' for usage.\n";
    }
  }
  if (command_name.empty()) {
    std::string list;
    for (const std::string& name : commands) list += (list.empty() ? "" : ", ") + name;
    return "teleop: a command is required (" + list + ")\nRun 'teleop --help' for usage.\n";
  }
  const CLI::App* command = nullptr;
  for (const CLI::App* candidate : app.get_subcommands({})) {
    if (candidate->get_name() == command_name) command = candidate;
  }
  if (command == nullptr) {
    std::string message = "teleop: unknown command '" + command_name + "'";
    const std::string nearest = NearestName(command_name, commands);
    if (!nearest.empty()) message += "; did you mean '" + nearest + "'?";
    return message + "\nRun 'teleop --help' for the commands.\n";
  }
  const std::string prefix = "teleop " + command_name;
  const std::string hint = "\nRun '" + prefix + " --help' for usage.\n";
  for (const std::string& token : command->remaining()) {
    if (token.size() > 1 && token[0] == '-' && !IsNumber(token) && !HasOption(*command, token)) {
      return prefix + ": " + UnknownOption(*command, token) + hint;
    }
  }
  return prefix + ": " + error.what() + hint;
}

int Dispatch(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
             bool out_is_terminal) {
  CLI::App app(
      "Bilateral haptic teleoperation testbed: a Geomagic Touch stylus drives a ViperX 300s arm.\n"
      "Exit codes: 0 ok, 1 an expectation failed, 2 bad input or usage, 3 device or I/O failure,\n"
      "130 interrupted (Ctrl-C).",
      "teleop");
  app.require_subcommand(1);
  app.set_version_flag("--version", VersionLine,
                       "print the version and the git commit this binary was built from");

  FkOptions fk_options;
  CLI::App* fk = AddFkCommand(&app, &fk_options);
  FilterOptions filter_options;
  CLI::App* filter = AddFilterCommand(&app, &filter_options);
  RunCommandOptions run_options;
  CLI::App* run = AddRunCommand(&app, &run_options);
  SeikoOptions seiko_options;
  CLI::App* seiko = AddSeikoCommand(&app, &seiko_options);
  RunCommandOptions validate_options;
  CLI::App* validate = AddValidateCommand(&app, &validate_options);
  SweepOptions sweep_options;
  CLI::App* sweep = AddSweepCommand(&app, &sweep_options);
  CheckCommandOptions check_options;
  CLI::App* check = AddCheckCommand(&app, &check_options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForVersion& e) {
    out << e.what() << "\n";
    return kExitOk;
  } catch (const CLI::CallForHelp&) {
    out << app.help();
    return kExitOk;
  } catch (const CLI::CallForAllHelp&) {
    out << app.help("", CLI::AppFormatMode::All);
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    // a subcommand's --help arrives here too, as CallForHelp thrown from it
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
      out << e.what();
      return kExitOk;
    }
    err << UsageError(app, e, argc, argv);
    return kExitBadInput;
  }

  const std::string command = "teleop " + app.get_subcommands().front()->get_name();
  try {
    if (*fk) return RunFk(fk_options, out, err);
    if (*filter) return RunFilter(filter_options, out, err);
    if (*run) return RunRun(run_options, out_is_terminal, out, err);
    if (*validate) return RunValidate(validate_options, out, err);
    if (*seiko) return RunSeiko(seiko_options, out, err);
    if (*sweep) return RunSweep(sweep_options, out_is_terminal, out, err);
    if (*check) return RunCheck(check_options, out, err);
  } catch (...) {
    return ReportException(command, err);
  }
  return kExitBadInput;  // unreachable: require_subcommand(1)
}

}  // namespace

int RunCli(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
           bool out_is_terminal) {
  try {
    return Dispatch(argc, argv, out, err, out_is_terminal);
  } catch (...) {
    return ReportException("teleop", err);
  }
}

}  // namespace teleop::app
