#pragma once
/// A study's results folder, as every launcher writes it and the collect step reads it back:
///
///   <root>/study.resolved.yaml           every run's id, scenario file, seed and overrides
///   <root>/results.csv, results.json     a row per run (results_table.h specifies results.csv)
///   <root>/plots/*.png                   the study's plot: entries (study_plots.h)
///   <root>/report.html                   the study's page (study_report.h), unless --no-report
///   <root>/runs/<id>/summary.json        the run's summary, as `teleop run` writes it
///   <root>/runs/<id>/scenario.resolved.yaml
///   <root>/runs/<id>/result.json         how the run ended, written by the launcher after it
///   <root>/runs/<id>/log.csv             with --keep logs or all; plots/ and video.mp4 with all
///   <root>/runs/<id>/report.html         the run's page (app/report/html_report.h)
///
/// result.json is the record that a run finished: {"id": "0003", "status": "ok" | "failed" |
/// "error", "message": "...", "exit_code": 0, "wall_s": 0.31}. It is written (atomically) by the
/// process that launched the run, after the run's process has ended, so it exists even for a run
/// that crashed. A run is *complete* when its result.json says ok or failed, its summary.json
/// exists, and its scenario.resolved.yaml is byte-identical to the one this study's run would
/// resolve: a folder left by a different study, or by this study before an edit, is not complete.
/// Completion is what the files say, never a scheduler's accounting, so a Slurm collect job and
/// `--resume` decide it the same way.

#include <optional>
#include <string>
#include <vector>

#include "app/study/results_table.h"
#include "app/study/study.h"
#include "app/study/study_expansion.h"

namespace teleop::app {

/// How much of each run the study keeps (--keep).
enum class KeepOutputs {
  kSummaries,  ///< summary.json, scenario.resolved.yaml (and result.json): a 10,000-run study
               ///< stays small
  kLogs,       ///< and log.csv
  kAll,        ///< and the run's plots and, if its scenario renders, its video
};

/// How a run ended, as result.json records it.
struct RunOutcome {
  std::string id;
  RunStatus status{RunStatus::kError};
  std::string message;  ///< empty for ok
  int exit_code{0};     ///< the run's exit code as `teleop run` would give it (3 for a crash)
  double wall_s{0.0};   ///< wall time of the run's process
};

/// <root>/runs/<id>
std::string RunDir(const std::string& root, const std::string& id);

/// result.json of `outcome` (pretty-printed, ends with a newline).
std::string RunOutcomeJson(const RunOutcome& outcome);
/// Writes <run_dir>/result.json atomically. Throws OutputError.
void WriteRunOutcome(const std::string& run_dir, const RunOutcome& outcome);
/// Reads <run_dir>/result.json; nullopt if it is missing or not a result.json of this format.
std::optional<RunOutcome> ReadRunOutcome(const std::string& run_dir);
/// Removes <run_dir>/result.json if present, so the run no longer counts as finished.
void ForgetRunOutcome(const std::string& run_dir);

/// True if the run in `run_dir` is complete (above) for `resolved_yaml`, its expected
/// scenario.resolved.yaml.
bool RunIsComplete(const std::string& run_dir, const std::string& resolved_yaml);

/// The scenario a study's run runs: the run's scenario with the study's expect appended to its
/// own (so summary.json judges both), or replacing it with `scenario_expect: false`.
Scenario StudyRunScenario(const StudyScenarios& scenarios, const Study& study, const StudyRun& run);

/// The table of `runs` (a subset of the study's, in order) from their folders under `root`: each
/// run's result.json and, if ok or failed, its summary.json's figures. A run with no result.json,
/// or whose folder is not complete (a stale or foreign folder), is an error "left no result";
/// a summary that cannot be read is an error saying why. `checked` is aligned with `runs`.
/// Columns: the study's varied keys (VariedKeys without "seed" and "scenario", which have
/// columns of their own); the study's figures without "wall_s", then — with the default figures
/// — every further figure a summary has (a variant's), in first-seen order.
ResultsTable CollectResults(const Study& study, const StudyScenarios& scenarios,
                            const std::vector<StudyRun>& runs,
                            const std::vector<CheckedRun>& checked, const std::string& root);

/// CollectResults in two steps, so a launcher can collect each run as it ends, while the others
/// still run. CollectRun: one run's row (figures in its summary's order); with `verify` false the
/// folder is taken as this study's without comparing its scenario.resolved.yaml (the caller has
/// just run it there). AssembleResults: the table of the rows, in order, with its columns.
RunRecord CollectRun(const Study& study, const StudyScenarios& scenarios, const StudyRun& run,
                     const CheckedRun& checked, const std::string& root, bool verify = true);
ResultsTable AssembleResults(const Study& study, std::vector<RunRecord> records,
                             const std::string& root);

/// results.json: {"study": name, "runs": [{"id", "scenario", "seed", "varied": {key: value},
/// "status", "message", "figures": {name: number | null}, "wall_s"}...]}, ends with a newline.
std::string ResultsJsonText(const ResultsTable& table);

/// Writes results.csv and results.json into `root`, atomically. Throws OutputError.
void WriteResults(const ResultsTable& table, const std::string& root);

/// The exit code a study's results give, as a suite of `teleop run`s would: 0 if every run is ok,
/// 1 if any failed an expectation, 3 if any is in error (it threw, crashed or left no result:
/// bad input is refused before the first run starts, so what remains is a device or I/O fault).
int ResultsExitCode(const ResultsTable& table);

}  // namespace teleop::app
