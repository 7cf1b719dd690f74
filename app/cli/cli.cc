#include "app/cli/cli.h"

#include <CLI/CLI.hpp>

#include "app/cli/filter_command.h"
#include "app/cli/fk_command.h"
#include "app/cli/run_command.h"
#include "app/cli/seiko_command.h"

namespace teleop::app {

int RunCli(int argc, const char* const* argv, std::ostream& out, std::ostream& err,
           bool out_is_terminal) {
  CLI::App app(
      "Bilateral haptic teleoperation testbed: a Geomagic Touch stylus drives a ViperX 300s arm.\n"
      "Exit codes: 0 ok, 1 an expectation failed, 2 bad input or usage, 3 device or I/O failure.",
      "teleop");
  app.require_subcommand(1);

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

  try {
    app.parse(argc, argv);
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
    err << "teleop: " << e.what() << "\nRun 'teleop --help' for usage.\n";
    return kExitBadInput;
  }

  if (*fk) return RunFk(fk_options, out, err);
  if (*filter) return RunFilter(filter_options, out, err);
  if (*run) return RunRun(run_options, out_is_terminal, out, err);
  if (*validate) return RunValidate(validate_options, out, err);
  if (*seiko) return RunSeiko(seiko_options, out, err);
  return kExitBadInput;  // unreachable: require_subcommand(1)
}

}  // namespace teleop::app
