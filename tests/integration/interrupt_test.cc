// Ctrl-C: a child `teleop run` (the built binary) is signalled mid-run, in simulation and against
// the emulated Dynamixel bus. The loop stops at the next tick, the arm holds, and what ran is kept
// under the final names, marked interrupted; the exit code is 130.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "app/io/time_series_csv.h"
#include "app/model/source_tree.h"
#include "app/report/atomic_file.h"
#include "tests/support/child_teleop.h"
#include "tests/support/dynamixel_emulator.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

using testing::ReadWholeFile;

pid_t Spawn(const std::vector<std::string>& args, const std::string& dir) {
  return testing::SpawnTeleop(args, dir);
}

// `name` in the run's staging folder beside `out_dir` (app/report/atomic_file.h, AtomicFolder)
std::string Staged(const std::string& out_dir, const std::string& name) {
  const std::vector<std::string> staging = StagingFolders(out_dir);
  return staging.empty() ? out_dir + "/no staging folder" : staging.back() + "/" + name;
}

// waits until the run's log has grown past `bytes` (the loop is running)
bool WaitForLog(const std::string& out_dir, std::uintmax_t bytes) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  std::error_code error;
  while (std::chrono::steady_clock::now() < deadline) {
    if (fs::file_size(Staged(out_dir, "log.csv.partial"), error) > bytes && !error) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

using testing::WaitForExit;

double Number(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\": ");
  return at == std::string::npos ? -1.0 : std::stod(json.substr(at + key.size() + 4));
}

// every file of the folder is complete: none is partial
void ExpectNoPartialFile(const std::string& dir) {
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  }
}

void ExpectAnInterruptedResult(const std::string& out, double duration_s) {
  for (const char* file : {"log.csv", "run.mcap", "summary.json", "scenario.resolved.yaml"}) {
    EXPECT_TRUE(fs::exists(out + "/" + file)) << file;
  }
  ExpectNoPartialFile(out);
  const std::string summary = ReadWholeFile(out + "/summary.json");
  EXPECT_NE(summary.find("\"interrupted\": true"), std::string::npos) << summary;
  const double ticks = Number(summary, "ticks");
  EXPECT_GT(ticks, 10.0);
  EXPECT_LT(ticks, duration_s * 1000.0);
  // the log holds exactly the ticks that ran, and the figures are theirs
  TimeSeriesCsv log;
  ASSERT_EQ(ReadTimeSeriesCsv(out + "/log.csv", &log), "");
  EXPECT_EQ(static_cast<double>(log.rows()), ticks);
}

TEST(InterruptTest, SigintStopsASimulatedRunAndKeepsWhatRan) {
  const std::string dir = ::testing::TempDir() + "/interrupt_sim";
  const std::string out = dir + "/out";
  const pid_t pid = Spawn({"run", SourceTreeRoot() + "/scenarios/box_press.yaml", "--out", out,
                           "--quiet", "--no-plots", "--set", "duration_s=600"},
                          dir);
  ASSERT_TRUE(WaitForLog(out, 200000)) << ReadWholeFile(dir + "/stderr");
  kill(pid, SIGINT);
  EXPECT_EQ(WaitForExit(pid), 130) << ReadWholeFile(dir + "/stderr");
  ExpectAnInterruptedResult(out, 600.0);
  EXPECT_NE(ReadWholeFile(dir + "/stdout").find("interrupted after"), std::string::npos);
  // an interrupted run gets its report too, of what ran
  EXPECT_NE(ReadWholeFile(out + "/report.html").find("<strong class=\"fail\">interrupted</strong>"),
            std::string::npos);
}

TEST(InterruptTest, AnEarlierResultStaysUntilTheNewOneIsCommitted) {
  // a complete earlier result, then an interrupted run: the new files replace the old ones whole
  const std::string dir = ::testing::TempDir() + "/interrupt_replace";
  const std::string out = dir + "/out";
  const std::string scenario = SourceTreeRoot() + "/scenarios/free_motion.yaml";
  ASSERT_EQ(WaitForExit(Spawn(
                {"run", scenario, "--out", out, "--quiet", "--no-plots", "--set", "duration_s=0.5"},
                dir)),
            0);
  const std::string earlier = ReadWholeFile(out + "/summary.json");
  const pid_t pid =
      Spawn({"run", scenario, "--out", out, "--quiet", "--set", "duration_s=600"}, dir);
  ASSERT_TRUE(WaitForLog(out, 200000));
  // while the new run goes on, the earlier result is still there, whole
  EXPECT_EQ(ReadWholeFile(out + "/summary.json"), earlier);
  // a second signal while the plots are drawn drops them (the log of ~20 s of ticks takes gnuplot
  // a while to read)
  ASSERT_TRUE(WaitForLog(out, 8000000));
  kill(pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!fs::exists(Staged(out, "plots/force.png.partial")) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_TRUE(fs::exists(Staged(out, "plots/force.png.partial")));
  kill(pid, SIGTERM);
  EXPECT_EQ(WaitForExit(pid), 130) << ReadWholeFile(dir + "/stderr");
  ExpectAnInterruptedResult(out, 600.0);
  EXPECT_FALSE(fs::exists(out + "/plots/force.png"));
  EXPECT_NE(ReadWholeFile(out + "/summary.json"), earlier);
  // ... and its report, and the earlier run's report is gone with the earlier plots
  EXPECT_FALSE(fs::exists(out + "/report.html"));
}

TEST(InterruptTest, SigtermOnTheRealArmHoldsItWithTorqueOn) {
  // the emulated arm does not move on its own (manual clock): every goal the run streams differs
  // from where the arm is, so only a hold writes the present position back as the goal
  testing::DynamixelEmulatorOptions options;
  options.manual_clock = true;
  options.q_initial << 0, -0.543559, 0.935556, 0, -0.391997, 0;
  testing::DynamixelEmulator emulator(options);
  const std::string scenario = testing::WriteTempFile("interrupt_dxl.yaml", R"(name: dxl_interrupt
duration_s: 600
robot:
  q_initial: [0, -0.543559, 0.935556, 0, -0.391997, 0]
  timeout_s: 0.05
master:
  source: synthetic
  synthetic: {kind: circle, radius_m: 0.05, frequency_hz: 0.5, axis: [0, 0, 1]}
ik: {k_t_per_s: 20, k_r_per_s: 20}
)");
  const std::string dir = ::testing::TempDir() + "/interrupt_dxl";
  const std::string out = dir + "/out";
  const pid_t pid = Spawn({"run", scenario, "--out", out, "--quiet", "--no-plots", "--backend",
                           "hardware", "--set", "robot.port=" + emulator.port()},
                          dir);
  ASSERT_TRUE(WaitForLog(out, 100000)) << ReadWholeFile(dir + "/stderr");
  const int kArmIds[] = {1, 2, 4, 6, 7, 8};
  // the run commands motion the arm has not made
  int differing = 0;
  for (int id : kArmIds) {
    differing += static_cast<std::int32_t>(emulator.Register(id, app::kDxlGoalPosition)) !=
                 emulator.PresentPosition(id);
  }
  EXPECT_GT(differing, 0);
  kill(pid, SIGTERM);
  EXPECT_EQ(WaitForExit(pid), 130) << ReadWholeFile(dir + "/stderr");
  emulator.Settle();
  for (int id : kArmIds) {
    EXPECT_EQ(static_cast<std::int32_t>(emulator.Register(id, app::kDxlGoalPosition)),
              emulator.PresentPosition(id))
        << "servo " << id;
  }
  for (int id = 1; id <= 9; ++id) EXPECT_EQ(emulator.Register(id, app::kDxlTorqueEnable), 1u) << id;
  ExpectAnInterruptedResult(out, 600.0);
}

}  // namespace
}  // namespace teleop::app
