// JUnit XML for CI (app/report/junit_writer.h) and the suite teleop check builds from a comparison.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/report/atomic_file.h"
#include "app/report/junit_writer.h"
#include "app/study/check.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

// a minimal well-formedness check: every element opened is closed in order, and the text between
// tags holds no raw '<' or unescaped '&'
bool WellFormed(const std::string& xml) {
  std::vector<std::string> open;
  std::size_t i = xml.find("?>");
  if (xml.rfind("<?xml", 0) != 0 || i == std::string::npos) return false;
  for (i += 2; i < xml.size();) {
    const std::size_t lt = xml.find('<', i);
    const std::string text = xml.substr(i, lt == std::string::npos ? std::string::npos : lt - i);
    for (std::size_t amp = text.find('&'); amp != std::string::npos;
         amp = text.find('&', amp + 1)) {
      const std::size_t semi = text.find(';', amp);
      const std::string entity = text.substr(amp, semi == std::string::npos ? 0 : semi - amp + 1);
      if (entity != "&amp;" && entity != "&lt;" && entity != "&gt;" && entity != "&quot;" &&
          entity != "&apos;") {
        return false;
      }
    }
    if (lt == std::string::npos) break;
    const std::size_t gt = xml.find('>', lt);
    if (gt == std::string::npos) return false;
    std::string tag = xml.substr(lt + 1, gt - lt - 1);
    if (tag.find('<') != std::string::npos) return false;
    if (Count(tag, "\"") % 2 != 0) return false;
    if (tag[0] == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return false;
      open.pop_back();
    } else if (tag.back() != '/') {
      open.push_back(tag.substr(0, tag.find(' ')));
    }
    i = gt + 1;
  }
  return open.empty();
}

TEST(CheckJUnitTest, EscapesEverythingAndCountsCasesOnce) {
  JUnitTestSuite suite;
  suite.name = "study <a & b>";
  suite.timestamp = "2026-12-17T12:00:00";
  suite.cases.push_back({"ok \"run\"", "study", 0.25, {}, std::nullopt});
  suite.cases.push_back({"two failures",
                         "study",
                         0.5,
                         {{"x < 1 & y > 2", "changed figure", "line 1\nline 2 'q'"},
                          {"second", "expectation", std::string("bell\x07here")}},
                         std::nullopt});
  suite.cases.push_back(
      {"broken", "study", 0.0, {}, JUnitProblem{"it threw", "run error", "</x>"}});
  EXPECT_EQ(suite.failures(), 1);
  EXPECT_EQ(suite.errors(), 1);
  const std::string xml = JUnitXml("teleop check", {suite});
  EXPECT_TRUE(WellFormed(xml)) << xml;
  EXPECT_EQ(Count(xml, "<testsuite "), 1);
  EXPECT_EQ(Count(xml, "<testcase "), 3);
  EXPECT_EQ(Count(xml, "<failure "), 2);
  EXPECT_EQ(Count(xml, "<error "), 1);
  EXPECT_NE(xml.find("<testsuites name=\"teleop check\" tests=\"3\" failures=\"1\" errors=\"1\" "
                     "time=\"0.750\">"),
            std::string::npos);
  EXPECT_NE(
      xml.find("<testsuite name=\"study &lt;a &amp; b&gt;\" tests=\"3\" failures=\"1\" "
               "errors=\"1\" skipped=\"0\" time=\"0.750\" timestamp=\"2026-12-17T12:00:00\">"),
      std::string::npos);
  EXPECT_NE(xml.find("<testcase name=\"ok &quot;run&quot;\" classname=\"study\" time=\"0.250\"/>"),
            std::string::npos);
  EXPECT_NE(xml.find("<failure message=\"x &lt; 1 &amp; y &gt; 2\" type=\"changed figure\">line 1\n"
                     "line 2 &apos;q&apos;</failure>"),
            std::string::npos);
  EXPECT_NE(xml.find(">bell?here</failure>"), std::string::npos);  // no control characters
  EXPECT_NE(xml.find(">&lt;/x&gt;</error>"), std::string::npos);
}

TEST(CheckJUnitTest, TimestampHasTheSchemaShape) {
  const std::string t = UtcTimestamp();
  ASSERT_EQ(t.size(), 19u) << t;
  EXPECT_EQ(t[4], '-');
  EXPECT_EQ(t[10], 'T');
  EXPECT_EQ(t[16], ':');
}

TEST(CheckJUnitTest, ACheckReportBecomesATestcasePerRun) {
  ResultsTable t;
  t.path = "s/results.csv";
  t.name = "coupling";
  RunRecord ok{"k1", "box", "", {}, RunStatus::kOk, "", {{"f", 1.0}}, 0.5, {}, 2};
  RunRecord failed{"k2",          "box",        "",  {}, RunStatus::kFailed,
                   "f above max", {{"f", 3.0}}, 0.5, {}, 3};
  RunRecord error{"k3", "box", "", {}, RunStatus::kError, "MuJoCo <unstable>", {}, {}, {}, 4};
  t.runs = {ok, failed, error};
  const Baseline b = ReadBaseline(testing::WriteTempFile(
      "b.yaml", "runs:\n  k1: {f: 1}\n  k2: {f: 2}\n  k3: {f: 1}\n  k4: {f: 1}\n"));
  const JUnitTestSuite suite = CheckJUnitSuite(Compare(t, b, {}), "2026-01-01T00:00:00");
  EXPECT_EQ(suite.name, "coupling");
  ASSERT_EQ(suite.cases.size(), 4u);
  EXPECT_TRUE(suite.cases[0].failures.empty());
  ASSERT_EQ(suite.cases[1].failures.size(), 2u);  // the expectation and the changed figure
  EXPECT_EQ(suite.cases[1].failures[0].type, "expectation");
  EXPECT_EQ(suite.cases[1].failures[1].message, "f: 2 -> 3 (difference 1, tolerance 2e-09)");
  ASSERT_TRUE(suite.cases[2].error.has_value());
  EXPECT_EQ(suite.cases[2].error->message, "MuJoCo <unstable>");
  EXPECT_EQ(suite.cases[3].name, "k4");
  EXPECT_EQ(suite.cases[3].failures[0].type, "changed run");
  EXPECT_EQ(suite.failures(), 2);
  EXPECT_EQ(suite.errors(), 1);
  EXPECT_TRUE(WellFormed(JUnitXml("teleop check", {suite})));
}

TEST(CheckJUnitTest, WrittenAtomically) {
  const std::string path = testing::TestTempDir() + "/out.xml";
  WriteJUnitXml(path, "n", {});
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), JUnitXml("n", {}));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  // a folder that does not exist: OutputError, nothing left behind
  EXPECT_THROW(WriteJUnitXml(testing::TestTempDir() + "/no/such/out.xml", "n", {}), OutputError);
  EXPECT_FALSE(std::filesystem::exists(testing::TestTempDir() + "/no"));
}

}  // namespace
}  // namespace teleop::app
