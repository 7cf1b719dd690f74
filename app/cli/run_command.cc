#include "app/cli/run_command.h"

#include <cstdio>

#include "app/cli/cli.h"
#include "app/model/urdf_chain_loader.h"
#include "app/render/osmesa_context.h"
#include "app/report/atomic_file.h"
#include "app/run/interrupt.h"
#include "app/run/scenario_runner.h"
#include "app/scenario/scenario_loader.h"
#include "app/sim/mujoco_handles.h"
#include "app/sources/recorded_trace.h"

namespace teleop::app {
namespace {

constexpr const char* kDefaultTelemetryUrl = "udp://127.0.0.1:9870";

void AddScenarioOptions(CLI::App* command, RunCommandOptions* options) {
  command->add_option("scenario", options->scenario_path, "scenario YAML file")->required();
  command->add_option("--set", options->set,
                      "override a scenario value, e.g. --set haptics.stiffness_n_per_m=400 "
                      "(repeatable)");
}

std::vector<std::string> Overrides(const RunCommandOptions& options) {
  std::vector<std::string> overrides = options.set;
  if (!options.backend.empty()) overrides.push_back("robot.backend=" + options.backend);
  return overrides;
}

std::string Format(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

}  // namespace

CLI::App* AddRunCommand(CLI::App* root, RunCommandOptions* options) {
  CLI::App* run = root->add_subcommand(
      "run",
      "Run a scenario headless; writes log.csv, summary.json and scenario.resolved.yaml "
      "to renders/<name>/");
  AddScenarioOptions(run, options);
  run->add_option("--out", options->out_dir, "output directory (default renders/<name>)");
  run->add_option("--backend", options->backend,
                  "sim or hardware (overrides robot.backend); hardware runs on the wall clock "
                  "and cannot --render")
      ->check(CLI::IsMember({"sim", "hardware"}));
  run->add_flag("--quiet", options->quiet, "no progress line");
  run->add_flag("--render", options->render, "also write video.mp4 (off-screen, H.264)");
  run->add_flag("--no-plots", options->no_plots, "skip plots/*.png");
  run->callback([options, run] { options->telemetry_given = run->count("--telemetry") > 0; });
  run->add_option("--telemetry", options->telemetry,
                  "stream the log columns live as JSON datagrams in PlotJuggler's UDP server "
                  "format; without a value to udp://127.0.0.1:9870")
      ->expected(0, 1)
      ->default_str(kDefaultTelemetryUrl);
  run->add_option("--telemetry-every", options->telemetry_every,
                  "one datagram every N ticks (default 10: 100 Hz at 1 kHz)")
      ->check(CLI::Range(1, 1000000));
  run->add_option("--record-trace", options->record_trace,
                  "also write the stylus samples as a trace CSV (t, x, y, z, clutch, button2)");
  return run;
}

CLI::App* AddValidateCommand(CLI::App* root, RunCommandOptions* options) {
  CLI::App* validate = root->add_subcommand("validate", "Load and check a scenario, run nothing");
  AddScenarioOptions(validate, options);
  return validate;
}

int RunValidate(const RunCommandOptions& options, std::ostream& out, std::ostream& err) {
  try {
    const Scenario scenario = LoadScenario(options.scenario_path, Overrides(options));
    out << options.scenario_path << ": ok (" << scenario.name << ", " << Format(scenario.duration_s)
        << " s)\n";
    return kExitOk;
  } catch (const ScenarioError& e) {
    err << "teleop validate: " << e.what() << "\n";
  }
  return kExitBadInput;
}

int RunRun(const RunCommandOptions& options, bool terminal, std::ostream& out, std::ostream& err) {
  try {
    const Scenario scenario = LoadScenario(options.scenario_path, Overrides(options));
    RunOptions run;
    run.out_dir = options.out_dir;
    run.progress = terminal && !options.quiet ? &out : nullptr;
    run.trace_path = options.record_trace;
    run.render = options.render;
    run.plots = !options.no_plots;
    run.telemetry_url = options.telemetry;
    if (options.telemetry_given && run.telemetry_url.empty())
      run.telemetry_url = kDefaultTelemetryUrl;
    run.telemetry_every = options.telemetry_every;
    run.interrupts = InterruptCount();
    const RunResult result = RunScenario(scenario, run);
    PrintRunResult(scenario, result, out);
    if (result.interrupted) return kExitInterrupted;
    return result.all_expectations_met ? kExitOk : kExitExpectationFailed;
  } catch (const ScenarioError& e) {
    err << "teleop run: " << e.what() << "\n";
  } catch (const TraceError& e) {
    err << "teleop run: " << e.what() << "\n";
  } catch (const ModelError& e) {
    err << "teleop run: " << e.what() << "\n";
  } catch (const MujocoLoadError& e) {
    err << "teleop run: " << e.what() << "\n";
  } catch (const DeviceError& e) {
    err << "teleop run: " << e.what() << "\n";
    return kExitDeviceError;
  } catch (const OutputError& e) {
    err << "teleop run: " << e.what() << "\n";
    return kExitDeviceError;
  } catch (const RenderError& e) {
    err << "teleop run: " << e.what() << "\n";
    return kExitDeviceError;
  }
  return kExitBadInput;
}

}  // namespace teleop::app
