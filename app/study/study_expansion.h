#pragma once
/// A study's runs: the expansion of a Study into `teleop run`s, their full check before anything
/// runs, and the texts that describe them (the run table, study.resolved.yaml).
///
/// Expansion. The runs are the product scenarios × grid × list × random × seeds, each factor
/// optional (absent: one element that sets nothing). The order is that of nested loops with the
/// scenario outermost and the seed innermost: within the grid the last key varies fastest (as
/// Hydra's multirun), then the list's entries in order, then the random samples, then the seeds.
/// The random samples are drawn once, so every grid cell and list entry gets the same n points.
///
/// Random draws. One std::mt19937_64 seeded with random.seed gives, for sample 0..n-1 and in each
/// sample for the keys in the order written, one 64-bit word w each; u = (w >> 11) · 2⁻⁵³ is
/// uniform on [0, 1) with 53 bits. uniform: [a, b] gives a + (b − a)·u; log_uniform: [a, b] gives
/// exp(ln a + (ln b − ln a)·u); choice: [v0, ..., vk−1] gives v_min(⌊k·u⌋, k−1). The engine's
/// output is fixed by the C++ standard ([rand.eng.mers]; its 10000th output for the default seed
/// is 9981545732273789042), and the transforms are these formulas, not std::*_distribution (whose
/// algorithms the standard leaves to the implementation), so a study draws the same values with
/// every compiler. Values print in the shortest text that reads back exactly (ShortestDouble).
///
/// A run is exactly `teleop run SCENARIO --set o1 --set o2 ...` for its overrides: the study's
/// --set first, then the grid's, list's and random values, then seed=N. A key may be set by one
/// source only (the grid, the list, random, seeds or --set); StudyRuns refuses a key set twice.

#include <cstddef>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "app/scenario/scenario.h"
#include "app/scenario/scenario_loader.h"
#include "app/study/study.h"

namespace teleop::app {

/// One run of a study.
struct StudyRun {
  std::size_t index{0};     ///< 0, 1, ... in expansion order
  std::string id;           ///< the index zero-padded to at least 4 digits: "0000"
  std::size_t scenario{0};  ///< index into Study::scenarios
  /// Every override, in the order `teleop run` is given them, each with its source.
  std::vector<SourcedOverride> overrides;
  /// The varied keys of this run and their values (grid, list, random, seed), in override order.
  std::vector<std::pair<std::string, std::string>> varied;
};

/// The assignments of `run` ("key=value"), as `teleop run --set` takes them.
std::vector<std::string> Assignments(const StudyRun& run);

/// Expands `study` into its runs (pure: reads no file). Throws StudyError, naming the source of the
/// second: a key set by two sources, or twice in a product; and a plot whose x is neither a varied
/// key (VariedKeys) nor one of the study's figures, whose y or by does not vary, a heatmap against
/// a figure, or a `by` with x a varied key.
std::vector<StudyRun> ExpandStudy(const Study& study);

/// The keys that take two or more values over the runs: the varied scenario keys in override
/// order, then "seed" (with two or more seeds) and "scenario" (two or more scenario files).
std::vector<std::string> VariedKeys(const Study& study);

/// The scenario files of a study, each read once: builds any run's Scenario from the text in
/// memory. Load(run) equals LoadScenario(path, Assignments(run)) (the same ResolvedYaml), but
/// errors name the study's line or option where a value came from.
class StudyScenarios {
 public:
  /// Reads every file of study.scenarios. Throws ScenarioError if one cannot be read.
  explicit StudyScenarios(const Study& study);
  Scenario Load(const StudyRun& run) const;
  const std::string& Path(const StudyRun& run) const { return paths_.at(run.scenario); }

 private:
  std::vector<std::string> paths_;
  std::vector<std::string> texts_;
};

/// What the check learnt of a run: its scenario's name and seed.
struct CheckedRun {
  std::string scenario_name;
  unsigned seed{0};
};

/// Loads every run's scenario and checks it in full (LoadScenario's checks and
/// CheckScenarioInputs, with the files each read once for all runs), before anything runs.
/// Throws the first run's error, with " (run <id>)" after it; a run on the real arm
/// (robot.backend hardware) or a live stylus (master.source touch or udp) is refused. With
/// `render`, as --render.
std::vector<CheckedRun> CheckStudyRuns(const Study& study, const std::vector<StudyRun>& runs,
                                       bool render = false);

/// The run table `teleop sweep --dry-run` prints: a header line (the study, the number of runs,
/// the --set applied to every run), then "id  scenario  seed  overrides" with one row per run,
/// the overrides column the run's varied values besides its seed.
void PrintRunTable(const Study& study, const std::vector<StudyRun>& runs,
                   const std::vector<CheckedRun>& checked, std::ostream& out);

/// study.resolved.yaml: the study's name and source, and for every run its id, scenario file
/// (absolute), seed and every override in order, so each run is re-made by
/// `teleop run <scenario> --set <override>...`. Ends with a newline.
std::string StudyResolvedYaml(const Study& study, const std::vector<StudyRun>& runs,
                              const std::vector<CheckedRun>& checked);

}  // namespace teleop::app
