#pragma once
/// Baselines: every figure of a set of runs, recorded once, and the comparison of new results
/// with it (`teleop check`).
///
/// ## The baseline file (YAML)
///
///     # optional: per-figure tolerances (kept as written by --update-baseline)
///     tolerances:
///       default: {rtol: 1.0e-9, atol: 1.0e-12}   # every figure without an entry of its own
///       seiko.max_residual_n_m: {atol: 1.0e-7}   # a missing rtol/atol is the default's
///       tracking.*: {rtol: 1.0e-6}               # "prefix.*": every figure below prefix
///     runs:
///       box_press:                               # a run id (a summary's scenario name)
///         ticks: 8500
///         contact.first_contact_s: 2.621
///         filter.lag_s: null                     # not measured
///
/// `runs` is required (a map of run ids, each a map of dotted figure names to a number or null);
/// `tolerances` is optional; no other top-level key is allowed. Timing figures (IsTimingFigure:
/// wall_s, real_time_factor, render.fps, timing.*, pacer.*, telemetry.*) are never written nor
/// compared.
///
/// ## The comparison (the rule of pytest-regressions / numpy.isclose)
///
/// A figure is unchanged if both are null, or both are numbers and
///     |now − baseline| ≤ atol + rtol·|baseline|.
/// Its tolerance is the longest matching entry of `tolerances` (an exact name before any "x.*"),
/// each of rtol and atol falling back to --rtol/--atol, then to tolerances.default, then to
/// kDefaultRtol/kDefaultAtol. Everything else is a change: a number outside that band, null in one
/// and a number in the other, a figure only in the baseline or only in the results, and a whole
/// run only in one of them (appeared, disappeared).
///
/// The defaults are tight on purpose: the simulation is deterministic (the same binary gives the
/// same bits), so any difference beyond rounding is a change of behaviour. rtol 1e-9 still admits
/// what a different compiler or CPU may legitimately change (FMA contraction, vector width,
/// amplified by thousands of ticks of a damped simulation): a -march=native build moved the
/// shipped scenarios' figures by at most 6.3e-13 relative (README.md, "Baselines").

#include <optional>
#include <string>
#include <vector>

#include "app/report/junit_writer.h"
#include "app/study/results_table.h"
#include "app/teleop_error.h"

namespace teleop::app {

inline constexpr double kDefaultRtol = 1e-9;
inline constexpr double kDefaultAtol = 1e-12;

/// A baseline file that cannot be read or is malformed: "FILE:LINE: key: what was expected".
class BaselineError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

struct Tolerance {
  double rtol{kDefaultRtol};
  double atol{kDefaultAtol};
  /// atol + rtol·|baseline|: the largest |now − baseline| that is no change.
  double Allowed(double baseline) const;
};

struct ToleranceRule {
  std::string pattern;  ///< "name" or "prefix.*"
  std::optional<double> rtol;
  std::optional<double> atol;
  bool Matches(const std::string& figure) const;
};

struct BaselineRun {
  std::string id;
  std::vector<NamedFigure> figures;
  int line{0};
};

struct Baseline {
  std::string path;
  std::optional<ToleranceRule> default_rule;  ///< tolerances.default
  std::vector<ToleranceRule> rules;           ///< the other entries, in file order
  /// The `tolerances:` block as written (its lines, comments inside kept), or "" if none.
  std::string tolerances_text;
  std::vector<BaselineRun> runs;

  const BaselineRun* Find(const std::string& id) const;
};

/// Reads and checks a baseline file. Throws BaselineError.
Baseline ReadBaseline(const std::string& path);

/// The baseline text for `results`: `tolerances_text` (verbatim; "" writes none) and every run's
/// figures but the timing ones, values in shortest round-trip form.
std::string BaselineYaml(const ResultsTable& results, const std::string& tolerances_text);

/// Tolerances from the command line (--rtol, --atol).
struct ToleranceOverride {
  std::optional<double> rtol;
  std::optional<double> atol;
};

/// The tolerance of `figure` (the precedence above).
Tolerance ToleranceFor(const Baseline& baseline, const ToleranceOverride& override_,
                       const std::string& figure);

enum class ChangeKind {
  kOutsideTolerance,   ///< both numbers, too far apart
  kNullChanged,        ///< null in one, a number in the other
  kFigureAppeared,     ///< only in the results
  kFigureDisappeared,  ///< only in the baseline
  kRunAppeared,        ///< the run is only in the results
  kRunDisappeared,     ///< the run is only in the baseline
};

struct FigureChange {
  ChangeKind kind;
  std::string figure;  ///< empty for a whole run
  std::optional<double> baseline;
  std::optional<double> now;
  Tolerance tolerance;
  /// One line: "feedback.max_force_n: 3.3 -> 3.4 (difference 0.1, tolerance 3.3e-09)".
  std::string Describe() const;
};

struct RunComparison {
  std::string id;
  const RunRecord* run{nullptr};  ///< in the results; null if the run disappeared
  std::vector<FigureChange> changes;
  int compared{0};  ///< figures compared (timing figures excluded)
  /// A change, or a run that failed an expectation or ended in error.
  bool Broken() const;
};

struct CheckReport {
  const ResultsTable* results{nullptr};
  std::string baseline_path;
  std::vector<RunComparison> runs;  ///< the results' runs in order, then those that disappeared
  int figures_compared{0};
  int changes{0};
  int failed_runs{0};  ///< status failed
  int error_runs{0};   ///< status error
  /// Exit 1: any change, any failed expectation, any run in error.
  bool Regressed() const { return changes > 0 || failed_runs > 0 || error_runs > 0; }
};

/// Compares every run of `results` with `baseline`. The report points into `results`.
CheckReport Compare(const ResultsTable& results, const Baseline& baseline,
                    const ToleranceOverride& override_);
/// The report would point into a temporary.
CheckReport Compare(ResultsTable&& results, const Baseline& baseline,
                    const ToleranceOverride& override_) = delete;

/// What `teleop check` prints: a table of the changes (run, figure, baseline, now, difference,
/// tolerance; columns aligned), the runs that failed or ended in error, and a last line with the
/// counts.
std::string CheckReportText(const CheckReport& report);

/// The JUnit test suite of `report`: named after the results (the study), a test case per run
/// (classname the suite name) with a failure per broken expectation and per change, an error for
/// a run in error.
JUnitTestSuite CheckJUnitSuite(const CheckReport& report, const std::string& timestamp);

}  // namespace teleop::app
