#pragma once
/// `teleop sweep STUDY.yaml | SCENARIO.yaml... --dry-run`: a study's runs, loaded, expanded and
/// checked in full, printed as a table; nothing runs and nothing is written. Running the runs (the
/// local and Slurm launchers) is not built yet, so --dry-run is required.

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace teleop::app {

struct SweepOptions {
  std::vector<std::string> files;  ///< one study file, or scenario files (a suite)
  std::vector<std::string> grid;   ///< --grid KEY=V1,V2,... | KEY=range(start, stop, step)
  std::string seeds;               ///< --seeds N | A,B,... ("" keeps the study's)
  std::vector<std::string> set;    ///< --set KEY=VALUE, every run
  bool dry_run{false};
};

CLI::App* AddSweepCommand(CLI::App* root, SweepOptions* options);

/// Loads the study (or the suite) with the options on top, expands it
/// (app/study/study_expansion.h), checks every run's scenario in full and prints the run table on
/// `out`. Throws what loading and checking throw (bad input: exit 2). Returns kExitOk.
int RunSweep(const SweepOptions& options, std::ostream& out, std::ostream& err);

}  // namespace teleop::app
