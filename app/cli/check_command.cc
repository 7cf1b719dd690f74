#include "app/cli/check_command.h"

#include <filesystem>

#include "app/report/atomic_file.h"
#include "app/report/junit_writer.h"
#include "app/study/check.h"
#include "app/study/results_table.h"
#include "app/teleop_error.h"

namespace teleop::app {

CLI::App* AddCheckCommand(CLI::App* root, CheckCommandOptions* options) {
  CLI::App* check = root->add_subcommand(
      "check", "compare a study's results.csv or a run's summary.json with a baseline");
  check->add_option("results", options->results_path, "results.csv of a study or summary.json")
      ->required();
  check->add_option("--baseline", options->baseline_path, "the baseline YAML file")->required();
  check
      ->add_option("--rtol", options->rtol,
                   "relative tolerance of every figure without its own entry in the baseline's "
                   "tolerances (default: tolerances.default, else 1e-9)")
      ->check(CLI::NonNegativeNumber);
  check
      ->add_option("--atol", options->atol,
                   "absolute tolerance, likewise (default: tolerances.default, else 1e-12)")
      ->check(CLI::NonNegativeNumber);
  CLI::Option* junit =
      check->add_option("--junit", options->junit_path, "also write JUnit XML to this file");
  check
      ->add_flag("--update-baseline", options->update_baseline,
                 "write the baseline from the results (keeping its tolerances) and exit 0")
      ->excludes(junit);
  check->footer(
      "A figure is unchanged if |now - baseline| <= atol + rtol*|baseline| (or both are null).\n"
      "Timing figures (wall_s, real_time_factor, render.fps, timing.*, pacer.*, telemetry.*)\n"
      "are never compared. Exit 0: no change and every run ok; 1: a change, a failed expectation or a run\n"
      "in error; 2: bad input; 3: an output could not be written.");
  return check;
}

int RunCheck(const CheckCommandOptions& options, std::ostream& out, std::ostream& /*err*/) {
  const ResultsTable results = ReadResults(options.results_path);
  if (options.update_baseline) {
    std::string tolerances;
    std::error_code error;
    if (std::filesystem::exists(options.baseline_path, error)) {
      tolerances = ReadBaseline(options.baseline_path).tolerances_text;
    }
    WriteFileAtomically(options.baseline_path, BaselineYaml(results, tolerances));
    int failed = 0;
    for (const RunRecord& run : results.runs) failed += run.status != RunStatus::kOk ? 1 : 0;
    out << "teleop check: wrote " << options.baseline_path << " (" << results.runs.size()
        << (results.runs.size() == 1 ? " run" : " runs") << " from " << options.results_path
        << (failed > 0 ? "; " + std::to_string(failed) + " of them not ok" : std::string())
        << ")\n";
    return kExitOk;
  }
  const Baseline baseline = ReadBaseline(options.baseline_path);
  const CheckReport report = Compare(results, baseline, {options.rtol, options.atol});
  if (!options.junit_path.empty()) {
    WriteJUnitXml(options.junit_path, "teleop check", {CheckJUnitSuite(report, UtcTimestamp())});
  }
  out << CheckReportText(report);
  return report.Regressed() ? kExitExpectationFailed : kExitOk;
}

}  // namespace teleop::app
