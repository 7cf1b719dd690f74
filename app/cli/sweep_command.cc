#include "app/cli/sweep_command.h"

#include "app/study/study_expansion.h"
#include "app/study/study_loader.h"
#include "app/teleop_error.h"

namespace teleop::app {

CLI::App* AddSweepCommand(CLI::App* root, SweepOptions* options) {
  CLI::App* sweep = root->add_subcommand(
      "sweep",
      "Expand a study (or a suite of scenarios) into runs, check every run's scenario in full and "
      "print the run table (id, scenario, seed, overrides). Only --dry-run is built yet: running "
      "the runs (local or Slurm) is not");
  sweep
      ->add_option("files", options->files,
                   "a study file (YAML with scenarios:), or scenario files (a suite)")
      ->required();
  sweep
      ->add_option("--grid", options->grid,
                   "vary KEY over V1,V2,... or range(start, stop, step) (stop excluded), after "
                   "the study's grid (repeatable: the product)")
      ->allow_extra_args(false);
  sweep->add_option("--seeds", options->seeds,
                    "N (seeds 0..N-1) or A,B,...: each run once per seed (replaces the study's)");
  sweep
      ->add_option("--set", options->set,
                   "override a scenario value in every run, e.g. "
                   "--set haptics.stiffness_n_per_m=400 (repeatable)")
      ->allow_extra_args(false);
  sweep
      ->add_flag("--dry-run", options->dry_run,
                 "required (the launchers are not built yet): load, expand and check, print the "
                 "runs, run and write nothing")
      ->required();
  return sweep;
}

int RunSweep(const SweepOptions& options, std::ostream& out, std::ostream& /*err*/) {
  Study study;
  const bool is_study = IsStudyFile(options.files.front());
  if (is_study && options.files.size() > 1) {
    throw StudyError(options.files.front() +
                     ": a study file names its scenarios; give it alone, not with other files");
  }
  for (std::size_t i = 1; i < options.files.size(); ++i) {
    if (IsStudyFile(options.files[i])) {
      throw StudyError(options.files[i] + ": a study file must be given alone, not in a suite");
    }
  }
  study = is_study ? LoadStudy(options.files.front()) : SuiteStudy(options.files);
  for (const std::string& grid : options.grid) AddGridOption(grid, &study);
  if (!options.seeds.empty()) SetSeedsOption(options.seeds, &study);
  for (const std::string& set : options.set) AddSetOption(set, &study);
  const std::vector<StudyRun> runs = ExpandStudy(study);
  const std::vector<CheckedRun> checked = CheckStudyRuns(study, runs);
  PrintRunTable(study, runs, checked, out);
  return kExitOk;
}

}  // namespace teleop::app
