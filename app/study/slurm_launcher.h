#pragma once
/// The Slurm launcher: a study submitted to a Slurm cluster as one job array and one collect job
/// (SchedMD, sbatch(1) and "Job Array Support", Slurm 22.05).
///
/// The array has K tasks; task i runs `teleop sweep <the study> --shard i/K` into the shared
/// results folder (the local launcher on the task's CPUs: --jobs is the task's --cpus-per-task,
/// 1 by default). A task records every run of its shard — a run that fails or crashes is a row of
/// the results, not a failed task — and exits 0; only a task that could not record its runs
/// fails. The collect job, submitted with --dependency=afterany on the array (afterok would
/// leave it pending forever once any task failed), runs `teleop sweep <the study> --collect`:
/// it merges the runs' records into results.csv and results.json, draws the plots, reports every
/// run that left no result as an error, and exits as a local study would. Nothing asks Slurm's
/// accounting (sacct): completion is what the tasks wrote (study_results.h).
///
/// Tasks: one per run, or `runs_per_task` runs each (K = ⌈R / runs_per_task⌉). Slurm refuses an
/// array index at or above MaxArraySize (default 1001, `scontrol show config`), so when K would
/// exceed it the runs per task grow to ⌈R / MaxArraySize⌉ (then K ≤ MaxArraySize), and the
/// launcher says so. max_parallel P caps the tasks running at once (`--array=0-(K−1)%P`).
///
/// The two batch scripts are written to <root>/slurm/array.sbatch and collect.sbatch (task output
/// to <root>/slurm/logs/); `--dry-run` writes them and prints the sbatch lines without
/// submitting. Without `sbatch` on PATH the launcher fails with DeviceIoError (exit 3).

#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

#include "app/study/study.h"

namespace teleop::app {

/// "" if `text` is a Slurm time limit (sbatch --time: MM, MM:SS, HH:MM:SS, D-HH, D-HH:MM or
/// D-HH:MM:SS), else what was expected.
std::string SlurmTimeError(const std::string& text);
/// "" if `text` is an sbatch --mem size (a whole number, optional K, M, G or T), else what was
/// expected.
std::string SlurmMemError(const std::string& text);

/// "" if `text` is a partition name (sbatch --partition: no spaces), else what was expected.
std::string SlurmPartitionError(const std::string& text);
/// "" if `text` is one sbatch option on one line ("--qos=short"), else what was expected.
std::string SbatchOptionError(const std::string& text);

/// What a submission needs besides the study.
struct SlurmSubmission {
  std::string study_name;
  std::string root;    ///< the results folder, absolute (shared by the cluster's nodes)
  std::string teleop;  ///< this program, absolute
  /// The study as `teleop sweep` takes it: files (absolute) and --grid/--seeds/--set options
  std::vector<std::string> study_args;
  /// Options every task passes on: --keep ..., --resume
  std::vector<std::string> task_args;
  std::size_t run_count{0};
  SlurmSpec spec;
  std::size_t max_array_size{1001};
};

struct SlurmPlan {
  std::size_t tasks{0};
  std::size_t runs_per_task{1};
  bool widened{false};  ///< runs_per_task was raised to fit MaxArraySize
  std::string array_script;
  std::string collect_script;
  std::string array_path;    ///< <root>/slurm/array.sbatch
  std::string collect_path;  ///< <root>/slurm/collect.sbatch
};

/// The plan and both scripts' text (pure).
SlurmPlan PlanSlurm(const SlurmSubmission& submission);

/// `text` quoted for bash: 'text' with ' as '\''; bare when only [A-Za-z0-9_./=:,@%+-].
std::string ShellQuote(const std::string& text);

/// MaxArraySize from `scontrol show config`, or 1001 (Slurm's default) if scontrol cannot say.
std::size_t QueryMaxArraySize();

/// Writes the scripts, then (unless `dry_run`) submits the array and the collect job and prints
/// their ids. With `wait`, blocks until the collect job has ended (sbatch --wait) and returns its
/// exit code — the study's, as the local launcher gives it. Otherwise returns kExitOk once both
/// are queued. Throws DeviceIoError if sbatch is missing or refuses a job (its message quoted),
/// OutputError if a script cannot be written.
int SubmitToSlurm(const SlurmPlan& plan, bool dry_run, bool wait, std::ostream& out);

}  // namespace teleop::app
