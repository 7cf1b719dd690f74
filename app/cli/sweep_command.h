#pragma once
/// `teleop sweep STUDY.yaml | SCENARIO.yaml... [options]`: a study's runs, loaded, expanded and
/// checked in full before the first starts (bad input: exit 2, nothing written), then run by the
/// local launcher (app/study/local_launcher.h) or submitted to Slurm
/// (app/study/slurm_launcher.h), into the results folder (app/study/study_results.h).
///
/// Exit codes: as a suite of `teleop run`s — 0 every run ok, 1 a run failed an expectation, 3 a
/// run threw or crashed, 130 interrupted; 2 bad input (before anything runs). With --shard (a
/// Slurm task) 0 once every run of the shard is recorded, whatever the runs did.

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

#include "app/study/study.h"

namespace teleop::app {

enum class LauncherKind { kLocal, kSlurm };

struct SweepOptions {
  std::vector<std::string> files;  ///< one study file, or scenario files (a suite)
  std::vector<std::string> grid;   ///< --grid KEY=V1,V2,... | KEY=range(start, stop, step)
  std::string seeds;               ///< --seeds N | A,B,... ("" keeps the study's)
  std::vector<std::string> set;    ///< --set KEY=VALUE, every run
  int jobs{0};                     ///< --jobs; 0: DefaultJobs()
  std::string out_dir;             ///< --out; "" : renders/<study>
  std::string keep{"summaries"};   ///< --keep summaries | logs | all
  LauncherKind launcher{LauncherKind::kLocal};
  bool dry_run{false};
  bool resume{false};
  std::string shard;  ///< --shard I/N ("" : every run)
  bool collect{false};
  bool quiet{false};
  bool no_report{false};  ///< --no-report: no report.html, the study's or its runs'
  // Slurm: each overrides the study's slurm: block
  SlurmSpec slurm;
  bool wait{false};
};

CLI::App* AddSweepCommand(CLI::App* root, SweepOptions* options);

/// Runs the sweep; `terminal`: `out` is a terminal (the progress line is redrawn in place).
int RunSweep(const SweepOptions& options, bool terminal, std::ostream& out, std::ostream& err);

}  // namespace teleop::app
