#include "app/cli/sweep_command.h"

#include <filesystem>
#include <optional>

#include "app/cli/path_option_check.h"
#include "app/model/source_tree.h"
#include "app/report/atomic_file.h"
#include "app/report/gnuplot.h"
#include "app/run/interrupt.h"
#include "app/scenario/scenario_loader.h"
#include "app/study/local_launcher.h"
#include "app/study/slurm_launcher.h"
#include "app/study/study_expansion.h"
#include "app/study/study_loader.h"
#include "app/study/study_plots.h"
#include "app/study/study_report.h"
#include "app/study/study_results.h"
#include "app/teleop_error.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

KeepOutputs ParseKeep(const std::string& text) {
  if (text == "logs") return KeepOutputs::kLogs;
  if (text == "all") return KeepOutputs::kAll;
  return KeepOutputs::kSummaries;  // CLI11 has checked it is one of the three
}

Study LoadSweepStudy(const SweepOptions& options) {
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
  Study study = is_study ? LoadStudy(options.files.front()) : SuiteStudy(options.files);
  for (const std::string& grid : options.grid) AddGridOption(grid, &study);
  if (!options.seeds.empty()) SetSeedsOption(options.seeds, &study);
  for (const std::string& set : options.set) AddSetOption(set, &study);
  // the command line's batch settings over the study's slurm: block
  const SlurmSpec& flags = options.slurm;
  SlurmSpec& spec = study.slurm;
  if (!flags.partition.empty()) spec.partition = flags.partition;
  if (!flags.time.empty()) spec.time = flags.time;
  if (!flags.mem.empty()) spec.mem = flags.mem;
  if (flags.cpus_per_task > 0) spec.cpus_per_task = flags.cpus_per_task;
  if (flags.max_parallel > 0) spec.max_parallel = flags.max_parallel;
  if (flags.runs_per_task > 0) spec.runs_per_task = flags.runs_per_task;
  spec.extra_sbatch.insert(spec.extra_sbatch.end(), flags.extra_sbatch.begin(),
                           flags.extra_sbatch.end());
  return study;
}

/// The study's arguments as a Slurm task and the collect job re-read them: absolute files, then
/// the options.
std::vector<std::string> StudyArgs(const SweepOptions& options) {
  std::vector<std::string> args;
  for (const std::string& f : options.files) args.push_back(fs::absolute(f).lexically_normal());
  for (const std::string& g : options.grid) args.insert(args.end(), {"--grid", g});
  if (!options.seeds.empty()) args.insert(args.end(), {"--seeds", options.seeds});
  for (const std::string& s : options.set) args.insert(args.end(), {"--set", s});
  // the tasks (their runs' reports) and the collect job (the study's) alike
  if (options.no_report) args.push_back("--no-report");
  return args;
}

std::string ThisProgram() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (error) throw DeviceIoError("--launcher slurm: cannot find this program (/proc/self/exe)");
  return self.string();
}

/// Every run's expected scenario.resolved.yaml (what makes a run folder complete).
std::vector<std::string> ResolvedYamls(const Study& study, const StudyScenarios& scenarios,
                                       const std::vector<StudyRun>& runs) {
  std::vector<std::string> texts;
  texts.reserve(runs.size());
  for (const StudyRun& run : runs) {
    texts.push_back(ResolvedYaml(StudyRunScenario(scenarios, study, run)));
  }
  return texts;
}

/// results.csv, results.json, the plots and the report of `table`; prints the headline; returns
/// the exit code.
int WriteStudyResults(const Study& study, const ResultsTable& table, const std::string& root,
                      const SweepOptions& options, std::ostream& out) {
  const bool quiet = options.quiet;
  WriteResults(table, root);
  // the plots: a second Ctrl-C abandons them, the results stay
  if (!study.plots.empty()) {
    try {
      WriteStudyPlots(table, study.plots, root + "/plots", [] { return *InterruptCount() > 1; });
    } catch (const PlotsCancelled&) {
      // nothing half-drawn is left
    }
  }
  // the report, of the plots just drawn and the runs' own reports (a second Ctrl-C drops it)
  if (!options.no_report && *InterruptCount() <= 1) {
    WriteStudyReport(study, table, root);
  } else {
    std::error_code error;
    fs::remove(root + "/report.html", error);
  }
  std::size_t ok = 0, failed = 0, errors = 0;
  for (const RunRecord& r : table.runs) {
    ok += r.status == RunStatus::kOk;
    failed += r.status == RunStatus::kFailed;
    errors += r.status == RunStatus::kError;
  }
  if (!quiet) {
    out << study.name << ": " << table.runs.size() << (table.runs.size() == 1 ? " run" : " runs")
        << ": " << ok << " ok, " << failed << " failed, " << errors
        << (errors == 1 ? " error" : " errors") << " -> " << root << "/results.csv\n";
  }
  return ResultsExitCode(table);
}

}  // namespace

CLI::App* AddSweepCommand(CLI::App* root, SweepOptions* options) {
  CLI::App* sweep = root->add_subcommand(
      "sweep",
      "Run a study (or a suite of scenarios): every run's scenario is checked first, then the "
      "runs go in parallel worker processes (or to Slurm) into renders/<study>/ (results.csv, "
      "results.json, runs/<id>/, plots/); the exit code is the worst run's");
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
  sweep->add_option("--jobs", options->jobs, "runs at a time (default: this machine's CPUs)")
      ->check(CLI::Range(1, 4096));
  sweep->add_option("--out", options->out_dir, "results folder (default renders/<study>)")
      ->check(NotEmptyPath);
  sweep
      ->add_option("--keep", options->keep,
                   "what each run keeps in runs/<id>/: summaries (default: summary.json and "
                   "scenario.resolved.yaml), logs (and log.csv), all (and its plots and video)")
      ->check(CLI::IsMember({"summaries", "logs", "all"}));
  sweep
      ->add_option_function<std::string>(
          "--launcher",
          [options](const std::string& name) {
            options->launcher = name == "slurm" ? LauncherKind::kSlurm : LauncherKind::kLocal;
          },
          "local (default: worker processes on this machine) or slurm (a job array and a "
          "collect job)")
      ->check(CLI::IsMember({"local", "slurm"}));
  sweep->add_flag("--dry-run", options->dry_run,
                  "check and print the runs, run nothing (slurm: write the batch scripts and "
                  "print the sbatch lines)");
  sweep->add_flag("--resume", options->resume,
                  "skip the runs whose outputs are complete (same resolved scenario, a result)");
  sweep->add_option("--shard", options->shard,
                    "I/N: only the I-th of N blocks of runs, recorded in runs/ (no results.csv; "
                    "what a Slurm task runs)");
  sweep->add_flag("--collect", options->collect,
                  "run nothing: merge the runs' records into results.csv/json and the plots "
                  "(what the Slurm collect job runs)");
  sweep->add_flag("--quiet", options->quiet, "no progress line");
  sweep->add_flag("--no-report", options->no_report,
                  "no report.html (neither the study's nor its runs')");
  SlurmSpec& slurm = options->slurm;
  slurm.runs_per_task = 0;  // 0: not given
  sweep->add_option("--partition", slurm.partition, "slurm: partition (over the study's)")
      ->check([](const std::string& p) { return SlurmPartitionError(p); });
  sweep->add_option("--time", slurm.time, "slurm: time limit per task, e.g. 30 or 1:00:00")
      ->check([](const std::string& t) { return SlurmTimeError(t); });
  sweep->add_option("--mem", slurm.mem, "slurm: memory per task, e.g. 2G")
      ->check([](const std::string& m) { return SlurmMemError(m); });
  sweep
      ->add_option("--cpus-per-task", slurm.cpus_per_task,
                   "slurm: CPUs per task (its runs at a time)")
      ->check(CLI::Range(1, 4096));
  sweep->add_option("--max-parallel", slurm.max_parallel, "slurm: tasks running at once (%P)")
      ->check(CLI::Range(1, 1000000));
  sweep->add_option("--runs-per-task", slurm.runs_per_task, "slurm: runs per array task")
      ->check(CLI::Range(1, 1000000));
  sweep
      ->add_option("--sbatch", slurm.extra_sbatch,
                   "slurm: a further #SBATCH option, e.g. --sbatch=--qos=short (repeatable)")
      ->check([](const std::string& o) { return SbatchOptionError(o); })
      ->allow_extra_args(false);
  sweep->add_flag("--wait", options->wait,
                  "slurm: block until the collect job has ended, exit as a local study would");
  return sweep;
}

int RunSweep(const SweepOptions& options, bool terminal, std::ostream& out, std::ostream& err) {
  if (!options.shard.empty() && options.collect) {
    throw StudyError("--shard and --collect: a shard runs runs, --collect runs none; give one");
  }
  if (options.launcher == LauncherKind::kSlurm && (!options.shard.empty() || options.collect)) {
    throw StudyError("--launcher slurm submits the study; --shard and --collect are its tasks'");
  }
  const Shard shard = options.shard.empty() ? Shard{} : ParseShard(options.shard);
  const Study study = LoadSweepStudy(options);
  const std::vector<StudyRun> runs = ExpandStudy(study);
  const std::vector<CheckedRun> checked = CheckStudyRuns(study, runs);
  if (options.dry_run && options.launcher == LauncherKind::kLocal) {
    PrintRunTable(study, runs, checked, out);
    return kExitOk;
  }
  const std::string root =
      fs::absolute(options.out_dir.empty() ? SourceTreeRoot() + "/renders/" + study.name
                                           : options.out_dir)
          .lexically_normal()
          .string();
  const KeepOutputs keep = ParseKeep(options.keep);
  const StudyScenarios scenarios(study);

  if (options.launcher == LauncherKind::kSlurm) {
    SlurmSubmission submission;
    submission.study_name = study.name;
    submission.root = root;
    submission.teleop = ThisProgram();
    submission.study_args = StudyArgs(options);
    submission.task_args = {"--keep", options.keep};
    if (options.resume) submission.task_args.push_back("--resume");
    submission.run_count = runs.size();
    submission.spec = study.slurm;
    submission.max_array_size = options.dry_run ? 1001 : QueryMaxArraySize();
    CreateDirectories(root);
    WriteFileAtomically(root + "/study.resolved.yaml", StudyResolvedYaml(study, runs, checked));
    if (!options.dry_run && !options.resume) {
      // the tasks must not find an earlier study's records and take them for theirs
      for (const StudyRun& run : runs) ForgetRunOutcome(RunDir(root, run.id));
    }
    const int code = SubmitToSlurm(PlanSlurm(submission), options.dry_run, options.wait, out);
    if (options.wait && code != kExitInterrupted) {
      std::error_code error;
      if (!fs::exists(root + "/results.csv", error)) {
        err << "teleop sweep: the collect job wrote no " << root << "/results.csv (see " << root
            << "/slurm/logs/)\n";
        return kExitDeviceError;
      }
      out << study.name << ": results in " << root << "/results.csv\n";
    }
    return code;
  }

  if (options.collect) {
    return WriteStudyResults(study, CollectResults(study, scenarios, runs, checked, root), root,
                             options, out);
  }

  // the local launcher: the shard's runs (all, without --shard)
  const auto [begin, end] = ShardRange(runs.size(), shard);
  const std::vector<StudyRun> mine(runs.begin() + begin, runs.begin() + end);
  const std::vector<CheckedRun> mine_checked(checked.begin() + begin, checked.begin() + end);
  CreateDirectories(root);
  WriteFileAtomically(root + "/study.resolved.yaml", StudyResolvedYaml(study, runs, checked));
  LocalLaunchOptions launch;
  launch.root = root;
  launch.jobs = options.jobs > 0 ? options.jobs : DefaultJobs();
  launch.resume = options.resume;
  if (options.resume) launch.resolved_yaml = ResolvedYamls(study, scenarios, mine);
  launch.label = study.name;
  launch.progress = options.quiet ? nullptr : &out;
  launch.terminal = terminal;
  launch.interrupts = InterruptCount();
  // each run's row is collected as it ends, while the others run, not all after the last one
  std::vector<std::optional<RunRecord>> rows(mine.size());
  if (options.shard.empty()) {
    launch.on_recorded = [&](std::size_t i) {
      rows[i] = CollectRun(study, scenarios, mine[i], mine_checked[i], root, false);
    };
  }
  const LocalLaunchReport report =
      LaunchLocally(mine, TeleopStudyRun(study, scenarios, keep, InterruptCount(), !options.no_report), launch);
  if (!options.quiet && report.skipped > 0) {
    out << study.name << ": " << report.skipped << " complete runs kept (--resume)\n";
  }
  if (!options.shard.empty()) {
    return report.interrupted ? kExitInterrupted : kExitOk;
  }
  // the rows of the runs kept by --resume (verified), and after a Ctrl-C only the recorded runs
  std::vector<RunRecord> records;
  for (std::size_t i = 0; i < mine.size(); ++i) {
    if (rows[i]) {
      records.push_back(std::move(*rows[i]));
    } else if (report.recorded[i] || !report.interrupted) {
      records.push_back(CollectRun(study, scenarios, mine[i], mine_checked[i], root));
    }
  }
  const std::size_t recorded = records.size();
  const int code = WriteStudyResults(study, AssembleResults(study, std::move(records), root), root,
                                     options, out);
  if (!report.interrupted) return code;
  err << "teleop sweep: interrupted; " << recorded << " of " << runs.size()
      << " runs recorded; `teleop sweep ... --resume` runs the rest\n";
  return kExitInterrupted;
}

}  // namespace teleop::app
