// `teleop sweep --dry-run`: the study or suite loaded, expanded and checked, the run table printed,
// nothing written; bad input is exit 2 before anything runs.
#include <gtest/gtest.h>

#include <filesystem>

#include "app/model/source_tree.h"
#include "tests/support/run_cli.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

using testing::RunTeleop;

std::string Scenario(const std::string& name) {
  return SourceTreeRoot() + "/scenarios/" + name + ".yaml";
}

std::size_t Files(const std::string& dir) {
  std::size_t n = 0;
  for (auto it = std::filesystem::recursive_directory_iterator(dir);
       it != std::filesystem::recursive_directory_iterator(); ++it) {
    ++n;
  }
  return n;
}

TEST(SweepCommand, DryRunPrintsEveryRunAndWritesNothing) {
  const std::string study = testing::WriteTempFile(
      "study.yaml", "name: latency\nscenarios: " + Scenario("box_press") +
                        "\ngrid:\n  faults.latency_s: range(0, 0.1, 0.05)\n");
  const std::string dir = testing::TestTempDir();
  const std::size_t before = Files(dir);
  const testing::CliResult r =
      RunTeleop({"sweep", study, "--grid", "haptics.stiffness_n_per_m=200,400", "--seeds", "4,5",
                 "--set", "duration_s=1", "--dry-run"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out.substr(0, r.out.find('\n')),
            "study latency: 8 runs of 1 scenario, every run with --set duration_s=1");
  EXPECT_NE(r.out.find("\n0007  box_press  5     faults.latency_s=0.05 "
                       "haptics.stiffness_n_per_m=400\n"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(Files(dir), before);
  EXPECT_FALSE(std::filesystem::exists(dir + "/renders"));
}

TEST(SweepCommand, ASuiteIsItsScenariosAsTheyAre) {
  const testing::CliResult r =
      RunTeleop({"sweep", Scenario("box_press"), Scenario("free_motion"), "--dry-run"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out,
            "study suite: 2 runs of 2 scenarios\n"
            "id    scenario     seed  overrides\n"
            "0000  box_press    7\n"
            "0001  free_motion  3\n");
}

TEST(SweepCommand, StudiesRefuseTheRealArmLiveStylusesAndEndlessRuns) {
  testing::CliResult r =
      RunTeleop({"sweep", Scenario("box_press"), "--set", "robot.backend=hardware", "--dry-run"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("robot.backend: hardware; a study runs in the simulation"),
            std::string::npos)
      << r.err;
  for (const char* source : {"master.source=udp", "master.source=mouse"}) {
    r = RunTeleop({"sweep", Scenario("box_press"), "--set", source, "--dry-run"});
    EXPECT_EQ(r.code, 2) << source;
    EXPECT_NE(r.err.find("master.source: a live device"), std::string::npos) << r.err;
  }
  // and a run that only ends when stopped
  r = RunTeleop({"sweep", Scenario("box_press"), "--set", "duration_s=.inf", "--dry-run"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("duration_s: .inf runs until stopped; a study's runs must end"),
            std::string::npos)
      << r.err;
}

TEST(SweepCommand, BadLauncherOptionsAreExit2) {
  testing::CliResult r = RunTeleop({"sweep", Scenario("box_press"), "--shard", "2/2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "teleop sweep: --shard 2/2: expected I/N with whole numbers 0 <= I < N\n");
  r = RunTeleop({"sweep", Scenario("box_press"), "--keep", "everything"});
  EXPECT_EQ(r.code, 2);
  r = RunTeleop({"sweep", Scenario("box_press"), "--jobs", "0"});
  EXPECT_EQ(r.code, 2);
  r = RunTeleop({"sweep", Scenario("box_press"), "--launcher", "slurm", "--time", "1h"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("expected a Slurm time limit"), std::string::npos) << r.err;
  r = RunTeleop({"sweep", Scenario("box_press"), "--shard", "0/2", "--collect"});
  EXPECT_EQ(r.code, 2);
  r = RunTeleop({"sweep", Scenario("box_press"), "--launcher", "slurm", "--partition", "a b"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("expected a partition name (no spaces), got 'a b'"), std::string::npos)
      << r.err;
  r = RunTeleop({"sweep", Scenario("box_press"), "--launcher", "slurm", "--sbatch=qos=short"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("expected an sbatch option on one line"), std::string::npos) << r.err;
}

TEST(SweepCommand, BadInputIsExit2BeforeAnythingRuns) {
  const auto sweep = [](std::vector<std::string> args) {
    args.insert(args.begin(), "sweep");
    args.push_back("--dry-run");
    return RunTeleop(args);
  };
  testing::CliResult r = sweep({Scenario("box_press"), "--grid", "faults.latency_s=range(0;1)"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, 60), "teleop sweep: --grid faults.latency_s=range(0;1): expected r");
  r = sweep({Scenario("box_press"), "--grid", "faults.latency=0,1"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.substr(0, 50), "teleop sweep: --grid faults.latency: unknown key (");
  r = sweep({Scenario("box_press"), "--grid", "faults.latency_s=0,2"});
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err,
            "teleop sweep: --grid faults.latency_s: expected a number in [0, 1], got 2 (run "
            "0001)\n");
  r = sweep({Scenario("box_press"), "--seeds", "0"});
  EXPECT_EQ(r.code, 2);
  const std::string study =
      testing::WriteTempFile("s.yaml", "scenarios: " + Scenario("box_press") + "\nseed: 3\n");
  r = sweep({study});
  EXPECT_EQ(r.code, 2);
  const std::string expected = "teleop sweep: " + study + ":2:1: seed: unknown key";
  EXPECT_EQ(r.err.substr(0, expected.size()), expected);
  const std::string good =
      testing::WriteTempFile("g.yaml", "scenarios: " + Scenario("box_press") + "\n");
  r = sweep({good, Scenario("free_motion")});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("give it alone"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace teleop::app
