// StudyReportHtml on a results table made by hand: failures first, each run linked to its
// report.html only when that file exists, every figure in its column, the plots inlined as PNG
// data: URIs, the study file's text escaped; a suite lists its scenario files. Sorting in a
// browser: tests/js/browser_check.mjs --kind study.
#include "app/study/study_report.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/report/atomic_file.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/study_report_test_" + name;
  fs::remove_all(dir);
  CreateDirectories(dir);
  return dir;
}

void Write(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

ResultsTable Table() {
  ResultsTable table;
  table.name = "coupling";
  table.varied_keys = {"haptics.stiffness_n_per_m"};
  table.figure_names = {"feedback.max_force_n", "contact.first_contact_s"};
  const auto run = [](const char* id, RunStatus status, const char* k, double f,
                      std::optional<double> c) {
    RunRecord r;
    r.id = id;
    r.scenario = "box_press";
    r.seed = "7";
    r.varied = {k};
    r.status = status;
    r.message = status == RunStatus::kOk ? "" : "why <not>";
    r.figures = {{"feedback.max_force_n", f}, {"contact.first_contact_s", c}};
    r.wall_s = 0.25;
    return r;
  };
  table.runs = {run("0000", RunStatus::kOk, "200", 1.5, 2.0),
                run("0001", RunStatus::kFailed, "400", 3.5, 2.5),
                run("0002", RunStatus::kOk, "800", 2.5, std::nullopt),
                run("0003", RunStatus::kError, "1600", 0.0, std::nullopt)};
  return table;
}

TEST(StudyReportTest, FailuresFirstLinkedRunsPlotsAndTheStudyFile) {
  const std::string root = FreshDir("study");
  CreateDirectories(root + "/runs/0001");
  Write(root + "/runs/0001/report.html", "<!DOCTYPE html>");
  CreateDirectories(root + "/plots");
  Write(root + "/plots/feedback.max_force_n_vs_k.png", std::string("\x89PNG\r\n", 6));
  Write(root + "/study.yaml", "name: coupling\nscenarios: [box_press.yaml] # <b>\n");
  Study study;
  study.name = "coupling";
  study.source_path = root + "/study.yaml";
  const std::string html = StudyReportHtml(study, Table(), root, "2026-01-02 03:04:05 UTC");
  EXPECT_NE(html.find("<h1>Study coupling</h1>"), std::string::npos);
  EXPECT_NE(html.find("4 runs: 2 ok, 1 failed, 1 error."), std::string::npos);
  // error, failed, then the ok runs in run order
  const std::size_t e = html.find("<td>0003</td>");
  const std::size_t f = html.find("<a href=\"runs/0001/report.html\">0001</a>");
  const std::size_t ok0 = html.find("<td>0000</td>");
  const std::size_t ok2 = html.find("<td>0002</td>");
  ASSERT_NE(e, std::string::npos);
  ASSERT_NE(f, std::string::npos);
  ASSERT_NE(ok0, std::string::npos);
  ASSERT_NE(ok2, std::string::npos);
  EXPECT_LT(e, f);
  EXPECT_LT(f, ok0);
  EXPECT_LT(ok0, ok2);
  // only the run with a report.html is linked
  EXPECT_EQ(html.find("href=\"runs/0000/"), std::string::npos);
  EXPECT_NE(html.find("<th>haptics.stiffness_n_per_m</th><th>status</th><th>message"
                      "</th><th>feedback.max_force_n</th><th>contact.first_contact_s</th><th>"
                      "wall_s</th>"),
            std::string::npos);
  EXPECT_NE(
      html.find("<td>400</td><td>failed</td><td>why &lt;not&gt;</td><td "
                "class=\"num\">3.5</td><td class=\"num\">2.5</td><td class=\"num\">0.25</td>"),
      std::string::npos);
  // a figure not measured is an empty cell
  EXPECT_NE(html.find("<td class=\"num\">2.5</td><td class=\"num\"></td>"), std::string::npos);
  EXPECT_NE(html.find("src=\"data:image/png;base64,iVBORw0K\"><figcaption>plots/"
                      "feedback.max_force_n_vs_k.png</figcaption>"),
            std::string::npos);
  EXPECT_NE(html.find("<pre>name: coupling\nscenarios: [box_press.yaml] # &lt;b&gt;\n</pre>"),
            std::string::npos);
  // every run as JSON for the script, in the same order, linked or not, '<' kept out of it
  EXPECT_NE(
      html.find("<script type=\"application/json\" id=\"study-data\">{\"columns\":[\"id\","
                "\"scenario\",\"seed\",\"haptics.stiffness_n_per_m\",\"status\",\"message\","
                "\"feedback.max_force_n\",\"contact.first_contact_s\",\"wall_s\"],\"status\":4,"
                "\"rows\":[[0,\"0003\",\"box_press\",\"7\",\"1600\",\"error\",\"why \\u003cnot>\","
                "\"0\",\"\",\"0.25\"],[1,\"0001\","),
      std::string::npos);
  EXPECT_NE(html.find("report.table = true;"), std::string::npos);
  EXPECT_EQ(html.find("<noscript>"), std::string::npos);
}

TEST(StudyReportTest, ALargeStudyHasItsFirst200RowsAsHtmlAndEveryRunAsJson) {
  const std::string root = FreshDir("large");
  ResultsTable table = Table();
  const RunRecord one = table.runs[0];
  table.runs.clear();
  for (int i = 0; i < 1000; ++i) {
    RunRecord r = one;
    char id[8];
    std::snprintf(id, sizeof(id), "%04d", i);
    r.id = id;
    table.runs.push_back(r);
  }
  Study study;
  study.name = "large";
  const std::string html = StudyReportHtml(study, table, root, "now");
  EXPECT_NE(html.find("<td>0199</td>"), std::string::npos);
  EXPECT_EQ(html.find("<td>0200</td>"), std::string::npos);
  EXPECT_NE(html.find("[0,\"0999\",\"box_press\""), std::string::npos);
  EXPECT_NE(html.find("<noscript><p>The first 200 of 1000 runs; every run is in results.csv."),
            std::string::npos);
}

TEST(StudyReportTest, ASuiteListsItsScenarioFilesAndWritesAtomically) {
  const std::string root = FreshDir("suite");
  Study study;
  study.name = "suite";
  study.scenarios = {"/x/box_press.yaml", "/x/free_motion.yaml"};
  study.set = {{"duration_s=2", "--set "}};
  WriteStudyReport(study, Table(), root);
  std::ifstream in(root + "/report.html");
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("<li><code>/x/free_motion.yaml</code></li>"), std::string::npos);
  EXPECT_NE(html.find("<code> --set duration_s=2</code>"), std::string::npos);
  EXPECT_NE(html.find("The study draws no plots"), std::string::npos);
  EXPECT_FALSE(fs::exists(root + "/report.html.partial"));
}

}  // namespace
}  // namespace teleop::app
