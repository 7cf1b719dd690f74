// `teleop sweep` with the built binary: each run of a study is exactly a `teleop run`; Ctrl-C keeps
// the finished runs and --resume does the rest; a suite's exit code is its worst run's; the Slurm
// launcher without Slurm is exit 3, and its --dry-run writes the batch scripts.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <thread>

#include "app/model/source_tree.h"
#include "app/study/results_table.h"
#include "tests/support/child_teleop.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;
using testing::ReadWholeFile;
using testing::RunTeleopBinary;

std::string Scenario(const std::string& name) {
  return SourceTreeRoot() + "/scenarios/" + name + ".yaml";
}

TEST(Sweep, EachRunGivesTheLogOfTeleopRunWithItsOverrides) {
  const std::string dir = testing::TestTempDir();
  fs::remove_all(dir + "/study");
  const testing::ChildResult sweep = RunTeleopBinary(
      {"sweep", Scenario("box_press"), "--grid", "haptics.stiffness_n_per_m=300,600", "--set",
       "duration_s=2", "--keep", "logs", "--jobs", "2", "--out", dir + "/study", "--quiet"},
      dir + "/sweep");
  EXPECT_EQ(sweep.code, 1) << sweep.err;  // 2 s is too short for box_press's expectations
  const testing::ChildResult run = RunTeleopBinary(
      {"run", Scenario("box_press"), "--set", "duration_s=2", "--set",
       "haptics.stiffness_n_per_m=600", "--out", dir + "/single", "--no-plots", "--quiet"},
      dir + "/run");
  EXPECT_EQ(run.code, 1) << run.err;
  const std::string study_log = ReadWholeFile(dir + "/study/runs/0001/log.csv");
  ASSERT_GT(study_log.size(), 1000u);
  EXPECT_TRUE(study_log == ReadWholeFile(dir + "/single/log.csv"));
  EXPECT_FALSE(fs::exists(dir + "/study/runs/0001/plots"));  // --keep logs: no plots
  EXPECT_NE(ReadWholeFile(dir + "/study/runs/0000/log.csv"), study_log);

  // the table: both runs, failed with their messages, the figures of their summaries
  const ResultsTable table = ReadResultsCsv(dir + "/study/results.csv");
  ASSERT_EQ(table.runs.size(), 2u);
  EXPECT_EQ(table.varied_keys, std::vector<std::string>{"haptics.stiffness_n_per_m"});
  EXPECT_EQ(table.runs[1].varied, std::vector<std::string>{"600"});
  EXPECT_EQ(table.runs[1].status, RunStatus::kFailed);
  EXPECT_NE(table.runs[1].message.find("feedback.max_force_n = 0 (below min 0.5)"),
            std::string::npos)
      << table.runs[1].message;
  const ResultsTable single = ReadSummaryJson(dir + "/single/summary.json");
  for (const NamedFigure& f : single.runs[0].figures) {
    if (IsTimingFigure(f.name)) continue;
    const NamedFigure* mine = table.runs[1].Find(f.name);
    ASSERT_NE(mine, nullptr) << f.name;
    EXPECT_EQ(mine->value, f.value) << f.name;
  }
  EXPECT_TRUE(fs::exists(dir + "/study/study.resolved.yaml"));
  EXPECT_TRUE(fs::exists(dir + "/study/results.json"));
}

TEST(Sweep, CtrlCKeepsTheFinishedRunsAndResumeDoesTheRest) {
  const std::string dir = testing::TestTempDir();
  const std::string out = dir + "/study";
  fs::remove_all(out);
  const std::vector<std::string> args = {"sweep",   Scenario("free_motion"),
                                         "--seeds", "6",
                                         "--set",   "duration_s=3",
                                         "--jobs",  "1",
                                         "--out",   out,
                                         "--quiet"};
  const pid_t pid = testing::SpawnTeleop(args, dir + "/first");
  // the first run's record: then the launcher alone gets the signal (as from kill or scancel)
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!fs::exists(out + "/runs/0000/result.json") &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(fs::exists(out + "/runs/0000/result.json"));
  kill(pid, SIGINT);
  EXPECT_EQ(testing::WaitForExit(pid), 130) << ReadWholeFile(dir + "/first/stderr");
  EXPECT_NE(ReadWholeFile(dir + "/first/stderr").find("--resume"), std::string::npos);
  const ResultsTable partial = ReadResultsCsv(out + "/results.csv");
  ASSERT_GE(partial.runs.size(), 1u);
  ASSERT_LT(partial.runs.size(), 6u);
  EXPECT_EQ(partial.runs[0].status, RunStatus::kOk) << partial.runs[0].message;
  const std::string first_record = ReadWholeFile(out + "/runs/0000/result.json");

  std::vector<std::string> resume = args;
  resume.back() = "--resume";  // not quiet: it says what it kept
  const testing::ChildResult again = RunTeleopBinary(resume, dir + "/second");
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("complete runs kept (--resume)"), std::string::npos) << again.out;
  EXPECT_EQ(ReadWholeFile(out + "/runs/0000/result.json"), first_record);  // not run again
  const ResultsTable full = ReadResultsCsv(out + "/results.csv");
  ASSERT_EQ(full.runs.size(), 6u);
  for (const RunRecord& run : full.runs) EXPECT_EQ(run.status, RunStatus::kOk) << run.id;
  EXPECT_EQ(full.runs[5].seed, "5");
}

TEST(Sweep, ASuiteExitsWithItsWorstRun) {
  const std::string dir = testing::TestTempDir();
  fs::remove_all(dir + "/suite");
  const testing::ChildResult r =
      RunTeleopBinary({"sweep", Scenario("box_press"), Scenario("free_motion"), "--set",
                       "duration_s=1", "--out", dir + "/suite"},
                      dir + "/run");
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.out.find("suite: 2 runs: 1 ok, 1 failed, 0 errors"), std::string::npos) << r.out;
  const ResultsTable table = ReadResultsCsv(dir + "/suite/results.csv");
  ASSERT_EQ(table.runs.size(), 2u);
  EXPECT_EQ(table.runs[0].scenario, "box_press");
  EXPECT_EQ(table.runs[0].status, RunStatus::kFailed);
  EXPECT_EQ(table.runs[1].scenario, "free_motion");
  EXPECT_EQ(table.runs[1].status, RunStatus::kOk) << table.runs[1].message;
}

TEST(Sweep, TheShippedSuiteMeetsEveryExpectationThroughTheSweep) {
  const std::string dir = testing::TestTempDir();
  fs::remove_all(dir + "/suite");
  std::vector<std::string> args = {"sweep"};
  for (const auto& entry : fs::directory_iterator(SourceTreeRoot() + "/scenarios")) {
    if (entry.path().extension() == ".yaml") args.push_back(entry.path().string());
  }
  ASSERT_GE(args.size(), 7u);
  args.insert(args.end(), {"--jobs", "2", "--out", dir + "/suite", "--quiet"});
  const testing::ChildResult r = RunTeleopBinary(args, dir + "/run");
  EXPECT_EQ(r.code, 0) << r.err;
  const ResultsTable table = ReadResultsCsv(dir + "/suite/results.csv");
  ASSERT_EQ(table.runs.size(), args.size() - 6);
  for (const RunRecord& run : table.runs) {
    EXPECT_EQ(run.status, RunStatus::kOk) << run.scenario << ": " << run.message;
  }
  // the default --keep summaries: no log, no plots
  EXPECT_TRUE(fs::exists(dir + "/suite/runs/0000/summary.json"));
  EXPECT_TRUE(fs::exists(dir + "/suite/runs/0000/scenario.resolved.yaml"));
  EXPECT_FALSE(fs::exists(dir + "/suite/runs/0000/log.csv"));
  EXPECT_FALSE(fs::exists(dir + "/suite/runs/0000/plots"));
}

TEST(Sweep, KeepAllKeepsEachRunsLogAndPlots) {
  const std::string dir = testing::TestTempDir();
  fs::remove_all(dir + "/study");
  const testing::ChildResult r =
      RunTeleopBinary({"sweep", Scenario("free_motion"), "--set", "duration_s=1", "--keep", "all",
                       "--out", dir + "/study", "--quiet"},
                      dir + "/run");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir + "/study/runs/0000/log.csv"));
  EXPECT_TRUE(fs::exists(dir + "/study/runs/0000/plots/tracking.png"));
  EXPECT_TRUE(fs::exists(dir + "/study/runs/0000/plots/force.png"));
}

TEST(Sweep, TheSlurmLauncherWithoutSlurmIsExit3) {
  const std::string dir = testing::TestTempDir();
  const testing::ChildResult r = RunTeleopBinary(
      {"sweep", Scenario("box_press"), "--launcher", "slurm", "--out", dir + "/study"},
      dir + "/run", {"PATH=/nonexistent"});
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("sbatch not found on PATH"), std::string::npos) << r.err;
}

TEST(Sweep, TheSlurmDryRunWritesTheBatchScriptsAndSubmitsNothing) {
  const std::string dir = testing::TestTempDir();
  fs::remove_all(dir + "/study");
  const testing::ChildResult r = RunTeleopBinary(
      {"sweep", Scenario("box_press"), "--grid", "haptics.stiffness_n_per_m=100,200,300",
       "--launcher", "slurm", "--runs-per-task", "2", "--max-parallel", "4", "--dry-run", "--out",
       dir + "/study"},
      dir + "/run", {"PATH=/nonexistent"});
  EXPECT_EQ(r.code, 0) << r.err;
  const std::string array = fs::path(dir + "/study/slurm/array.sbatch").lexically_normal();
  EXPECT_NE(r.out.find("sbatch --parsable " + array), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--dependency=afterany:ARRAY_JOB_ID"), std::string::npos) << r.out;
  const std::string script = ReadWholeFile(array);
  EXPECT_NE(script.find("#SBATCH --array=0-1%4\n"), std::string::npos) << script;
  EXPECT_NE(script.find(std::string(TELEOP_BINARY) + " sweep " + Scenario("box_press")),
            std::string::npos)
      << script;
  EXPECT_TRUE(fs::exists(dir + "/study/slurm/collect.sbatch"));
  EXPECT_FALSE(fs::exists(dir + "/study/runs"));
}

}  // namespace
}  // namespace teleop::app
