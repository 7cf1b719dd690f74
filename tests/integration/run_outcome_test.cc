// What a run says about itself: stale input and input that never arrived are warned about (screen
// and summary) and can fail an expectation; a figure that does not apply is "not measured"; an
// absent bound is null; and the figures `expect:` accepts are exactly those a run can write.
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include "app/model/source_tree.h"
#include "app/run/figure_catalog.h"
#include "app/run/scenario_runner.h"
#include "app/run/tick_sinks.h"
#include "app/run/video_recording.h"
#include "app/scenario/scenario_loader.h"
#include "tests/support/temp_file.h"
#include "tests/support/udp_receiver.h"

namespace teleop::app {
namespace {

std::string ScenarioPath(const std::string& name) {
  return SourceTreeRoot() + "/scenarios/" + name + ".yaml";
}

RunResult FiguresOnly(const std::string& name, const std::vector<std::string>& overrides,
                      std::vector<Expectation> expect = {}) {
  Scenario scenario = LoadScenario(ScenarioPath(name), overrides);
  if (!expect.empty()) scenario.expect = std::move(expect);
  RunOptions options;
  options.write_outputs = false;
  return RunScenario(scenario, options);
}

bool Mentions(const std::vector<std::string>& warnings, const std::string& text) {
  for (const std::string& w : warnings) {
    if (w.find(text) != std::string::npos) return true;
  }
  return false;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(RunOutcomeTest, LatencyAboveTheStalenessLimitIsWarnedAboutAndFailsAnExpectation) {
  const RunResult r =
      FiguresOnly("box_press", {"faults.latency_s=0.1"}, {{"input.stale_fraction", -1e300, 0.05}});
  EXPECT_EQ(FigureValue(r.figures, "input.stale_fraction"), 1.0);
  EXPECT_EQ(FigureValue(r.figures, "contact.ticks"), 0.0);
  EXPECT_TRUE(Mentions(r.warnings, "master.stale_after_s = 0.05 s")) << r.warnings.size();
  ASSERT_EQ(r.expectations.size(), 1u);
  EXPECT_FALSE(r.expectations[0].ok);
  EXPECT_EQ(r.expectations[0].reason, "above max");
  EXPECT_FALSE(r.all_expectations_met);
}

TEST(RunOutcomeTest, ARaisedStalenessLimitLetsALateStylusPressTheBox) {
  const RunResult r =
      FiguresOnly("box_press", {"faults.latency_s=0.1", "master.stale_after_s=0.2"});
  EXPECT_GT(FigureValue(r.figures, "contact.ticks"), 100.0);
  EXPECT_GT(FigureValue(r.figures, "feedback.max_force_n"), 0.5);
  // only the first 0.1 s, before the first sample arrives, are stale
  EXPECT_NEAR(FigureValue(r.figures, "input.stale_fraction"), 100.0 / 8500.0, 2e-3);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(RunOutcomeTest, AUdpStylusWithNoSenderIsWarnedAbout) {
  const RunResult r =
      FiguresOnly("free_motion", {"duration_s=0.1", "master.source=udp", "master.udp.port=39871"});
  EXPECT_EQ(FigureValue(r.figures, "udp.received"), 0.0);
  EXPECT_EQ(FigureValue(r.figures, "input.stale_fraction"), 1.0);
  EXPECT_TRUE(Mentions(r.warnings, "master.udp: no datagram arrived on 127.0.0.1:39871"));
  EXPECT_TRUE(Mentions(r.warnings, "100.0 % of the ticks were stale"));
}

TEST(RunOutcomeTest, ARecordedTraceShorterThanTheRunIsWarnedAbout) {
  std::string csv = "t,x,y,z\n";
  for (int k = 0; k < 100; ++k) csv += std::to_string(k * 1e-3) + ",0,0,0\n";
  const std::string trace = testing::WriteTempFile("short_trace.csv", csv);
  const RunResult r =
      FiguresOnly("recorded_replay", {"duration_s=0.5", "master.recorded.file=" + trace});
  EXPECT_TRUE(Mentions(r.warnings, "the trace ends at 0.099 s, before duration_s 0.5 s"));
  EXPECT_TRUE(Mentions(r.warnings, "80.0 % of the ticks were stale"));
}

TEST(RunOutcomeTest, SyntheticPhasesCutOffByTheDurationAreWarnedAbout) {
  const RunResult r = FiguresOnly("box_press", {"duration_s=3"});
  EXPECT_TRUE(Mentions(r.warnings, "duration_s 3 s cuts them off"));
  // the shipped scenario runs its phases to the end
  EXPECT_TRUE(FiguresOnly("box_press", {}).warnings.empty());
}

TEST(RunOutcomeTest, AFigureThatDoesNotApplyIsNotMeasuredAndAnAbsentBoundIsNull) {
  Scenario scenario = LoadScenario(ScenarioPath("free_motion"), {"duration_s=0.5"});
  scenario.expect = {{"contact.first_contact_s", 0.0, 1e300},
                     {"seiko.max_residual_n_m", -1e300, 1e-6},
                     {"tracking.max_m", -1e300, 1.0}};
  RunOptions options;
  options.out_dir = ::testing::TempDir() + "/not_measured";
  options.plots = false;
  const RunResult r = RunScenario(scenario, options);
  ASSERT_EQ(r.expectations.size(), 3u);
  EXPECT_EQ(r.expectations[0].reason, "not measured");  // no contact
  EXPECT_EQ(r.expectations[1].reason, "not measured");  // not a SEIKO run
  EXPECT_TRUE(r.expectations[2].ok);
  EXPECT_FALSE(r.all_expectations_met);
  const std::string summary = Slurp(r.out_dir + "/summary.json");
  EXPECT_EQ(summary.find("1e+300"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"min\": 0,\n      \"max\": null"), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"reason\": \"not measured\""), std::string::npos);
  std::ostringstream screen;
  PrintRunResult(scenario, r, screen);
  EXPECT_NE(screen.str().find("FAIL  contact.first_contact_s = not measured  (min 0, max null)"),
            std::string::npos)
      << screen.str();
  EXPECT_NE(screen.str().find("ok    tracking.max_m = "), std::string::npos);
  EXPECT_EQ(screen.str().find("e+300"), std::string::npos);
}

TEST(RunOutcomeTest, ExpectAcceptsExactlyTheFiguresARunCanWrite) {
  // the configurations that write different sets of figures
  std::set<std::string> written;
  auto add = [&written](const RunResult& r) {
    for (const auto& [name, value] : r.figures) written.insert(name);
  };
  add(FiguresOnly("free_motion", {"duration_s=0.05"}));
  add(FiguresOnly("free_motion", {"duration_s=0.05", "ik.solver=seiko"}));
  add(FiguresOnly("free_motion",
                  {"duration_s=0.05", "master.source=udp", "master.udp.port=39872"}));
  {
    testing::Receiver receiver;
    Scenario scenario = LoadScenario(ScenarioPath("free_motion"), {"duration_s=0.05"});
    RunOptions options;
    options.write_outputs = false;
    options.telemetry_url = receiver.url();
    add(RunScenario(scenario, options));
  }
  if (RenderingAvailable()) {
    RunOptions options;
    options.out_dir = ::testing::TempDir() + "/catalog_render";
    options.plots = false;
    options.render = true;
    add(RunScenario(LoadScenario(ScenarioPath("free_motion"), {"duration_s=0.1"}), options));
  } else {
    for (const std::string name : {"render.frames", "render.fps"}) written.insert(name);
  }
  // the viewer's figures need a window: tests/viewer checks a viewed run writes them
  for (const std::string& name : ViewerSink::FigureNames()) written.insert(name);
  // the bus's need the real arm: tests/app/dynamixel_run_test.cc checks a hardware run writes them
  for (const std::string& name : DeviceSink::FigureNames()) {
    if (name.rfind("dynamixel.", 0) == 0) written.insert(name);
  }
  const std::vector<std::string>& catalog = FigureCatalog();
  EXPECT_EQ(written, std::set<std::string>(catalog.begin(), catalog.end()));

  // and `expect:` takes every one of them, and nothing else
  for (const std::string& name : catalog) {
    const std::string path =
        testing::WriteTempFile("expect.yaml", "expect: {" + name + ": {min: 0}}\n");
    EXPECT_NO_THROW(LoadScenario(path)) << name;
  }
  const std::string bad = testing::WriteTempFile("bad.yaml", "expect: {tracking.nope: {min: 0}}\n");
  EXPECT_THROW(LoadScenario(bad), ScenarioError);
}

}  // namespace
}  // namespace teleop::app
