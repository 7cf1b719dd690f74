// `teleop check` end to end through the command line: exit codes, outputs, --update-baseline.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "tests/support/run_cli.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

using testing::RunTeleop;
using testing::TestTempDir;
using testing::WriteTempFile;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

constexpr const char* kSummary =
    "{\"scenario\": \"box_press\", \"interrupted\": false, \"ticks\": 8500, \"wall_s\": 0.1,\n"
    " \"feedback\": {\"max_force_n\": 3.3, \"final_n\": 0},\n"
    " \"expectations\": [{\"name\": \"feedback.max_force_n\", \"value\": 3.3, \"min\": 0.5,\n"
    "                    \"max\": 3.3, \"ok\": true}]}\n";

TEST(CheckCommandTest, UpdateThenCheckIsCleanAndAChangeExitsOne) {
  const std::string summary = WriteTempFile("summary.json", kSummary);
  const std::string baseline = TestTempDir() + "/box_press.yaml";
  std::filesystem::remove(baseline);
  const auto update = RunTeleop({"check", summary, "--baseline", baseline, "--update-baseline"});
  EXPECT_EQ(update.code, 0) << update.err;
  EXPECT_EQ(Slurp(baseline),
            "# teleop check baseline (app/study/check.h), written by teleop check\n"
            "# --update-baseline from " +
                std::filesystem::path(TestTempDir()).filename().string() +
                "/summary.json\n"
                "runs:\n"
                "  box_press:\n"
                "    ticks: 8500\n"
                "    feedback.max_force_n: 3.3\n"
                "    feedback.final_n: 0\n");
  const auto same = RunTeleop({"check", summary, "--baseline", baseline});
  EXPECT_EQ(same.code, 0) << same.out << same.err;
  EXPECT_NE(same.out.find("3 figures compared"), std::string::npos) << same.out;
}

TEST(CheckCommandTest, ExitCodes) {
  const std::string summary = WriteTempFile("summary.json", kSummary);
  const std::string baseline = WriteTempFile(
      "b.yaml",
      "tolerances:\n  feedback.final_n: {atol: 0.01}\nruns:\n  box_press:\n"
      "    ticks: 8500\n    feedback.max_force_n: 3.3\n    feedback.final_n: 0.005\n");
  EXPECT_EQ(RunTeleop({"check", summary, "--baseline", baseline}).code, 0);
  // --atol does not loosen a figure with its own entry, --rtol loosens the rest
  std::string moved = kSummary;
  moved.replace(moved.find("\"max_force_n\": 3.3"), 18, "\"max_force_n\": 3.31");
  const std::string moved_path = WriteTempFile("moved.json", moved);
  const auto changed = RunTeleop({"check", moved_path, "--baseline", baseline});
  EXPECT_EQ(changed.code, 1);
  EXPECT_NE(changed.out.find("box_press  feedback.max_force_n  3.3       3.31  0.01"),
            std::string::npos)
      << changed.out;
  EXPECT_EQ(RunTeleop({"check", moved_path, "--baseline", baseline, "--rtol", "0.01"}).code, 0);
  // bad input: 2, naming the file
  const auto missing = RunTeleop({"check", summary, "--baseline", TestTempDir() + "/none.yaml"});
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("none.yaml: cannot read the baseline"), std::string::npos);
  const auto bad = RunTeleop({"check",
                              WriteTempFile("bad.json",
                                            "{\"scenario\": \"x\",\n\"t\": "
                                            "true}"),
                              "--baseline", baseline});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("bad.json:2: t: expected a number or null"), std::string::npos) << bad.err;
  EXPECT_EQ(RunTeleop({"check", summary, "--baseline", baseline, "--rtol", "-1"}).code, 2);
  EXPECT_EQ(RunTeleop({"check", summary}).code, 2);  // --baseline is required
  EXPECT_EQ(RunTeleop({"check", summary, "--baseline", baseline, "--update-baseline", "--junit",
                       TestTempDir() + "/j.xml"})
                .code,
            2);
  // a failed expectation is a regression even with unchanged figures
  std::string failed = kSummary;
  failed.replace(failed.find("\"ok\": true"), 10, "\"ok\": false, \"reason\": \"above max\"");
  const auto f = RunTeleop({"check", WriteTempFile("f.json", failed), "--baseline", baseline});
  EXPECT_EQ(f.code, 1);
  EXPECT_NE(f.out.find("box_press: failed: feedback.max_force_n = 3.3: above max"),
            std::string::npos)
      << f.out;
}

TEST(CheckCommandTest, JUnitIsWrittenWhateverTheOutcome) {
  const std::string summary = WriteTempFile("summary.json", kSummary);
  const std::string baseline =
      WriteTempFile("b.yaml", "runs:\n  box_press:\n    ticks: 8000\n    gone: 1\n");
  const std::string junit = TestTempDir() + "/junit.xml";
  const auto r = RunTeleop({"check", summary, "--baseline", baseline, "--junit", junit});
  EXPECT_EQ(r.code, 1);
  const std::string xml = Slurp(junit);
  EXPECT_NE(xml.find("<testsuite name=\"box_press\" tests=\"1\" failures=\"1\" errors=\"0\""),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<failure message=\"ticks: 8000 -&gt; 8500 (difference 500, tolerance "
                     "8e-06)\" type=\"changed figure\">"),
            std::string::npos)
      << xml;
  EXPECT_NE(xml.find("message=\"gone: in the baseline (1), missing from the results\""),
            std::string::npos);
}

TEST(CheckCommandTest, UpdateKeepsTheTolerancesBlock) {
  const std::string summary = WriteTempFile("summary.json", kSummary);
  const std::string baseline = WriteTempFile(
      "b.yaml", "# old\ntolerances:\n  default: {rtol: 1.0e-6}  # kept\nruns:\n  old: {f: 1}\n");
  EXPECT_EQ(RunTeleop({"check", summary, "--baseline", baseline, "--update-baseline"}).code, 0);
  const std::string text = Slurp(baseline);
  EXPECT_NE(text.find("tolerances:\n  default: {rtol: 1.0e-6}  # kept\nruns:\n  box_press:\n"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("old"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(baseline + ".partial"));
  EXPECT_EQ(RunTeleop({"check", summary, "--baseline", baseline}).code, 0);
}

}  // namespace
}  // namespace teleop::app
