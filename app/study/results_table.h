#pragma once
/// The results of one or more runs, as `teleop check` reads them: a study's results.csv or one
/// run's summary.json. Both become a ResultsTable: a row per run with its id, status and figures
/// (dotted names, each a number or null = not measured).
///
/// ## results.csv (written by the study launcher, read by `teleop check`)
///
/// RFC 4180 CSV, UTF-8, one header line then one line per run, in the study's run order:
///
///     id,scenario,seed,<varied key>...,status,message,<figure>...,wall_s
///
/// - `id`        the run's id, non-empty and unique in the file (the key of its baseline entry)
/// - `scenario`  the scenario's name (its `name:`)
/// - `seed`      the run's seed as a decimal integer (the scenario's, or the study's); may be empty
/// - varied keys every key the study varies, as its dotted scenario key ("coupling.stiffness"),
///               in the study's order; the cell is the value as the override wrote it
/// - `status`    `ok` (every expectation met), `failed` (an expectation failed: `message` says
///               which) or `error` (the run threw or crashed: `message` is its error)
/// - `message`   empty for ok; else one line (the launcher joins several with "; ")
/// - figures     every figure of the run's summary.json, flattened to dotted names exactly as
///               ReadSummaryJson does (so "variants.<name>.<figure>" for a variant's), in summary
///               order, but without the summary's `wall_s` (the last column has that name); a
///               cell is the number in shortest round-trip form, or empty for null (not measured,
///               or the run ended in error before it was measured)
/// - `wall_s`    the run's wall time in seconds as the launcher measured it, or empty
///
/// Columns are located by these names: the varied keys are the columns between `seed` and
/// `status`, the figures those between `message` and the final `wall_s`. Fields that hold a comma,
/// a double quote or a line break are quoted ("..." with "" for a quote); unquoted fields are used
/// as written. Lines end in LF (CRLF accepted). Column names are unique. Anything else is bad input
/// (ResultsError, "FILE:LINE: ..."): a missing or misplaced fixed column, a row with the wrong
/// number of fields, an unknown status, a figure that is neither empty nor a finite number.
///
/// ## summary.json (app/run/scenario_runner.h)
///
/// JSON (read with yaml-cpp: JSON is a subset of YAML 1.2). One run, its id the "scenario" name.
/// Its figures are every number or null below the top-level object except the run's metadata
/// (`scenario`, `version`, `commit`, `duration_s`, `interrupted`, `warnings`, `expectations`),
/// nested objects flattened into dotted names ({"feedback": {"max_force_n": 3.3}} →
/// "feedback.max_force_n"; a variant's → "variants.<name>.feedback.max_force_n"). Status: `error`
/// if "interrupted" is true, else `failed` if an expectation has "ok": false, else `ok`.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/teleop_error.h"

namespace teleop::app {

/// A results file that cannot be read, or is malformed: "FILE:LINE: what is wrong".
class ResultsError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

enum class RunStatus { kOk, kFailed, kError };

/// "ok", "failed", "error".
const char* RunStatusName(RunStatus status);

/// A figure: its dotted name and value (nullopt = null, not measured).
struct NamedFigure {
  std::string name;
  std::optional<double> value;
};

/// One expectation of a summary.json (a results.csv has them only as the run's message).
struct ExpectationOutcome {
  std::string name;
  std::optional<double> value;
  std::optional<double> min;
  std::optional<double> max;
  bool ok{true};
  std::string reason;  ///< "below min", "above max", "not measured"; empty when ok
};

struct RunRecord {
  std::string id;
  std::string scenario;
  std::string seed;                 ///< as written; empty if none
  std::vector<std::string> varied;  ///< aligned with ResultsTable::varied_keys
  RunStatus status{RunStatus::kOk};
  std::string message;
  std::vector<NamedFigure> figures;  ///< in file order
  std::optional<double> wall_s;
  std::vector<ExpectationOutcome> expectations;
  int line{0};  ///< where the run is in its file (1-based)

  /// The figure called `name`, or null if the run has none of that name.
  const NamedFigure* Find(const std::string& name) const;
};

struct ResultsTable {
  std::string path;  ///< the file read
  /// The study's name: a results.csv's folder name (renders/<study>/results.csv), a summary's
  /// scenario name.
  std::string name;
  std::vector<std::string> varied_keys;
  std::vector<std::string> figure_names;  ///< the figure columns (results.csv) or the run's
  std::vector<RunRecord> runs;
};

/// Reads a results.csv as specified above. Throws ResultsError.
ResultsTable ReadResultsCsv(const std::string& path);
/// Reads a summary.json as specified above. Throws ResultsError.
ResultsTable ReadSummaryJson(const std::string& path);
/// By extension: ".csv" → ReadResultsCsv, ".json" → ReadSummaryJson, anything else ResultsError.
ResultsTable ReadResults(const std::string& path);

/// The results.csv text of `table` (columns: table.varied_keys, table.figure_names; a run's figure
/// that is missing or null is an empty cell). ReadResultsCsv of it gives the table back.
std::string ResultsCsvText(const ResultsTable& table);

/// Figures that measure the machine rather than the simulation, never compared with a baseline:
/// `wall_s`, `real_time_factor`, `render.fps`, everything under `timing.` and `pacer.` (clocks),
/// everything under `telemetry.` (datagrams sent or dropped depend on the network), and the same
/// below a variant ("variants.<name>.wall_s", ...).
bool IsTimingFigure(const std::string& name);

}  // namespace teleop::app
