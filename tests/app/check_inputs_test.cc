// teleop check's inputs: a run's summary.json and a study's results.csv
// (app/study/results_table.h).
#include <gtest/gtest.h>

#include <filesystem>

#include "app/study/results_table.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

using testing::WriteTempFile;

// the shape teleop run writes (app/run/scenario_runner.cc), trimmed
constexpr const char* kSummary = R"({
  "scenario": "box_press",
  "version": "0.1.0",
  "commit": "abc",
  "duration_s": 8.5,
  "interrupted": false,
  "ticks": 8500,
  "wall_s": 0.25,
  "feedback": {
    "max_force_n": 3.3,
    "contact_mean_n": null
  },
  "timing": {
    "tick_us_p50": 1.5
  },
  "warnings": ["a warning"],
  "variants": {
    "slow": {
      "ticks": 4250,
      "feedback": {"max_force_n": 2.5}
    }
  },
  "expectations": [
    {"name": "feedback.max_force_n", "value": 3.3, "min": 0.5, "max": null, "ok": true}
  ]
}
)";

std::string Names(const RunRecord& run) {
  std::string names;
  for (const NamedFigure& f : run.figures) names += (names.empty() ? "" : " ") + f.name;
  return names;
}

TEST(CheckInputsTest, SummaryFiguresAreFlattenedIntoDottedNames) {
  const ResultsTable t = ReadResults(WriteTempFile("summary.json", kSummary));
  EXPECT_EQ(t.name, "box_press");
  ASSERT_EQ(t.runs.size(), 1u);
  const RunRecord& run = t.runs[0];
  EXPECT_EQ(run.id, "box_press");
  EXPECT_EQ(run.status, RunStatus::kOk);
  EXPECT_EQ(Names(run),
            "ticks wall_s feedback.max_force_n feedback.contact_mean_n timing.tick_us_p50 "
            "variants.slow.ticks variants.slow.feedback.max_force_n");
  EXPECT_EQ(run.Find("feedback.max_force_n")->value, 3.3);
  EXPECT_FALSE(run.Find("feedback.contact_mean_n")->value.has_value());  // null: not measured
  EXPECT_EQ(run.Find("variants.slow.feedback.max_force_n")->value, 2.5);
  EXPECT_EQ(run.wall_s, 0.25);
  ASSERT_EQ(run.expectations.size(), 1u);
  EXPECT_EQ(run.expectations[0].min, 0.5);
  EXPECT_FALSE(run.expectations[0].max.has_value());
}

TEST(CheckInputsTest, SummaryStatusComesFromExpectationsAndInterruption) {
  std::string failed = kSummary;
  failed.replace(failed.find("\"ok\": true"), 10, "\"ok\": false, \"reason\": \"above max\"");
  const RunRecord run = ReadSummaryJson(WriteTempFile("failed.json", failed)).runs[0];
  EXPECT_EQ(run.status, RunStatus::kFailed);
  EXPECT_EQ(run.message, "feedback.max_force_n = 3.3: above max (min 0.5, max null)");

  std::string interrupted = kSummary;
  interrupted.replace(interrupted.find("\"interrupted\": false"), 20, "\"interrupted\": true");
  EXPECT_EQ(ReadSummaryJson(WriteTempFile("int.json", interrupted)).runs[0].status,
            RunStatus::kError);
}

TEST(CheckInputsTest, BadSummariesNameFileAndLine) {
  const auto error = [](const std::string& name, const std::string& text) {
    try {
      ReadResults(WriteTempFile(name, text));
    } catch (const ResultsError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string path = testing::TestTempDir();
  EXPECT_EQ(error("a.json", "{\"scenario\": \"x\",\n \"ticks\": \"many\"}"),
            path + "/a.json:2: ticks: expected a number or null");
  EXPECT_EQ(error("b.json", "{\"ticks\": 1}"),
            path +
                "/b.json:1: scenario: missing; expected the scenario's name (a summary.json of "
                "teleop run)");
  EXPECT_NE(error("c.json", "{\"scenario\": \"x\",\n\n \"ticks\": [1, }").find("/c.json:3:"),
            std::string::npos);
  EXPECT_NE(error("d.txt", "").find("expected a study's results.csv or a run's summary.json"),
            std::string::npos);
  try {
    ReadResults(path + "/missing.json");
    FAIL();
  } catch (const ResultsError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + "/missing.json: cannot read the file (missing, or not a regular file)");
    EXPECT_EQ(e.exit_code(), kExitBadInput);
  }
}

constexpr const char* kCsv =
    "id,scenario,seed,coupling.k,status,message,feedback.max_force_n,contact.ticks,wall_s\n"
    "k100,box_press,1,100,ok,,3.3,3073,0.2\n"
    "k200,box_press,,200,failed,\"feedback.max_force_n = 4: above max, \"\"really\"\"\",4,,0.3\r\n"
    "k300,box_press,2,300,error,\"MuJoCo:\nunstable\",,,\n";

TEST(CheckInputsTest, ResultsCsvRowsAndColumnsArePositional) {
  std::filesystem::create_directories(testing::TestTempDir() + "/study_a");
  const ResultsTable t = ReadResultsCsv(WriteTempFile("study_a/results.csv", kCsv));
  EXPECT_EQ(t.name, "study_a");
  EXPECT_EQ(t.varied_keys, std::vector<std::string>{"coupling.k"});
  EXPECT_EQ(t.figure_names, (std::vector<std::string>{"feedback.max_force_n", "contact.ticks"}));
  ASSERT_EQ(t.runs.size(), 3u);
  EXPECT_EQ(t.runs[0].seed, "1");
  EXPECT_EQ(t.runs[0].varied, std::vector<std::string>{"100"});
  EXPECT_EQ(t.runs[0].Find("contact.ticks")->value, 3073.0);
  EXPECT_EQ(t.runs[1].status, RunStatus::kFailed);
  EXPECT_EQ(t.runs[1].message, "feedback.max_force_n = 4: above max, \"really\"");
  EXPECT_FALSE(t.runs[1].Find("contact.ticks")->value.has_value());
  EXPECT_EQ(t.runs[1].line, 3);
  EXPECT_EQ(t.runs[2].status, RunStatus::kError);
  EXPECT_EQ(t.runs[2].message, "MuJoCo:\nunstable");
  EXPECT_FALSE(t.runs[2].wall_s.has_value());
}

TEST(CheckInputsTest, ResultsCsvTextReadsBackToTheSameTable) {
  const ResultsTable t = ReadResultsCsv(WriteTempFile("results.csv", kCsv));
  const std::string text = ResultsCsvText(t);
  const ResultsTable back = ReadResultsCsv(WriteTempFile("again.csv", text));
  EXPECT_EQ(ResultsCsvText(back), text);
  EXPECT_EQ(back.runs[1].message, t.runs[1].message);
  EXPECT_EQ(back.runs[2].message, "MuJoCo:\nunstable");
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "id,scenario,seed,coupling.k,status,message,feedback.max_force_n,contact.ticks,wall_s");
}

TEST(CheckInputsTest, ASummaryBecomesAResultsRowWithoutItsWallTimeFigure) {
  const ResultsTable t = ReadSummaryJson(WriteTempFile("summary.json", kSummary));
  const std::string text = ResultsCsvText(t);
  EXPECT_EQ(text.substr(0, text.find('\n')),
            "id,scenario,seed,status,message,ticks,feedback.max_force_n,feedback.contact_mean_n,"
            "timing.tick_us_p50,variants.slow.ticks,variants.slow.feedback.max_force_n,wall_s");
  const ResultsTable back = ReadResultsCsv(WriteTempFile("r.csv", text));
  EXPECT_EQ(back.runs[0].Find("variants.slow.feedback.max_force_n")->value, 2.5);
  EXPECT_EQ(back.runs[0].wall_s, 0.25);
}

TEST(CheckInputsTest, BadResultsCsvNamesFileAndLine) {
  const auto error = [](const std::string& text) {
    try {
      ReadResultsCsv(WriteTempFile("bad.csv", text));
    } catch (const ResultsError& e) {
      const std::string what = e.what();
      return what.substr(what.find("bad.csv"));
    }
    return std::string("no error");
  };
  const std::string header = "id,scenario,seed,status,message,x,wall_s\n";
  EXPECT_EQ(error(""),
            "bad.csv:1: empty file; expected the header id,scenario,seed,...,status,"
            "message,...,wall_s");
  EXPECT_EQ(error("id,seed,status,message,wall_s\n"),
            "bad.csv:1: expected the header id,scenario,seed,<varied keys>,status,message,"
            "<figures>,wall_s (app/study/results_table.h)");
  EXPECT_EQ(error("id,scenario,seed,status,message,x,x,wall_s\n"),
            "bad.csv:1: column 'x' appears twice");
  EXPECT_EQ(error(header + "a,s,,ok,,1\n"),
            "bad.csv:2: 6 fields; expected 7, one per column of "
            "the header");
  EXPECT_EQ(error(header + "a,s,,ok,,1,0\n\na,s,,ok,,1,0\n"), "bad.csv:4: id: 'a' appears twice");
  EXPECT_EQ(error(header + "a,s,,fine,,1,0\n"),
            "bad.csv:2: status: 'fine'; expected ok, failed or error");
  EXPECT_EQ(error(header + "a,s,,ok,,1.5x,0\n"),
            "bad.csv:2: x: '1.5x'; expected a finite number or empty (null)");
  EXPECT_EQ(error(header + "a,s,,ok,,nan,0\n"),
            "bad.csv:2: x: 'nan'; expected a finite number or empty (null)");
  EXPECT_EQ(error(header + "a,s,x1,ok,,1,0\n"),
            "bad.csv:2: seed: 'x1'; expected a decimal integer or empty");
  EXPECT_EQ(error(header + "a,s,,ok,\"open,1,0\n"), "bad.csv:2: a quoted field is not closed");
}

TEST(CheckInputsTest, TimingFiguresAreRecognisedAlsoInVariants) {
  for (const char* name :
       {"wall_s", "real_time_factor", "render.fps", "timing.tick_us_p99", "pacer.late_ticks",
        "variants.slow.wall_s", "variants.slow.timing.tick_us_p50"}) {
    EXPECT_TRUE(IsTimingFigure(name)) << name;
  }
  for (const char* name : {"ticks", "render.frames", "feedback.max_force_n", "contact.wall_s_x",
                           "variants.slow.ticks", "feedback.timing"}) {
    EXPECT_FALSE(IsTimingFigure(name)) << name;
  }
}

}  // namespace
}  // namespace teleop::app
