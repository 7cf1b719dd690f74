// RunScenario's report.html: written last, of what the folder holds (the log's charts, the
// video's link); without a log a report that says so; with report off (--no-report) none, and an
// earlier run's removed. Its page in a browser: tests/js/browser_check.mjs (label browser).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/model/source_tree.h"
#include "app/run/scenario_runner.h"
#include "app/scenario/scenario_loader.h"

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

}  // namespace
}  // namespace teleop::app
