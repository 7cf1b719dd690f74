// RunScenario's report.html: written last, of what the folder holds (the log's charts, the
// video's link); without a log a report that says so; with report off (--no-report) none, and an
// earlier run's removed. `teleop sweep` writes the study's and its runs' reports, none with
// --no-report. The pages in a browser: tests/js/browser_check.mjs (label browser).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/model/source_tree.h"
#include "app/run/scenario_runner.h"
#include "app/scenario/scenario_loader.h"
#include "tests/support/child_teleop.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

RunResult RunSeikoPress(const std::string& out, bool log, bool report) {
  const Scenario scenario =
      LoadScenario(SourceTreeRoot() + "/scenarios/seiko_press.yaml", {"duration_s=0.3"});
  RunOptions options;
  options.out_dir = out;
  options.plots = false;
  options.write_log = log;
  options.report = report;
  return RunScenario(scenario, options);
}

TEST(RunReportTest, ARunWritesItsReportAndANoReportRunRemovesAnEarlierOne) {
  const std::string out = ::testing::TempDir() + "/run_report_each";
  fs::remove_all(out);
  RunSeikoPress(out, true, true);
  const std::string html = Slurp(out + "/report.html");
  EXPECT_NE(html.find("<h1>seiko_press</h1>"), std::string::npos);
  EXPECT_NE(html.find("\"rows\":300,"), std::string::npos);
  EXPECT_NE(html.find("\"id\":\"seiko_residual\""), std::string::npos);
  EXPECT_NE(html.find("Chart.js v3"), std::string::npos);
  EXPECT_FALSE(fs::exists(out + "/report.html.partial"));

  // a study keeping summaries: the report says no log was kept, and inlines no Chart.js
  RunSeikoPress(out, false, true);
  const std::string no_log = Slurp(out + "/report.html");
  EXPECT_NE(no_log.find("No log was kept for this run"), std::string::npos);
  EXPECT_EQ(no_log.find("Chart.js"), std::string::npos);

  RunSeikoPress(out, true, false);
  EXPECT_FALSE(fs::exists(out + "/report.html"));
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
}

TEST(RunReportTest, ASweepWritesTheStudysAndItsRunsReportsAndNoneWithNoReport) {
  const std::string dir = ::testing::TempDir() + "/run_report_sweep";
  fs::remove_all(dir);
  const std::vector<std::string> sweep = {
      "sweep",  SourceTreeRoot() + "/scenarios/free_motion.yaml",
      "--grid", "seed=1,2",
      "--set",  "duration_s=0.2",
      "--jobs", "2",
      "--out",  dir + "/study",
      "--quiet"};
  const testing::ChildResult with = testing::RunTeleopBinary(sweep, dir + "/with");
  ASSERT_LE(with.code, 1) << with.err;
  const std::string html = Slurp(dir + "/study/report.html");
  EXPECT_NE(html.find("<h1>Study free_motion</h1>"), std::string::npos);
  EXPECT_NE(html.find("<a href=\"runs/0001/report.html\">0001</a>"), std::string::npos);
  EXPECT_NE(Slurp(dir + "/study/runs/0001/report.html").find("No log was kept"), std::string::npos);

  std::vector<std::string> without = sweep;
  without.push_back("--no-report");
  ASSERT_LE(testing::RunTeleopBinary(without, dir + "/without").code, 1);
  EXPECT_FALSE(fs::exists(dir + "/study/report.html"));
  EXPECT_FALSE(fs::exists(dir + "/study/runs/0000/report.html"));
  EXPECT_FALSE(fs::exists(dir + "/study/runs/0001/report.html"));
  EXPECT_TRUE(fs::exists(dir + "/study/results.csv"));
}

}  // namespace
}  // namespace teleop::app
