#include "app/cli/run_command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "app/cli/cli.h"
#include "app/cli/path_option_check.h"
#include "app/cli/report_exception.h"
#include "app/run/interrupt.h"
#include "app/run/scenario_inputs_check.h"
#include "app/run/scenario_runner.h"
#include "app/scenario/scenario_loader.h"

namespace teleop::app {
namespace {

constexpr const char* kDefaultTelemetryUrl = "udp://127.0.0.1:9870";

void AddScenarioOptions(CLI::App* command, RunCommandOptions* options) {
  command->add_option("scenario", options->scenario_paths, "scenario YAML files, one or more")
      ->required();
  // one value per --set, so `--set a=1 b.yaml` leaves b.yaml a scenario
  command
      ->add_option("--set", options->set,
                   "override a scenario value in every scenario, e.g. "
                   "--set haptics.stiffness_n_per_m=400 (repeatable)")
      ->allow_extra_args(false);
}

std::vector<std::string> Overrides(const RunCommandOptions& options) {
  std::vector<std::string> overrides = options.set;
  if (!options.backend.empty()) overrides.push_back("robot.backend=" + options.backend);
  if (options.until_stopped) overrides.push_back("duration_s=.inf");
  return overrides;
}

// --speed: a positive number of simulated seconds per wall second, or "max"
std::string ParseSpeed(const std::string& text, double* speed) {
  if (text == "max") {
    *speed = std::numeric_limits<double>::infinity();
    return "";
  }
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value) ||
      value <= 0.0 || value > 1000.0) {
    return "expected a number in (0, 1000] (simulated seconds per wall second, e.g. 0.25, 0.5, "
           "1, 2) or max, got '" +
           text + "'";
  }
  *speed = value;
  return "";
}

std::string Format(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

// --view-size: WIDTHxHEIGHT in screen pixels
std::string ParseSize(const std::string& text, int* width, int* height) {
  int w = 0, h = 0;
  char end = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &end) != 2 || w < 64 || h < 64 || w > 7680 ||
      h > 4320) {
    return "expected WIDTHxHEIGHT in pixels, each from 64 to 7680x4320 (e.g. 1280x720), got '" +
           text + "'";
  }
  *width = w;
  *height = h;
  return "";
}

}  // namespace

CLI::App* AddRunCommand(CLI::App* root, RunCommandOptions* options) {
  CLI::App* run = root->add_subcommand(
      "run",
      "Run scenarios headless, one after the other, each into renders/<name>/ (log.csv, "
      "run.mcap, summary.json, scenario.resolved.yaml, plots, report.html); the exit code is the "
      "worst run's");
  AddScenarioOptions(run, options);
  run->add_option("--out", options->out_dir,
                  "output directory (default renders/<name>); with several scenarios each goes "
                  "to DIR/<name>/")
      ->check(NotEmptyPath);
  run->add_option("--backend", options->backend,
                  "sim or hardware (overrides robot.backend); hardware runs on the wall clock "
                  "and cannot --render")
      ->check(CLI::IsMember({"sim", "hardware"}));
  run->add_flag("--quiet", options->quiet, "no progress line");
  run->add_flag("--render", options->render, "also write video.mp4 (off-screen, H.264)");
  run->add_flag("--no-plots", options->no_plots, "skip plots/*.png");
  run->add_flag("--no-report", options->no_report, "skip report.html");
  run->add_flag("--no-mcap", options->no_mcap, "skip run.mcap (the log as ROS 2 topics)");
  run->add_option_function<std::string>(
         "--mcap-compression",
         [options](const std::string& name) {
           for (const McapCompression c :
                {McapCompression::kZstd, McapCompression::kLz4, McapCompression::kNone}) {
             const std::string text = c == McapCompression::kNone ? "none" : McapCompressionName(c);
             if (name == text) options->mcap_compression = c;
           }
         },
         "run.mcap's chunk compression: zstd (default), lz4 or none")
      ->check(CLI::IsMember({"zstd", "lz4", "none"}));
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
                  "also write the stylus samples as a trace CSV (t, x, y, z, clutch, button2); "
                  "one scenario only")
      ->check(NotEmptyPath);
  run->add_flag("--view", options->view,
                "a live window on the simulated run (needs a display); the loop runs on the wall "
                "clock at --speed");
  run->add_option_function<std::string>(
         "--speed",
         [options](const std::string& text) {
           if (const std::string error = ParseSpeed(text, &options->speed); !error.empty()) {
             throw CLI::ValidationError("--speed", error);
           }
         },
         "pace a simulated run on the wall clock: 0.25, 0.5, 1, 2 (simulated s per wall s) or "
         "max (default: unpaced; 1 with --view)")
      ->type_name("X");
  run->add_option_function<std::string>(
         "--view-size",
         [options](const std::string& text) {
           if (const std::string error = ParseSize(text, &options->view_width,
                                                   &options->view_height);
               !error.empty()) {
             throw CLI::ValidationError("--view-size", error);
           }
         },
         "the window's size in screen pixels (default 960x540)")
      ->type_name("WxH");
  run->add_option("--view-fps", options->view_fps,
                  "the window's frame-rate cap where the display does not pace it (default 60)")
      ->check(CLI::Range(1.0, 1000.0));
  run->add_flag("--until-stopped", options->until_stopped,
                "run until Ctrl-C or the viewer's window closes (as duration_s: .inf)");
  return run;
}

CLI::App* AddValidateCommand(CLI::App* root, RunCommandOptions* options) {
  CLI::App* validate = root->add_subcommand(
      "validate", "Load and check scenarios as run would, run nothing; reports each file");
  AddScenarioOptions(validate, options);
  return validate;
}

namespace {

/// One file's check: everything `run` would load and check before it starts, nothing written.
/// Throws what loading throws.
void ValidateFile(const std::string& path, const std::vector<std::string>& overrides,
                  std::ostream& out) {
  const Scenario scenario = LoadScenario(path, overrides);
  CheckScenarioInputs(scenario);  // the MJCF, the URDF, the trace, each variant: what run reads
  out << path << ": ok (" << scenario.name << ", "
      << (std::isfinite(scenario.duration_s) ? Format(scenario.duration_s) + " s"
                                             : std::string("until stopped"))
      << ")\n";
}

/// Runs one loaded scenario into `out_dir` ("" for renders/<name>); returns its ExitCode.
int RunOne(const Scenario& scenario, const std::string& out_dir, const RunCommandOptions& options,
           bool terminal, std::ostream& out) {
  RunOptions run;
  run.out_dir = out_dir;
  run.progress = terminal && !options.quiet ? &out : nullptr;
  run.trace_path = options.record_trace;
  run.render = options.render;
  run.plots = !options.no_plots;
  run.report = !options.no_report;
  run.mcap = !options.no_mcap;
  run.mcap_compression = options.mcap_compression;
  run.telemetry_url = options.telemetry;
  if (options.telemetry_given && run.telemetry_url.empty())
    run.telemetry_url = kDefaultTelemetryUrl;
  run.telemetry_every = options.telemetry_every;
  run.interrupts = InterruptCount();
  run.view = options.view;
  run.view_width = options.view_width;
  run.view_height = options.view_height;
  run.view_max_fps = options.view_fps;
  run.speed = options.speed;
  const RunResult result = RunScenario(scenario, run);
  PrintRunResult(scenario, result, out);
  if (result.interrupted) return kExitInterrupted;
  return result.all_expectations_met ? kExitOk : kExitExpectationFailed;
}

}  // namespace

int RunValidate(const RunCommandOptions& options, std::ostream& out, std::ostream& err) {
  int worst = kExitOk;
  for (const std::string& path : options.scenario_paths) {
    try {
      ValidateFile(path, Overrides(options), out);
    } catch (...) {
      worst = std::max<int>(worst, ReportException("teleop validate", err));
    }
  }
  return worst;
}

int RunRun(const RunCommandOptions& options, bool terminal, std::ostream& out, std::ostream& err) {
  constexpr const char* kCommand = "teleop run";
  const std::vector<std::string>& paths = options.scenario_paths;
  // every file is loaded and checked before the first run starts
  std::vector<Scenario> scenarios;
  int worst = kExitOk;
  for (const std::string& path : paths) {
    try {
      scenarios.push_back(LoadScenario(path, Overrides(options)));
      CheckScenarioInputs(scenarios.back(), options.render);
    } catch (...) {
      worst = std::max<int>(worst, ReportException(kCommand, err));
    }
  }
  if (worst != kExitOk) return worst;
  if (paths.size() > 1 && !options.record_trace.empty()) {
    err << kCommand << ": --record-trace: records one scenario, " << paths.size()
        << " were given\n";
    return kExitBadInput;
  }
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (scenarios[i].name != scenarios[j].name) continue;
      err << kCommand << ": " << paths[j] << " and " << paths[i] << " are both named '"
          << scenarios[i].name << "'; their outputs would go to one folder\n";
      return kExitBadInput;
    }
  }
  for (const Scenario& scenario : scenarios) {
    const std::string out_dir = paths.size() > 1 && !options.out_dir.empty()
                                    ? options.out_dir + "/" + scenario.name
                                    : options.out_dir;
    int code;
    try {
      code = RunOne(scenario, out_dir, options, terminal, out);
    } catch (...) {
      code = ReportException(kCommand, err);
    }
    worst = std::max(worst, code);
    if (code == kExitInterrupted) break;
  }
  return worst;
}

}  // namespace teleop::app
