// RunReportHtml / WriteRunReport on a run folder made by hand: the page holds the scenario, the
// expectations and figures of summary.json, the escaped resolved scenario, and with a log the
// charts' data (decimated, every chart named) and Chart.js; without a log a line saying so and
// no Chart.js; SEIKO's charts only with seiko/ columns; a missing column is an OutputError naming
// log.csv; the file appears atomically. Browser behaviour: tests/js/browser_check.mjs.
#include "app/report/html_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/report/atomic_file.h"
#include "app/run/tick_log.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/html_report_test_" + name;
  fs::remove_all(dir);
  CreateDirectories(dir);
  return dir;
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::size_t Count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

const char* kSummary = R"({
  "scenario": "press<test>",
  "version": "0.1.0",
  "commit": "abc",
  "duration_s": 2,
  "interrupted": false,
  "ticks": 2000,
  "tracking": {"rmse_m": 0.0125, "max_m": null},
  "contact": {"first_contact_s": 0.75},
  "warnings": ["a warning & more"],
  "variants": {"stiff": {"tracking": {"rmse_m": 0.02}}},
  "expectations": [
    {"name": "contact.first_contact_s", "value": 0.75, "min": 0.5, "max": null, "ok": true},
    {"name": "tracking.max_m", "value": null, "min": null, "max": 0.1, "ok": false,
     "reason": "not measured"}
  ]
}
)";

std::vector<std::string> Columns(bool seiko) {
  static const SerialChain chain = LoadUrdfChain(DefaultUrdfPath());
  std::vector<std::string> columns = TickLog(chain).columns();
  if (seiko) {
    for (const char* c :
         {"seiko/target_n", "seiko/request_n", "seiko/measured_n", "seiko/residual_n_m"}) {
      columns.push_back(c);
    }
  }
  return columns;
}

// `rows` rows at 1 kHz; in contact for the middle third; ee/x has one spike at row rows/2 + 1
void WriteLog(const std::string& path, const std::vector<std::string>& columns, int rows) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  for (std::size_t c = 0; c < columns.size(); ++c) {
    std::fprintf(f, "%s%s", c ? "," : "", columns[c].c_str());
  }
  std::fprintf(f, "\n");
  for (int i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      double value = 0.01 * std::sin(0.05 * i + static_cast<double>(c));
      if (columns[c] == "t") value = 0.001 * i;
      if (columns[c] == "contact/in") value = (i >= rows / 3 && i < 2 * rows / 3) ? 1.0 : 0.0;
      if (columns[c] == "ee/x" && i == rows / 2 + 1) value = 7.5;
      std::fprintf(f, "%s%.17g", c ? "," : "", value);
    }
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

RunReportSpec Spec(const std::string& dir) {
  RunReportSpec spec;
  spec.run_dir = dir;
  spec.date = "2026-01-02 03:04:05 UTC";
  spec.plot.deadband_m = 0.003;
  spec.plot.max_force_n = 3.3;
  spec.plot.lower_rad = JointVector::Constant(-1.5);
  spec.plot.upper_rad = JointVector::Constant(1.5);
  spec.max_columns = 500;
  return spec;
}

std::string RunDir(const std::string& name) {
  const std::string dir = FreshDir(name);
  Write(dir + "/summary.json", kSummary);
  Write(dir + "/scenario.resolved.yaml", "name: press<test>\nduration_s: 2 # a & b\n");
  return dir;
}

TEST(HtmlReportTest, ShowsTheSummaryExpectationsAndScenarioEscaped) {
  const std::string dir = RunDir("summary");
  WriteLog(dir + "/log.csv", Columns(false), 2000);
  const std::string html = RunReportHtml(Spec(dir));
  EXPECT_NE(html.find("<h1>press&lt;test&gt;</h1>"), std::string::npos);
  EXPECT_NE(html.find("report written 2026-01-02 03:04:05 UTC"), std::string::npos);
  EXPECT_NE(html.find("1 of 2 expectations failed."), std::string::npos);
  EXPECT_NE(html.find("<tr class=\"fail\"><td>FAIL</td><td>tracking.max_m</td><td class=\"num\">"
                      "not measured</td><td class=\"num\">—</td><td class=\"num\">0.1</td><td>"
                      "not measured</td></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr class=\"ok\"><td>ok</td><td>contact.first_contact_s</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<li>a warning &amp; more</li>"), std::string::npos);
  // grouped as summary.json: the top-level numbers as "run", then each group; the variant too
  EXPECT_NE(html.find("<caption>run</caption>\n<tbody>\n<tr><td>ticks</td><td class=\"num\">2000"),
            std::string::npos);
  EXPECT_NE(html.find("<caption>tracking</caption>\n<tbody>\n<tr><td>rmse_m</td><td "
                      "class=\"num\">0.0125</td></tr>\n<tr><td>max_m</td><td class=\"num\">not "
                      "measured</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<h3>Variant stiff</h3>"), std::string::npos);
  EXPECT_NE(html.find("<pre>name: press&lt;test&gt;\nduration_s: 2 # a &amp; b\n</pre>"),
            std::string::npos);
  EXPECT_EQ(html.find("<video"), std::string::npos);
  // the charts: Chart.js inlined once, the data block, and no "</script" inside the data
  EXPECT_EQ(Count(html, "Chart.js v3"), 1u);
  const std::size_t data = html.find("<script type=\"application/json\" id=\"teleop-data\">");
  ASSERT_NE(data, std::string::npos);
  const std::size_t data_end = html.find("</script>", data);
  const std::string json = html.substr(data, data_end - data);
  EXPECT_NE(json.find("\"rows\":2000,\"t\":[0,1.999]"), std::string::npos);
  for (const char* id : {"tracking_x", "tracking_y", "tracking_z", "tracking_error", "force",
                         "joint_waist", "joint_wrist_rotate"}) {
    EXPECT_NE(json.find(std::string("\"id\":\"") + id + "\""), std::string::npos) << id;
  }
  EXPECT_EQ(json.find("seiko"), std::string::npos);
  // the limits as given; in contact rows 666 to 1332, in columns of 4 rows: rows 664 to 1335
  EXPECT_NE(json.find("{\"label\":\"deadband\",\"color\":\"#d55e00\",\"value\":0.003,"),
            std::string::npos);
  EXPECT_NE(json.find("\"value\":-1.5"), std::string::npos);
  EXPECT_NE(json.find("\"contact\":[[0.664,1.335]]"), std::string::npos);
}

TEST(HtmlReportTest, DecimatesALongLogAndKeepsItsPeaks) {
  const std::string dir = RunDir("long");
  WriteLog(dir + "/log.csv", Columns(false), 20000);
  const std::string html = RunReportHtml(Spec(dir));
  const std::size_t at = html.find("\"ee/x\":{\"t\":[");
  ASSERT_NE(at, std::string::npos);
  const std::size_t end = html.find("]", at);
  const std::size_t points = Count(html.substr(at, end - at), ",") + 1;
  EXPECT_LE(points, 2u * 500u);
  EXPECT_GE(points, 250u);
  // the one-row spike of ee/x at t = 10.001 s survives
  const std::size_t v = html.find("\"v\":[", at);
  EXPECT_NE(html.substr(v, html.find("]", v) - v).find(",7.5,"), std::string::npos);
  EXPECT_NE(html.substr(at, end - at).find(",10.001,"), std::string::npos);
}

TEST(HtmlReportTest, WithoutALogSaysSoAndInlinesNoChartJs) {
  const std::string dir = RunDir("nolog");
  Write(dir + "/video.mp4", "not really a video");
  const std::string html = RunReportHtml(Spec(dir));
  EXPECT_NE(html.find("No log was kept for this run"), std::string::npos);
  EXPECT_EQ(html.find("Chart.js"), std::string::npos);
  EXPECT_EQ(html.find("teleop-data"), std::string::npos);
  EXPECT_NE(html.find("window.teleopReport={charts:0,rendered:0,errors:[]}"), std::string::npos);
  EXPECT_NE(html.find("<video controls preload=\"metadata\" src=\"video.mp4\"></video>"),
            std::string::npos);
  EXPECT_LT(html.size(), 20000u);
}

TEST(HtmlReportTest, SeikoColumnsAddSeikosCharts) {
  const std::string dir = RunDir("seiko");
  WriteLog(dir + "/log.csv", Columns(true), 300);
  const std::string html = RunReportHtml(Spec(dir));
  EXPECT_NE(html.find("\"id\":\"seiko_force\""), std::string::npos);
  EXPECT_NE(html.find("\"id\":\"seiko_residual\""), std::string::npos);
  EXPECT_NE(html.find("\"series\":\"seiko/measured_n\""), std::string::npos);
}

TEST(HtmlReportTest, AMissingColumnOrSummaryIsAnOutputErrorNamingTheFile) {
  const std::string dir = RunDir("missing");
  std::vector<std::string> columns = Columns(false);
  columns.erase(std::find(columns.begin(), columns.end(), "feedback_raw/y"));
  WriteLog(dir + "/log.csv", columns, 10);
  try {
    RunReportHtml(Spec(dir));
    FAIL() << "expected OutputError";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/log.csv: no column 'feedback_raw/y'"),
              std::string::npos)
        << e.what();
  }
  fs::remove(dir + "/summary.json");
  EXPECT_THROW(WriteRunReport(Spec(dir)), OutputError);
  EXPECT_FALSE(fs::exists(dir + "/report.html"));
  EXPECT_FALSE(fs::exists(dir + "/report.html.partial"));
  RunReportSpec bad = Spec(dir);
  bad.plot.deadband_m = -1.0;
  EXPECT_THROW(RunReportHtml(bad), std::invalid_argument);
}

TEST(HtmlReportTest, WritesReportHtmlAtomically) {
  const std::string dir = RunDir("write");
  WriteRunReport(Spec(dir));
  EXPECT_TRUE(fs::exists(dir + "/report.html"));
  EXPECT_FALSE(fs::exists(dir + "/report.html.partial"));
  std::ifstream in(dir + "/report.html");
  std::string first;
  std::getline(in, first);
  EXPECT_EQ(first, "<!DOCTYPE html>");
}

}  // namespace
}  // namespace teleop::app
