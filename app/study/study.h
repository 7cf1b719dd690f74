#pragma once
/// A study: one or more scenarios and how to vary them, as plain config structs. Loaded from a
/// study file or built from the command line by study_loader.h; expanded into runs by
/// study_expansion.h. Every value is an override text "dotted.key=value", exactly what
/// `teleop run SCENARIO --set dotted.key=value` takes, so a run of a study is a `teleop run`.
///
/// Each value carries where it came from (`prefix`, as KeyOrigin::prefix: "study.yaml:7:22: ",
/// "--grid ", "--set "), so an error found when the run's scenario is loaded names the study's
/// line or the command-line option, not the scenario file.

#include <string>
#include <vector>

#include "app/scenario/scenario.h"

namespace teleop::app {

/// One value of a varied key: its YAML text as written ("0.010", "[0.3, 0, 0.2]") and its source.
struct StudyValue {
  std::string text;
  std::string prefix;  ///< "study.yaml:7:22: " or "--grid "
};

/// grid: one key and the values it takes (in order; never empty).
struct GridAxis {
  std::string key;
  std::vector<StudyValue> values;
};

/// One entry of list: a set of key → value applied together (keys in the order written).
struct ListEntry {
  std::vector<std::pair<std::string, StudyValue>> values;
};

/// random: how one key is drawn.
enum class RandomKind { kUniform, kLogUniform, kChoice };

struct RandomAxis {
  std::string key;
  RandomKind kind{RandomKind::kUniform};
  double lo{0.0}, hi{1.0};          ///< uniform, log_uniform: [lo, hi) (log_uniform: 0 < lo)
  std::vector<StudyValue> choices;  ///< choice: the values, never empty
  std::string prefix;               ///< where the key was written
};

/// random: n samples of every axis from one seeded generator (study_expansion.h says how).
struct RandomSpec {
  int n{0};  ///< 0: no random block
  unsigned long long seed{0};
  std::vector<RandomAxis> axes;
};

/// plot: one entry, drawn into the results' plots/ by WriteStudyPlots (app/study/study_plots.h,
/// which says how each kind is drawn):
/// - a line plot: `figure` against the varied key `x`, a line per combination of the other
///   varied keys' values;
/// - a figure against a figure: `x` one of the study's figures, a line per value of the varied
///   key `by` (default: the last varied key), the points in run order;
/// - a heatmap: `y` set, `figure` over the varied keys x × y, a panel per combination of the other
///   varied keys' values.
/// The loader checks the entry's shape; ExpandStudy that x, y and by vary (or x is a figure).
struct StudyPlot {
  std::string figure;  ///< a figure of the study (figures)
  std::string x;       ///< a varied key (or "seed", "scenario"), or a figure of the study
  std::string y;       ///< a varied key for a heatmap; "" for a line plot
  std::string by;      ///< with x a figure: the varied key with a line per value ("" = the last)
  std::string prefix;  ///< where the entry was written
};

/// slurm: the batch settings of the Slurm launcher (app/study/slurm_launcher.h); the command
/// line's --partition, --time, ... override them. Empty strings and zeros mean "not set: Slurm's
/// default".
struct SlurmSpec {
  std::string partition;
  std::string time;  ///< sbatch --time: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS
  int cpus_per_task{0};
  std::string mem;       ///< sbatch --mem: a whole number with an optional K, M, G or T suffix
  int max_parallel{0};   ///< the array's %P (0: no cap)
  int runs_per_task{1};  ///< runs per array task
  std::vector<std::string> extra_sbatch;  ///< further #SBATCH arguments, e.g. "--qos=short"
};

struct Study {
  std::string name;         ///< the output folder's name: renders/<name>/
  std::string source_path;  ///< the study file ("" for a study built from the command line)
  /// The scenario files, absolute and normalised, in order (at least one).
  std::vector<std::string> scenarios;
  std::vector<std::string> scenario_prefixes;  ///< where each was named, for messages
  /// --set: applied to every run, first; `text` is the whole assignment "key=value"
  std::vector<StudyValue> set;
  std::vector<GridAxis> grid;  ///< in order: the last axis varies fastest
  std::vector<ListEntry> list;
  RandomSpec random;
  std::vector<unsigned> seeds;  ///< empty: each run keeps its scenario's seed
  std::string seeds_prefix;
  /// The results' columns: every figure of FigureCatalog() (app/run/figure_catalog.h) unless the
  /// study names some, in the catalog's order or the study's.
  std::vector<std::string> figures;
  /// figures: not given: the results also hold every further figure of each run's summary (a
  /// variant's)
  bool all_figures{true};
  std::vector<Expectation> expect;  ///< judged on every run, besides the scenario's own
  /// false: the scenarios' own expect: is dropped (a study that moves a scenario far from what
  /// its expectations were written for judges only its own)
  bool scenario_expect{true};
  std::vector<StudyPlot> plots;
  SlurmSpec slurm;
};

}  // namespace teleop::app
