// The local launcher with stand-in runs (a function per run, in a real worker process): every run
// is recorded however it ends, a crash takes nothing else with it, --resume redoes only what is
// not complete, the collect step reports what left no result. And the Slurm launcher's plan.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/model/source_tree.h"
#include "app/report/atomic_file.h"
#include "app/scenario/scenario_loader.h"
#include "app/study/local_launcher.h"
#include "app/study/slurm_launcher.h"
#include "app/study/study_loader.h"
#include "app/study/study_results.h"
#include "tests/support/crash_with_signal.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

using testing::ReadWholeFile;

/// A study of four box_press runs over the coupling stiffness, loaded and checked.
struct FourRuns {
  FourRuns()
      : study(MakeStudy()),
        runs(ExpandStudy(study)),
        checked(CheckStudyRuns(study, runs)),
        scenarios(study) {}
  static Study MakeStudy() {
    Study s = SuiteStudy({SourceTreeRoot() + "/scenarios/box_press.yaml"});
    AddGridOption("haptics.stiffness_n_per_m=100,200,300,400", &s);
    return s;
  }
  /// What a run that completes writes: its resolved scenario and a summary with one figure.
  void WriteComplete(const StudyRun& run, const std::string& dir, double force) const {
    CreateDirectories(dir);
    WriteFileAtomically(dir + "/scenario.resolved.yaml",
                        ResolvedYaml(StudyRunScenario(scenarios, study, run)));
    WriteFileAtomically(dir + "/summary.json",
                        "{\"scenario\": \"box_press\", \"feedback\": "
                        "{\"max_force_n\": " +
                            std::to_string(force) + "}}\n");
  }
  Study study;
  std::vector<StudyRun> runs;
  std::vector<CheckedRun> checked;
  StudyScenarios scenarios;
};

LocalLaunchOptions Options(const std::string& root, int jobs = 2) {
  LocalLaunchOptions options;
  options.root = root;
  options.jobs = jobs;
  return options;
}

TEST(StudyLauncher, EveryRunIsRecordedHoweverItEnds) {
  const FourRuns f;
  const std::string root = testing::TestTempDir() + "/study";
  fs::remove_all(root);
  const StudyRunFunction run = [&f](const StudyRun& r, const std::string& dir,
                                    std::string* message) -> int {
    switch (r.index) {
      case 0:
        f.WriteComplete(r, dir, 1.25);
        return 0;
      case 1:
        testing::CrashWithSigsegv();  // a crash in the middle of the study
        return 0;
      case 2:
        f.WriteComplete(r, dir, 3.5);
        *message = "feedback.max_force_n = 3.5 (above max 3.3)";
        return 1;
      default:
        *message = "teleop run: disk full\n";
        return 3;
    }
  };
  const LocalLaunchReport report = LaunchLocally(f.runs, run, Options(root));
  EXPECT_EQ(report.ran, 4u);
  EXPECT_EQ(report.failed, 1u);
  EXPECT_EQ(report.errors, 2u);
  EXPECT_FALSE(report.interrupted);
  EXPECT_EQ(report.recorded, std::vector<bool>(4, true));

  const std::optional<RunOutcome> crashed = ReadRunOutcome(RunDir(root, "0001"));
  ASSERT_TRUE(crashed.has_value());
  EXPECT_EQ(crashed->status, RunStatus::kError);
  EXPECT_EQ(crashed->exit_code, 3);
  EXPECT_EQ(crashed->message, "crashed: killed by signal 11 (Segmentation fault)");

  const ResultsTable table = CollectResults(f.study, f.scenarios, f.runs, f.checked, root);
  ASSERT_EQ(table.runs.size(), 4u);
  EXPECT_EQ(table.varied_keys, std::vector<std::string>{"haptics.stiffness_n_per_m"});
  EXPECT_EQ(table.runs[0].status, RunStatus::kOk);
  EXPECT_EQ(table.runs[0].varied, std::vector<std::string>{"100"});
  EXPECT_EQ(table.runs[0].seed, "7");
  ASSERT_NE(table.runs[0].Find("feedback.max_force_n"), nullptr);
  EXPECT_EQ(*table.runs[0].Find("feedback.max_force_n")->value, 1.25);
  EXPECT_EQ(table.runs[1].status, RunStatus::kError);
  EXPECT_EQ(table.runs[2].status, RunStatus::kFailed);
  EXPECT_EQ(table.runs[2].message, "feedback.max_force_n = 3.5 (above max 3.3)");
  EXPECT_EQ(*table.runs[2].Find("feedback.max_force_n")->value, 3.5);
  EXPECT_EQ(table.runs[3].status, RunStatus::kError);
  EXPECT_EQ(table.runs[3].message, "teleop run: disk full");  // one line
  EXPECT_EQ(ResultsExitCode(table), 3);

  // the written table reads back as results.csv
  WriteResults(table, root);
  const ResultsTable back = ReadResultsCsv(root + "/results.csv");
  ASSERT_EQ(back.runs.size(), 4u);
  EXPECT_EQ(back.runs[2].status, RunStatus::kFailed);
  EXPECT_NE(ReadWholeFile(root + "/results.json").find("\"status\": \"failed\""),
            std::string::npos);
}

TEST(StudyLauncher, ResumeRedoesOnlyWhatIsNotComplete) {
  const FourRuns f;
  const std::string root = testing::TestTempDir() + "/study";
  fs::remove_all(root);
  // every call leaves a mark, so the test sees which runs ran
  const auto run = [&f, &root](const StudyRun& r, const std::string& dir, std::string*) {
    std::ofstream(root + "/ran_" + r.id, std::ios::app) << "x";
    f.WriteComplete(r, dir, 1.0);
    return 0;
  };
  CreateDirectories(root);
  LaunchLocally(f.runs, run, Options(root));
  // run 1 crashed (no result), run 2 belongs to another study, run 3 ended in error
  ForgetRunOutcome(RunDir(root, "0001"));
  WriteFileAtomically(RunDir(root, "0002") + "/scenario.resolved.yaml", "name: other\n");
  WriteRunOutcome(RunDir(root, "0003"), {"0003", RunStatus::kError, "interrupted", 130, 0.1});

  LocalLaunchOptions options = Options(root);
  options.resume = true;
  for (const StudyRun& r : f.runs) {
    options.resolved_yaml.push_back(ResolvedYaml(StudyRunScenario(f.scenarios, f.study, r)));
  }
  const LocalLaunchReport report = LaunchLocally(f.runs, run, options);
  EXPECT_EQ(report.skipped, 1u);
  EXPECT_EQ(report.ran, 3u);
  EXPECT_EQ(ReadWholeFile(root + "/ran_0000"), "x");
  EXPECT_EQ(ReadWholeFile(root + "/ran_0001"), "xx");
  EXPECT_EQ(ReadWholeFile(root + "/ran_0002"), "xx");
  EXPECT_EQ(ReadWholeFile(root + "/ran_0003"), "xx");
  EXPECT_EQ(ResultsExitCode(CollectResults(f.study, f.scenarios, f.runs, f.checked, root)), 0);
}

TEST(StudyLauncher, CollectReportsEveryRunThatLeftNoResult) {
  const FourRuns f;
  const std::string root = testing::TestTempDir() + "/study";
  fs::remove_all(root);
  f.WriteComplete(f.runs[0], RunDir(root, "0000"), 2.0);
  WriteRunOutcome(RunDir(root, "0000"), {"0000", RunStatus::kOk, "", 0, 0.5});
  // a record of another study's run 1
  f.WriteComplete(f.runs[1], RunDir(root, "0001"), 2.0);
  WriteFileAtomically(RunDir(root, "0001") + "/scenario.resolved.yaml", "name: other\n");
  WriteRunOutcome(RunDir(root, "0001"), {"0001", RunStatus::kOk, "", 0, 0.5});
  const ResultsTable table = CollectResults(f.study, f.scenarios, f.runs, f.checked, root);
  ASSERT_EQ(table.runs.size(), 4u);
  EXPECT_EQ(table.runs[0].status, RunStatus::kOk);
  EXPECT_EQ(*table.runs[0].wall_s, 0.5);
  EXPECT_EQ(table.runs[1].status, RunStatus::kError);
  EXPECT_EQ(table.runs[1].message.rfind("left no result of this study", 0), 0u)
      << table.runs[1].message;
  EXPECT_TRUE(table.runs[1].figures.empty());
  EXPECT_EQ(table.runs[2].message, "left no result (the run did not finish)");
  EXPECT_EQ(ResultsExitCode(table), 3);
}

TEST(StudyLauncher, AnInterruptedLauncherStartsNothingMore) {
  const FourRuns f;
  const std::string root = testing::TestTempDir() + "/study";
  fs::remove_all(root);
  std::atomic<int> interrupts{1};
  LocalLaunchOptions options = Options(root);
  options.interrupts = &interrupts;
  const LocalLaunchReport report = LaunchLocally(
      f.runs, [](const StudyRun&, const std::string&, std::string*) { return 0; }, options);
  EXPECT_TRUE(report.interrupted);
  EXPECT_EQ(report.ran, 0u);
  EXPECT_EQ(report.recorded, std::vector<bool>(4, false));
}

TEST(StudyLauncher, ARunJudgesTheStudysExpectationsWithOrInsteadOfTheScenarios) {
  FourRuns f;
  f.study.expect = {{"contact.max_force_n", 0.0, 10.0}};
  const Scenario both = StudyRunScenario(f.scenarios, f.study, f.runs[0]);
  ASSERT_GT(both.expect.size(), 1u);
  EXPECT_EQ(both.expect.back().metric, "contact.max_force_n");
  f.study.scenario_expect = false;
  const Scenario only = StudyRunScenario(f.scenarios, f.study, f.runs[0]);
  ASSERT_EQ(only.expect.size(), 1u);
  EXPECT_EQ(only.expect[0].metric, "contact.max_force_n");
}

TEST(StudyLauncher, ShardsSplitTheRunsIntoContiguousBlocks) {
  EXPECT_EQ(ParseShard("1/3").index, 1u);
  EXPECT_EQ(ParseShard("1/3").count, 3u);
  for (const char* bad : {"3/3", "a/2", "1/0", "1", "-1/2", "1/2/3", "", "/2"}) {
    EXPECT_THROW(ParseShard(bad), StudyError) << bad;
  }
  EXPECT_EQ(ShardRange(10, {0, 3}), std::make_pair(std::size_t(0), std::size_t(3)));
  EXPECT_EQ(ShardRange(10, {1, 3}), std::make_pair(std::size_t(3), std::size_t(6)));
  EXPECT_EQ(ShardRange(10, {2, 3}), std::make_pair(std::size_t(6), std::size_t(10)));
  for (std::size_t runs : {1, 7, 100, 1001}) {
    for (std::size_t n : {1, 2, 3, 8, 1000}) {
      std::size_t next = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const auto [begin, end] = ShardRange(runs, {i, n});
        EXPECT_EQ(begin, next);
        EXPECT_LE(end - begin, (runs + n - 1) / n);
        next = end;
      }
      EXPECT_EQ(next, runs);
    }
  }
}

SlurmSubmission Submission(std::size_t runs) {
  SlurmSubmission s;
  s.study_name = "latency";
  s.root = "/shared/renders/latency";
  s.teleop = "/opt/teleop/bin/teleop";
  s.study_args = {"/shared/study.yaml", "--set", "duration_s=1"};
  s.task_args = {"--keep", "logs"};
  s.run_count = runs;
  return s;
}

TEST(SlurmLauncher, OneArrayTaskPerShardAndACollectJob) {
  SlurmSubmission s = Submission(10);
  s.spec.runs_per_task = 2;
  s.spec.max_parallel = 3;
  s.spec.partition = "debug";
  s.spec.time = "30";
  s.spec.cpus_per_task = 2;
  s.spec.extra_sbatch = {"--qos=short"};
  const SlurmPlan plan = PlanSlurm(s);
  EXPECT_EQ(plan.tasks, 5u);
  EXPECT_FALSE(plan.widened);
  EXPECT_EQ(plan.array_path, "/shared/renders/latency/slurm/array.sbatch");
  const std::string& a = plan.array_script;
  EXPECT_EQ(a.rfind("#!/bin/bash\n#SBATCH --job-name=teleop-latency\n#SBATCH --array=0-4%3\n", 0),
            0u)
      << a;
  for (const char* line :
       {"#SBATCH --cpus-per-task=2\n", "#SBATCH --partition=debug\n", "#SBATCH --time=30\n",
        "#SBATCH --qos=short\n",
        "#SBATCH --output=/shared/renders/latency/slurm/logs/task-%A_%a.out\n",
        "\nexec /opt/teleop/bin/teleop sweep /shared/study.yaml --set duration_s=1 --out "
        "/shared/renders/latency --shard \"${SLURM_ARRAY_TASK_ID}/5\" --jobs 2 --keep logs "
        "--quiet\n"}) {
    EXPECT_NE(a.find(line), std::string::npos) << line << "\n" << a;
  }
  EXPECT_NE(plan.collect_script.find("\nexec /opt/teleop/bin/teleop sweep /shared/study.yaml "
                                     "--set duration_s=1 --out /shared/renders/latency "
                                     "--collect\n"),
            std::string::npos)
      << plan.collect_script;
  EXPECT_EQ(plan.collect_script.find("--array"), std::string::npos);
}

TEST(SlurmLauncher, ALargeStudyShardsToFitMaxArraySize) {
  SlurmSubmission s = Submission(5000);
  s.max_array_size = 1001;
  SlurmPlan plan = PlanSlurm(s);
  EXPECT_TRUE(plan.widened);
  EXPECT_EQ(plan.runs_per_task, 5u);
  EXPECT_EQ(plan.tasks, 1000u);
  EXPECT_NE(plan.array_script.find("#SBATCH --array=0-999\n"), std::string::npos);
  s.run_count = 1001;
  plan = PlanSlurm(s);
  EXPECT_FALSE(plan.widened);
  EXPECT_EQ(plan.tasks, 1001u);
  s.run_count = 1002;
  plan = PlanSlurm(s);
  EXPECT_EQ(plan.runs_per_task, 2u);
  EXPECT_EQ(plan.tasks, 501u);
}

TEST(SlurmLauncher, ArgumentsAreQuotedForBash) {
  EXPECT_EQ(ShellQuote("/a/b-c_d.yaml"), "/a/b-c_d.yaml");
  EXPECT_EQ(ShellQuote("haptics.stiffness_n_per_m=200,400"), "haptics.stiffness_n_per_m=200,400");
  EXPECT_EQ(ShellQuote("a b'c"), "'a b'\\''c'");
  EXPECT_EQ(ShellQuote("x=range(0, 1, 0.5)"), "'x=range(0, 1, 0.5)'");
  EXPECT_EQ(ShellQuote("$HOME"), "'$HOME'");
  EXPECT_EQ(ShellQuote(""), "''");
  EXPECT_EQ(SlurmTimeError("1-02:03:04"), "");
  EXPECT_NE(SlurmTimeError("1h"), "");
  EXPECT_EQ(SlurmMemError("2G"), "");
  EXPECT_NE(SlurmMemError("2GB"), "");
}

}  // namespace
}  // namespace teleop::app
