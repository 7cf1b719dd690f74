#pragma once
/// The local launcher: a study's runs on this machine, `jobs` at a time, each in its own worker
/// process (worker_pool.h), recorded in the results folder (study_results.h).
///
/// A run is exactly `teleop run SCENARIO --set ...` of its overrides (the study's expect added to
/// the scenario's), into runs/<id>/, keeping what --keep says. Whatever a run does — meet its
/// expectations, fail one, throw, crash, be killed — its launcher writes its result.json and goes
/// on with the others: a worker process that dies takes nothing with it.
///
/// Ctrl-C (SIGINT or SIGTERM) starts no further run; the runs in flight stop at their next tick
/// (they see the signal themselves when it came from the terminal, and the launcher passes it on
/// when it came to the launcher alone), are recorded as errors "interrupted", and the results so
/// far are written. --resume skips the runs that are complete (study_results.h), so a re-run after
/// an interruption or a crash does only what is left.

#include <atomic>
#include <csignal>
#include <cstddef>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "app/study/study.h"
#include "app/study/study_expansion.h"
#include "app/study/study_results.h"

namespace teleop::app {

/// --shard I/N: the I-th of N contiguous, near-equal blocks of the runs (0 ≤ I < N).
struct Shard {
  std::size_t index{0};
  std::size_t count{1};
};

/// Parses "I/N" (decimal, 0 ≤ I < N). Throws StudyError naming --shard and what was expected.
Shard ParseShard(const std::string& text);
/// The runs of `shard` among `run_count`: [begin, end) = [⌊I·R/N⌋, ⌊(I+1)·R/N⌋).
std::pair<std::size_t, std::size_t> ShardRange(std::size_t run_count, Shard shard);

/// The number of runs at a time when --jobs is not given: SLURM_CPUS_PER_TASK inside a Slurm task
/// that sets it, else the CPUs this process may run on (sched_getaffinity), at least 1.
int DefaultJobs();

/// What one run does in its worker: runs it into `run_dir` and returns its exit code as
/// `teleop run` would (0 ok, 1 an expectation failed, 2 or 3 an error, 130 interrupted), with
/// *message saying why when not 0.
using StudyRunFunction =
    std::function<int(const StudyRun& run, const std::string& run_dir, std::string* message)>;

/// The real run: StudyRunScenario, then RunScenario into `run_dir` with `keep`'s outputs (and its
/// report.html unless `report` is false).
StudyRunFunction TeleopStudyRun(const Study& study, const StudyScenarios& scenarios,
                                KeepOutputs keep, const std::atomic<int>* interrupts,
                                bool report = true);

struct LocalLaunchOptions {
  std::string root;  ///< the results folder
  int jobs{1};       ///< runs at a time, ≥ 1
  /// --resume: skip the complete runs; `resolved_yaml` (aligned with the runs) says what each
  /// run's scenario.resolved.yaml must be for it to count as complete.
  bool resume{false};
  std::vector<std::string> resolved_yaml;
  std::string label;                ///< the study's name, on the progress line
  std::ostream* progress{nullptr};  ///< where the progress line goes, or null (--quiet)
  bool terminal{false};             ///< progress is a terminal: one line redrawn in place
  const std::atomic<int>* interrupts{nullptr};
  /// Called in the launcher with the run's index once its result.json is written, while the
  /// other runs go on (e.g. to collect its row then rather than after the last run).
  std::function<void(std::size_t)> on_recorded;
};

struct LocalLaunchReport {
  std::size_t ran{0};      ///< runs started (and recorded)
  std::size_t skipped{0};  ///< complete runs left as they were (--resume)
  std::size_t failed{0};   ///< of those ran: failed an expectation
  std::size_t errors{0};   ///< of those ran: threw, crashed or were interrupted
  bool interrupted{false};
  /// Which of the runs have a result now (ran or skipped), aligned with the runs.
  std::vector<bool> recorded;
};

/// Runs `runs` (a study's, or a shard of them) with `run_function` in worker processes and
/// writes each one's result.json under options.root. Throws OutputError if a result cannot be
/// written (the runs in flight are waited for first).
LocalLaunchReport LaunchLocally(const std::vector<StudyRun>& runs,
                                const StudyRunFunction& run_function,
                                const LocalLaunchOptions& options);

}  // namespace teleop::app
