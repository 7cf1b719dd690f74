#pragma once
/// Reading a study: a study file, or scenario files and command-line options (a suite).
///
/// A study file is YAML read like a scenario (app/scenario/yaml_fields.h): unknown keys and keys
/// set twice are rejected, every error is "file:line:column: key: what was expected". Its keys:
///
///   name: coupling              # renders/<name>/; default: the file's stem
///   scenarios: [box_press.yaml] # one path or a list, relative to the study file
///   set:                        # key → value, every run (as --set)
///     duration_s: 4
///   grid:                       # key → values (a list, or "range(start, stop, step)")
///     haptics.stiffness_n_per_m: [200, 400, 800]
///     faults.latency_s: range(0, 0.15, 0.05)
///   list:                       # explicit override sets, applied together
///     - {ik.solver: rrmc}
///     - {ik.solver: seiko, ik.position_only: true}
///   random:                     # n samples from a seeded generator (study_expansion.h)
///     n: 20
///     seed: 1
///     filter.beta: {uniform: [0, 0.02]}
///     filter.min_cutoff_hz: {log_uniform: [0.1, 10]}
///     haptics.reference: {choice: [raw, expected]}
///   seeds: 3                    # seeds 0, 1, 2 (or a list: [4, 8]); sets the scenario's seed
///   figures: [feedback.max_force_n]   # the results' columns (default: every figure)
///   expect: {feedback.max_force_n: {max: 3.3}}  # judged on every run, as in a scenario
///   scenario_expect: false      # drop the scenarios' own expect: (default true: judged too)
///   plot:                       # drawn as app/study/study_plots.h says:
///     - {figure: feedback.max_force_n, x: faults.latency_s}   # a line per other key's values
///     - {figure: filter.filtered_jitter_m, x: filter.lag_s, by: filter.beta}  # figure vs figure
///     - {figure: feedback.max_force_n, x: faults.latency_s, y: haptics.stiffness_n_per_m}
///   slurm: {partition: short, time: "00:10:00", cpus_per_task: 1, mem: 2G, max_parallel: 50,
///           runs_per_task: 10, extra_sbatch: ["--qos=short"]}
///
/// A file is a study file if its top level has `scenarios:` (no scenario has that key).
/// What keys and values are valid for the scenarios is checked when the runs are loaded
/// (study_expansion.h): these functions check the study's own shape.

#include <string>
#include <vector>

#include "app/study/study.h"
#include "app/teleop_error.h"

namespace teleop::app {

/// Bad study input (exit 2). what() is the complete message.
class StudyError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

/// True if `path` is a YAML map with a top-level `scenarios` key. Throws ScenarioError if the file
/// cannot be read or is not valid YAML.
bool IsStudyFile(const std::string& path);

/// Loads a study file. Throws StudyError (or ScenarioError for YAML the parser rejects).
Study LoadStudy(const std::string& path);

/// A suite: the scenario files as they are, named after the only one's stem or "suite".
/// Throws StudyError if a file does not exist.
Study SuiteStudy(const std::vector<std::string>& scenario_paths);

/// --grid KEY=V1,V2,... or KEY=range(start, stop, step): adds an axis after the study's own.
/// Values are split at commas outside brackets and quotes ("[0.3, 0, 0.2]" stays one value).
void AddGridOption(const std::string& option, Study* study);
/// --seeds N (seeds 0..N-1) or --seeds A,B,...: replaces the study's seeds.
void SetSeedsOption(const std::string& option, Study* study);
/// --set KEY=VALUE: applied to every run, before the varied values.
void AddSetOption(const std::string& option, Study* study);

/// The most values one range(...) may make.
constexpr std::size_t kMaxRangeValues = 10000;

/// The values of "range(start, stop, step)" (also "range(stop)", "range(start, stop)"), Hydra's
/// multirun range: stop is excluded, the step may be negative, floats are allowed. Value i is
/// start + i·step (not a running sum), rounded to the number of decimals written in start and
/// step, so range(0, 0.3, 0.1) is 0, 0.1, 0.2 (never 0.30000000000000004). Integers when all three
/// are. Throws StudyError starting with `prefix` for bad syntax, a zero step, an empty range or one
/// of more than kMaxRangeValues values (counted before any is made).
std::vector<std::string> RangeValues(const std::string& text, const std::string& prefix);

/// The shortest text that reads back as exactly `x` ("%.{1..17}g"), e.g. 0.1 → "0.1".
std::string ShortestDouble(double x);

}  // namespace teleop::app
