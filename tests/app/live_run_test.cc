// Live runs without a window: duration_s: .inf runs until stopped, a stop request ends the loop
// at the next tick, paced runs keep their pace, and the mouse stylus drives the whole pipeline.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <limits>
#include <thread>

#include "app/io/time_series_csv.h"
#include "app/model/source_tree.h"
#include "app/report/atomic_file.h"
#include "app/run/realtime_priority.h"
#include "app/run/rig_model.h"
#include "app/run/scenario_runner.h"
#include "app/run/session.h"
#include "app/scenario/scenario_loader.h"
#include "app/viewer/mouse_stylus.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

Scenario Shipped(const std::string& name, const std::vector<std::string>& overrides = {}) {
  return LoadScenario(SourceTreeRoot() + "/scenarios/" + name + ".yaml", overrides);
}

// stops the run from outside after `at` ticks, as a closed window or Ctrl-C would
class StopAt final : public TickSink {
 public:
  explicit StopAt(long at) : at_(at) {}
  void OnTick(const TickView& tick) override {
    if (tick.index + 1 == at_) stop.store(true);
  }
  std::atomic<bool> stop{false};

 private:
  long at_;
};

TEST(LiveRun, AnEndlessRunEndsWhenStoppedAsAnInterruptedOne) {
  const Scenario scenario = Shipped("box_press", {"duration_s=.inf"});
  ASSERT_TRUE(std::isinf(scenario.duration_s));
  Session session(RigModel::Build(scenario));
  StopAt stop(1234);
  const RunReport report = RunTicks(&session, {&stop}, nullptr, &stop.stop);
  EXPECT_EQ(report.ticks_run, 1234);
  EXPECT_TRUE(report.interrupted);
}

std::string StagedLog(const std::string& out) {
  const std::vector<std::string> staging = StagingFolders(out);
  return staging.empty() ? out + "/no staging folder" : staging.front() + "/log.csv.partial";
}

TEST(LiveRun, ASignalEndsAnEndlessRunWithItsOutputsComplete) {
  Scenario scenario = Shipped("box_press", {"duration_s=.inf"});
  const std::string out = ::testing::TempDir() + "/live_run_signal";
  std::filesystem::remove_all(out);
  std::atomic<int> interrupts{0};
  RunOptions options;
  options.out_dir = out;
  options.plots = false;
  options.speed = std::numeric_limits<double>::infinity();  // paced, but as fast as it can
  options.interrupts = &interrupts;
  // the signal comes once the loop runs: its log has grown by a chunk of the background writer
  std::thread stopper([&interrupts, out] {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    std::error_code error;
    while (std::chrono::steady_clock::now() < deadline &&
           // the log in the run's staging folder (app/report/atomic_file.h, AtomicFolder)
           !(std::filesystem::file_size(StagedLog(out), error) > 100000 && !error)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    interrupts = 1;
  });
  const RunResult result = RunScenario(scenario, options);
  stopper.join();
  EXPECT_TRUE(result.interrupted);
  const double ticks = FigureValue(result.figures, "ticks");
  EXPECT_GT(ticks, 0.0);
  // the log was streamed and is complete: one row per tick that ran
  TimeSeriesCsv log;
  ASSERT_EQ(ReadTimeSeriesCsv(out + "/log.csv", &log), "");
  EXPECT_EQ(static_cast<double>(log.rows()), ticks);
  const std::string summary = testing::ReadWholeFile(out + "/summary.json");
  EXPECT_NE(summary.find("\"duration_s\": null"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"interrupted\": true"), std::string::npos);
  // the resolved scenario reads back as the endless one it ran
  EXPECT_TRUE(std::isinf(LoadScenario(out + "/scenario.resolved.yaml").duration_s));
}

TEST(LiveRun, DurationTakesYamlsInfinityAndNothingElseUnbounded) {
  EXPECT_TRUE(std::isinf(Shipped("box_press", {"duration_s=+.inf"}).duration_s));
  EXPECT_TRUE(std::isinf(Shipped("box_press", {"duration_s=.Inf"}).duration_s));
  for (const char* bad : {"duration_s=inf", "duration_s=-.inf", "duration_s=4000"}) {
    try {
      Shipped("box_press", {bad});
      ADD_FAILURE() << bad;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find("duration_s: expected a number in (0, 3600] or .inf"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(LiveRun, AMouseStylusNeedsTheViewer) {
  const Scenario scenario = Shipped("box_press", {"master.source=mouse"});
  RunOptions options;
  options.out_dir = ::testing::TempDir() + "/live_run_mouse_no_view";
  try {
    RunScenario(scenario, options);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("run with --view"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(options.out_dir));
}

TEST(LiveRun, TheMouseStylusDrivesThePipelineOnTheWallClock) {
  const Scenario scenario = Shipped("box_press", {"master.source=mouse", "duration_s=0.3"});
  Session session(RigModel::Build(scenario));
  ASSERT_NE(session.mouse(), nullptr);
  ASSERT_TRUE(session.paced());  // a person moves it: real time
  EXPECT_EQ(session.pacer()->speed(), 1.0);
  // the window's thread would do this: 5 cm up in robot axes
  session.mouse()->MoveInRobotFrame(Eigen::Vector3d(0, 0, 0.05));
  class LastTarget final : public TickSink {
   public:
    void OnTick(const TickView& tick) override {
      if (tick.index == 0) first = tick.out->X_BE_target.translation();
      last = tick.out->X_BE_target.translation();
    }
    Eigen::Vector3d first, last;
  } target;
  RunTicks(&session, {&target});
  // the mapping anchors the first sample on the arm; a later move shows as a target move
  EXPECT_NEAR((target.last - target.first).norm(), 0.0, 1e-9);
  // the same at speed max (still paced, so pausable) and longer: the 1€ filter settles
  const Scenario longer = Shipped("box_press", {"master.source=mouse", "duration_s=3"});
  SessionPacing fastest;
  fastest.wall_clock = true;
  fastest.speed = std::numeric_limits<double>::infinity();
  Session moved(RigModel::Build(longer), fastest);
  class MoveAt final : public TickSink {
   public:
    explicit MoveAt(MouseStylus* mouse) : mouse_(mouse) {}
    void OnTick(const TickView& tick) override {
      if (tick.index == 100) mouse_->MoveInRobotFrame(Eigen::Vector3d(0, 0, 0.05));
      if (tick.index == 0) first = tick.out->X_BE_target.translation();
      last = tick.out->X_BE_target.translation();
    }
    Eigen::Vector3d first, last;

   private:
    MouseStylus* mouse_;
  } move(moved.mouse());
  RunTicks(&moved, {&move});
  EXPECT_NEAR(move.last.z() - move.first.z(), 0.05, 1e-4);
  EXPECT_NEAR(move.last.x() - move.first.x(), 0.0, 1e-6);
  EXPECT_NEAR(move.last.y() - move.first.y(), 0.0, 1e-6);
}

TEST(LiveRun, ALiveDeviceRefusesAnotherSpeed) {
  const Scenario scenario =
      Shipped("box_press", {"master.source=udp", "master.udp.port=47123"});
  SessionPacing pacing;
  pacing.wall_clock = true;
  pacing.speed = 2.0;
  try {
    Session session(RigModel::Build(scenario), pacing);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("expected --speed 1"), std::string::npos) << e.what();
  }
}

TEST(LiveRun, APacedLoopRunsUnderRealTimeSchedulingWhereAllowed) {
  const Scenario scenario = Shipped("box_press", {"duration_s=0.05"});
  SessionPacing pacing;
  pacing.wall_clock = true;
  Session session(RigModel::Build(scenario), pacing);
  RunTicks(&session, {});
  // what the thread may do decides; the figure tells the truth either way
  const bool allowed = RealtimePriority().raised();
  EXPECT_EQ(FigureValue(session.DeviceFigures(), "pacer.realtime"), allowed ? 1.0 : 0.0);
  // and the thread is back to its own policy afterwards
  int policy = -1;
  sched_param param{};
  ASSERT_EQ(pthread_getschedparam(pthread_self(), &policy, &param), 0);
  EXPECT_EQ(policy, SCHED_OTHER);
}

}  // namespace
}  // namespace teleop::app
