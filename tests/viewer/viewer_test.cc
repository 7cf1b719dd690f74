// `teleop run --view` under a private Xvfb (Mesa's software GLX), driven from outside the program
// as a user would: the window opens and shows the arm; a mouse drag moves the stylus and the arm
// follows; the clutch key holds the target; Space pauses; closing the window ends the run as
// Ctrl-C does; a viewed run keeps real time. Without a display, --view is exit 2.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <thread>

#include "app/io/time_series_csv.h"
#include "app/model/source_tree.h"
#include "tests/support/child_teleop.h"
#include "tests/support/temp_file.h"
#include "tests/support/x_display.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;
using testing::Capture;
using testing::ReadWholeFile;
using testing::XvfbServer;

const char* kTitle = "teleop: box_press";

std::string BoxPress() { return SourceTreeRoot() + "/scenarios/box_press.yaml"; }

double Figure(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\": ");
  return at == std::string::npos ? std::nan("") : std::stod(json.substr(at + key.size() + 4));
}

// the value of column `name` in `row` (the column must exist)
double V(const TimeSeriesCsv& log, std::size_t row, const std::string& name) {
  const int column = log.Column(name);
  EXPECT_GE(column, 0) << name;
  return column < 0 ? std::nan("") : log.at(row, column);
}

void Sleep(double s) { std::this_thread::sleep_for(std::chrono::duration<double>(s)); }

class ViewerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!server_.ok()) GTEST_SKIP() << server_.error();
    dir_ = ::testing::TempDir() + "/" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
  }
  // starts `teleop run` with --view and waits for its window
  unsigned long Start(const std::vector<std::string>& args) {
    std::vector<std::string> all = {"run"};
    all.insert(all.end(), args.begin(), args.end());
    for (const char* a : {"--view", "--quiet", "--no-plots"}) all.push_back(a);
    pid_ = testing::SpawnTeleop(all, dir_);
    unsigned long window = testing::FindWindow(kTitle, 30.0);
    // the loop anchors the target at the stylus's first sample, so a drag before the first tick
    // would be lost: wait until the loop runs (the overlay's clock moves), which an instrumented
    // build may reach seconds after the window opened
    if (window != 0 && !testing::WaitForChangingPicture(window, 30.0)) window = 0;
    if (window != 0) {
      // no window manager: input goes to the window under the pointer
      testing::Xdotool("mousemove --window " + std::to_string(window) + " 480 270");
    }
    return window;
  }
  int Exit() { return testing::WaitForExit(pid_); }
  std::string Stderr() const { return ReadWholeFile(dir_ + "/stderr"); }

  // a drag with Ctrl held, in small steps as a hand would make it
  static void CtrlDrag(int dx, int dy) {
    testing::Xdotool("keydown ctrl mousedown 1");
    const int steps = 10;
    for (int i = 0; i < steps; ++i) {
      testing::Xdotool("mousemove_relative -- " + std::to_string(dx / steps) + " " +
                       std::to_string(dy / steps));
      Sleep(0.03);
    }
    testing::Xdotool("mouseup 1 keyup ctrl");
  }

  XvfbServer server_;
  std::string dir_;
  pid_t pid_{-1};
};

TEST_F(ViewerTest, TheWindowOpensAndShowsTheArmAndTheBox) {
  const unsigned long window = Start({BoxPress(), "--out", dir_ + "/out", "--until-stopped"});
  ASSERT_NE(window, 0u) << Stderr();
  Sleep(1.0);  // a few frames drawn
  const Capture shot = testing::CaptureWindow(window);
  ASSERT_EQ(shot.width, 960);
  ASSERT_EQ(shot.height, 540);
  testing::CloseWindow(window);
  EXPECT_EQ(Exit(), 130) << Stderr();
  // the middle of the picture, clear of the overlays: the near-black links of the arm, the
  // orange box, the grey floor
  long dark = 0, orange = 0, floor = 0, all = 0;
  for (int y = shot.height / 5; y < shot.height * 4 / 5; ++y) {
    for (int x = shot.width / 5; x < shot.width * 4 / 5; ++x) {
      const unsigned char* p = shot.At(x, y);
      ++all;
      if (p[0] < 70 && p[1] < 70 && p[2] < 70) ++dark;
      if (p[0] > 170 && p[1] > 60 && p[1] < 150 && p[2] < 80) ++orange;
      if (std::abs(p[0] - p[1]) < 12 && std::abs(p[1] - p[2]) < 12 && p[0] > 90) ++floor;
    }
  }
  EXPECT_GT(dark, all / 100) << "no arm";
  EXPECT_GT(orange, all / 500) << "no box";
  EXPECT_GT(floor, all / 4) << "no floor";
}

TEST_F(ViewerTest, AMouseDragMovesTheTargetTheArmFollowsAndTheClutchHoldsIt) {
  const std::string out = dir_ + "/out";
  const unsigned long window =
      Start({BoxPress(), "--out", out, "--until-stopped", "--set", "master.source=mouse"});
  ASSERT_NE(window, 0u) << Stderr();
  Sleep(0.5);
  CtrlDrag(40, 0);  // to the right on the screen
  Sleep(2.0);       // the arm gets there
  testing::Xdotool("key c");  // clutch in: the target stays where it is
  Sleep(0.3);
  CtrlDrag(40, 0);
  Sleep(0.5);
  testing::CloseWindow(window);
  ASSERT_EQ(Exit(), 130) << Stderr();

  TimeSeriesCsv log;
  ASSERT_EQ(ReadTimeSeriesCsv(out + "/log.csv", &log), "");
  const auto target = [&](std::size_t row) {
    return Eigen::Vector3d(V(log, row, "target/x"), V(log, row, "target/y"),
                           V(log, row, "target/z"));
  };
  const auto ee = [&](std::size_t row) {
    return Eigen::Vector3d(V(log, row, "ee/x"), V(log, row, "ee/y"), V(log, row, "ee/z"));
  };
  // the rows before the clutch went in, and after
  std::size_t clutched = 0;
  while (clutched < log.rows() && V(log, clutched, "clutch") == 0.0) ++clutched;
  ASSERT_GT(clutched, 1000u);
  ASSERT_LT(clutched + 500, log.rows());

  // the camera's right on the screen, in robot axes: the free camera at render.azimuth_deg 140
  // looks along (cos a, sin a) horizontally, so its right is (sin a, -cos a, 0)
  const double a = 140.0 * M_PI / 180.0;
  const Eigen::Vector3d right(std::sin(a), -std::cos(a), 0.0);
  const Eigen::Vector3d moved = target(clutched - 1) - target(0);
  EXPECT_GT(moved.norm(), 0.03) << moved.transpose();
  EXPECT_GT(moved.normalized().dot(right), 0.95) << moved.transpose();
  const Eigen::Vector3d followed = ee(clutched - 1) - ee(0);
  EXPECT_GT(followed.dot(right), 0.7 * moved.norm()) << followed.transpose();

  // clutched: the stylus moved on, the target did not
  const std::size_t last = log.rows() - 1;
  EXPECT_GT(std::abs(V(log, last, "stylus/x") - V(log, clutched, "stylus/x")) +
                std::abs(V(log, last, "stylus/y") - V(log, clutched, "stylus/y")) +
                std::abs(V(log, last, "stylus/z") - V(log, clutched, "stylus/z")),
            0.01);
  EXPECT_LT((target(last) - target(clutched - 1)).norm(), 1e-3);
}

// the late ticks of a paced 5-second box_press without the window: what the machine itself does
double HeadlessOverruns(const std::string& dir) {
  const testing::ChildResult control = testing::RunTeleopBinary(
      {"run", BoxPress(), "--out", dir + "/out", "--quiet", "--no-plots", "--speed", "1", "--set",
       "duration_s=5"},
      dir);
  return Figure(ReadWholeFile(dir + "/out/summary.json"), "overruns");
}

TEST_F(ViewerTest, AViewedRunKeepsRealTimeWithFewOverruns) {
  // Up to five 5-second runs, one of which must be under 0.1 % late. This virtual machine stalls
  // a real-time thread now and then for 10-20 ms, at busy times in run after run, with or without
  // the window. So an attempt over the bar is followed by the same run without the window: if
  // that is over the bar too, the machine cannot hold 1 kHz just then, and the window is not
  // judged on that attempt; if it is not, the window made the loop late, and the test fails.
  const int kAttempts = 5;
  int machine_late = 0;
  std::string last;
  for (int attempt = 1; attempt <= kAttempts; ++attempt) {
    const std::string out = dir_ + "/out" + std::to_string(attempt);
    ASSERT_NE(Start({BoxPress(), "--out", out, "--set", "duration_s=5"}), 0u) << Stderr();
    // 0, or 1 where box_press's expectations need its full 8.5 s: it ran to its end
    ASSERT_LE(Exit(), 1) << Stderr();
    const std::string summary = ReadWholeFile(out + "/summary.json");
    EXPECT_NEAR(Figure(summary, "real_time_factor"), 1.0, 0.01) << summary;
    EXPECT_EQ(Figure(summary, "ticks"), 5000.0);
    // the viewer's figures: every one of ViewerSink::FigureNames()
    EXPECT_GT(Figure(summary, "frames"), 50.0) << summary;
    EXPECT_GT(Figure(summary, "fps"), 10.0) << summary;
    EXPECT_EQ(Figure(summary, "paused_s"), 0.0) << summary;
    // under 0.1 % of the ticks late (the README's benchmark measures the figure itself) needs
    // the loop under real-time scheduling; a machine that grants none is told so by a warning
    if (Figure(summary, "realtime") != 1.0) {
      EXPECT_NE(summary.find("without real-time scheduling"), std::string::npos) << summary;
      GTEST_SKIP() << "no real-time scheduling here (CAP_SYS_NICE or rtprio): overruns "
                   << Figure(summary, "overruns") << " of 5000 not judged";
    }
    const double overruns = Figure(summary, "overruns");
    if (overruns < 5.0) return;
    const double alone = HeadlessOverruns(dir_ + "/control" + std::to_string(attempt));
    std::printf("attempt %d: %.0f of 5000 ticks late with the window, %.0f without\n", attempt,
                overruns, alone);
    if (alone >= 5.0) ++machine_late;
    last = summary;
  }
  if (machine_late == kAttempts) {
    GTEST_SKIP() << "the machine itself was late on 5 or more of 5000 ticks without the window "
                    "in every attempt; the window is not judged";
  }
  ADD_FAILURE() << "5 or more of 5000 ticks late with the window where the machine alone was "
                   "not; the last: "
                << last;
}

TEST_F(ViewerTest, ClosingTheWindowEndsTheRunWithItsOutputsComplete) {
  const std::string out = dir_ + "/out";
  const unsigned long window = Start({BoxPress(), "--out", out, "--set", "duration_s=60"});
  ASSERT_NE(window, 0u) << Stderr();
  Sleep(1.5);
  ASSERT_TRUE(testing::CloseWindow(window));
  EXPECT_EQ(Exit(), 130) << Stderr();
  const std::string summary = ReadWholeFile(out + "/summary.json");
  EXPECT_NE(summary.find("\"interrupted\": true"), std::string::npos) << summary;
  TimeSeriesCsv log;
  ASSERT_EQ(ReadTimeSeriesCsv(out + "/log.csv", &log), "");
  EXPECT_GT(log.rows(), 500u);
  EXPECT_EQ(static_cast<double>(log.rows()), Figure(summary, "ticks"));
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  }
  EXPECT_NE(ReadWholeFile(dir_ + "/stdout").find("interrupted after"), std::string::npos);
}

TEST_F(ViewerTest, CtrlCEndsAViewedRunAndClosesTheWindow) {
  const std::string out = dir_ + "/out";
  const unsigned long window = Start({BoxPress(), "--out", out, "--until-stopped"});
  ASSERT_NE(window, 0u) << Stderr();
  Sleep(1.0);
  kill(pid_, SIGINT);
  EXPECT_EQ(Exit(), 130) << Stderr();
  EXPECT_FALSE(testing::WindowExists(window));
  EXPECT_NE(ReadWholeFile(out + "/summary.json").find("\"interrupted\": true"), std::string::npos);
  EXPECT_NE(ReadWholeFile(dir_ + "/stdout").find("stopped after"), std::string::npos);
}

TEST_F(ViewerTest, SpacePausesTheRunAndTheTimePausedIsReported) {
  const std::string out = dir_ + "/out";
  ASSERT_NE(Start({BoxPress(), "--out", out, "--set", "duration_s=3"}), 0u) << Stderr();
  Sleep(0.5);
  testing::Xdotool("key space");
  Sleep(1.5);
  testing::Xdotool("key space");
  ASSERT_LE(Exit(), 1) << Stderr();  // ran to its end (box_press's expectations need 8.5 s)
  const std::string summary = ReadWholeFile(out + "/summary.json");
  EXPECT_EQ(Figure(summary, "ticks"), 3000.0);  // all of them: a pause loses none
  EXPECT_GT(Figure(summary, "paused_s"), 1.0) << summary;
  // the pause is not an overrun: counted as late it would add some 1,500 (a machine without
  // real-time scheduling has a few hundred of its own, see AViewedRunKeepsRealTime...)
  EXPECT_LT(Figure(summary, "overruns"), 750.0) << summary;
}

TEST_F(ViewerTest, AMouseSessionRecordsATraceThatReplaysIt) {
  const std::string trace = dir_ + "/mouse_trace.csv";
  const unsigned long window = Start({BoxPress(), "--out", dir_ + "/live", "--until-stopped",
                                      "--set", "master.source=mouse", "--record-trace", trace});
  ASSERT_NE(window, 0u) << Stderr();
  Sleep(0.5);
  CtrlDrag(0, -30);  // up on the screen
  Sleep(0.5);
  testing::CloseWindow(window);
  ASSERT_EQ(Exit(), 130) << Stderr();
  TimeSeriesCsv live;
  ASSERT_EQ(ReadTimeSeriesCsv(dir_ + "/live/log.csv", &live), "");
  // the recording replays as master.source: recorded, over the ticks the session ran (without
  // box_press's operator-hand model, which would move the stylus away from what was recorded)
  const testing::ChildResult replay = testing::RunTeleopBinary(
      {"run", BoxPress(), "--out", dir_ + "/replay", "--quiet", "--no-plots", "--set",
       "master.source=recorded", "--set", "master.recorded.file=" + trace, "--set",
       "master.operator.enabled=false", "--set",
       "duration_s=" + std::to_string(static_cast<double>(live.rows()) / 1000.0)},
      dir_ + "/replay_run");
  ASSERT_NE(replay.code, 2) << replay.err;
  TimeSeriesCsv replayed;
  ASSERT_EQ(ReadTimeSeriesCsv(dir_ + "/replay/log.csv", &replayed), "");
  // the same inputs at the same ticks: the same run, to the last bit of every logged value
  ASSERT_EQ(replayed.names, live.names);
  ASSERT_EQ(replayed.rows(), live.rows());
  EXPECT_TRUE(replayed.values == live.values);
  double moved = 0.0;
  for (std::size_t row = 0; row < live.rows(); ++row) {
    moved = std::max(moved, std::abs(V(live, row, "target/z") - V(live, 0, "target/z")));
  }
  EXPECT_GT(moved, 0.01);  // the session did move the target
}

TEST(ViewerWithoutDisplay, ViewIsBadInputWithAClearMessage) {
  const std::string dir = ::testing::TempDir() + "/viewer_no_display";
  fs::remove_all(dir);
  // DISPLAY empty, then a display no server answers
  const testing::ChildResult unset = testing::RunTeleopBinary(
      {"run", BoxPress(), "--view", "--out", dir + "/out"}, dir, {"DISPLAY="});
  EXPECT_EQ(unset.code, 2);
  EXPECT_NE(unset.err.find("--view needs a display: DISPLAY is not set"), std::string::npos)
      << unset.err;
  const testing::ChildResult refused = testing::RunTeleopBinary(
      {"run", BoxPress(), "--view", "--out", dir + "/out"}, dir, {"DISPLAY=:975"});
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("could not connect to the display DISPLAY=:975"), std::string::npos)
      << refused.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));  // nothing written
}

}  // namespace
}  // namespace teleop::app
