// teleop check's comparison of results with a baseline (app/study/check.h).
#include <gtest/gtest.h>

#include "app/study/check.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

using testing::WriteTempFile;

RunRecord MakeRun(const std::string& id, std::vector<NamedFigure> figures,
                  RunStatus status = RunStatus::kOk) {
  RunRecord run;
  run.id = id;
  run.scenario = id;
  run.figures = std::move(figures);
  run.status = status;
  return run;
}

ResultsTable Table(std::vector<RunRecord> runs) {
  ResultsTable t;
  t.path = "study/results.csv";
  t.name = "study";
  t.runs = std::move(runs);
  return t;
}

Baseline ReadText(const std::string& text) {
  return ReadBaseline(WriteTempFile("baseline.yaml", text));
}

constexpr const char* kBaseline =
    "runs:\n"
    "  a:\n"
    "    f: 100\n"
    "    g: null\n"
    "    h: 0\n";

std::vector<ChangeKind> Kinds(const CheckReport& report) {
  std::vector<ChangeKind> kinds;
  for (const RunComparison& run : report.runs) {
    for (const FigureChange& c : run.changes) kinds.push_back(c.kind);
  }
  return kinds;
}

TEST(CheckCompareTest, WithinTheBandIsNoChangeOutsideIsOne) {
  const Baseline b = ReadText(kBaseline);
  // default tolerance: 1e-12 + 1e-9 * 100 = 1.00000000001e-7
  const ResultsTable same = Table({MakeRun("a", {{"f", 100 + 0.9e-7}, {"g", {}}, {"h", 1e-12}})});
  const CheckReport ok = Compare(same, b, {});
  EXPECT_FALSE(ok.Regressed());
  EXPECT_EQ(ok.figures_compared, 3);
  const ResultsTable moved = Table({MakeRun("a", {{"f", 100 + 1.1e-7}, {"g", {}}, {"h", 2e-12}})});
  const CheckReport changed = Compare(moved, b, {});
  EXPECT_TRUE(changed.Regressed());
  EXPECT_EQ(Kinds(changed), (std::vector<ChangeKind>{ChangeKind::kOutsideTolerance,
                                                     ChangeKind::kOutsideTolerance}));
  EXPECT_EQ(changed.runs[0].changes[0].figure, "f");
  EXPECT_EQ(changed.runs[0].changes[1].figure, "h");
}

TEST(CheckCompareTest, NullAgainstANumberIsAChangeBothWays) {
  const Baseline b = ReadText(kBaseline);
  const ResultsTable t1 = Table({MakeRun("a", {{"f", {}}, {"g", 1.0}, {"h", 0.0}})});
  const CheckReport r = Compare(t1, b, {});
  EXPECT_EQ(Kinds(r),
            (std::vector<ChangeKind>{ChangeKind::kNullChanged, ChangeKind::kNullChanged}));
  EXPECT_EQ(r.runs[0].changes[0].Describe(), "f: 100 -> null (null means not measured)");
}

TEST(CheckCompareTest, FiguresAndRunsThatAppearOrDisappearAreChanges) {
  const Baseline b = ReadText(std::string(kBaseline) + "  gone:\n    f: 1\n");
  const ResultsTable t2 =
      Table({MakeRun("a", {{"f", 100.0}, {"g", {}}, {"new", 1.0}}), MakeRun("fresh", {})});
  const CheckReport r = Compare(t2, b, {});
  EXPECT_EQ(Kinds(r),
            (std::vector<ChangeKind>{ChangeKind::kFigureAppeared, ChangeKind::kFigureDisappeared,
                                     ChangeKind::kRunAppeared, ChangeKind::kRunDisappeared}));
  EXPECT_EQ(r.changes, 4);
  ASSERT_EQ(r.runs.size(), 3u);
  EXPECT_EQ(r.runs[2].id, "gone");
  EXPECT_EQ(r.runs[2].run, nullptr);
}

TEST(CheckCompareTest, TimingFiguresAreNeverCompared) {
  const Baseline b = ReadText("runs:\n  a:\n    f: 1\n    wall_s: 5\n");
  const ResultsTable t =
      Table({MakeRun("a", {{"f", 1.0}, {"real_time_factor", 3.0}, {"timing.tick_us_p50", 2.0}})});
  const CheckReport r = Compare(t, b, {});
  EXPECT_FALSE(r.Regressed()) << CheckReportText(r);
  EXPECT_EQ(r.figures_compared, 1);
}

TEST(CheckCompareTest, PerFigureTolerancesOverrideTheDefaultAndTheCommandLine) {
  const Baseline b = ReadText(
      "tolerances:\n"
      "  default: {rtol: 1.0e-3}\n"
      "  tracking.*: {atol: 0.5}\n"
      "  tracking.max_m: {rtol: 0, atol: 0}\n"
      "runs: {}\n");
  const Tolerance d = ToleranceFor(b, {}, "f");
  EXPECT_EQ(d.rtol, 1e-3);
  EXPECT_EQ(d.atol, kDefaultAtol);
  const Tolerance prefix = ToleranceFor(b, {}, "tracking.rmse_m");
  EXPECT_EQ(prefix.rtol, 1e-3);  // the default's
  EXPECT_EQ(prefix.atol, 0.5);
  const Tolerance exact = ToleranceFor(b, {}, "tracking.max_m");
  EXPECT_EQ(exact.rtol, 0.0);
  EXPECT_EQ(exact.atol, 0.0);
  EXPECT_EQ(ToleranceFor(b, {}, "trackingx").atol, kDefaultAtol);  // "tracking.*" needs the dot
  // --rtol/--atol replace the default, not a figure's own entry
  const Tolerance cli = ToleranceFor(b, {0.1, 0.2}, "f");
  EXPECT_EQ(cli.rtol, 0.1);
  EXPECT_EQ(cli.atol, 0.2);
  EXPECT_EQ(ToleranceFor(b, {0.1, 0.2}, "tracking.max_m").atol, 0.0);
  EXPECT_EQ(ToleranceFor(b, {0.1, 0.2}, "tracking.rmse_m").rtol, 0.1);

  const Baseline loose = ReadText("tolerances:\n  f: {atol: 1}\nruns:\n  a:\n    f: 10\n");
  const ResultsTable t3 = Table({MakeRun("a", {{"f", 10.9}})});
  EXPECT_FALSE(Compare(t3, loose, {}).Regressed());
  const ResultsTable t4 = Table({MakeRun("a", {{"f", 11.1}})});
  EXPECT_TRUE(Compare(t4, loose, {}).Regressed());
}

TEST(CheckCompareTest, FailedOrErrorRunsRegressEvenWhenTheirFiguresMatch) {
  const Baseline b = ReadText(kBaseline);
  RunRecord failed = MakeRun("a", {{"f", 100.0}, {"g", {}}, {"h", 0.0}}, RunStatus::kFailed);
  failed.message = "h above max";
  const ResultsTable t5 = Table({failed});
  const CheckReport r = Compare(t5, b, {});
  EXPECT_TRUE(r.Regressed());
  EXPECT_EQ(r.changes, 0);
  EXPECT_EQ(r.failed_runs, 1);
  // a run in error measured nothing: its figures are not compared
  const ResultsTable t6 = Table({MakeRun("a", {}, RunStatus::kError)});
  const CheckReport e = Compare(t6, b, {});
  EXPECT_EQ(e.changes, 0);
  EXPECT_EQ(e.error_runs, 1);
  EXPECT_TRUE(e.Regressed());
}

TEST(CheckCompareTest, TheTableListsEveryChangeAligned) {
  const Baseline b = ReadText(std::string(kBaseline) + "  gone:\n    f: 1\n");
  RunRecord failed = MakeRun("a", {{"f", 100.5}, {"g", 2.0}, {"h", 0.0}}, RunStatus::kFailed);
  failed.message = "f above max";
  const ResultsTable t7 = Table({failed});
  const CheckReport r = Compare(t7, b, {});
  const std::string text = CheckReportText(r);
  EXPECT_EQ(text,
            "run   figure  baseline  now       difference   tolerance\n"
            "a     f       100       100.5     0.5          1e-07\n"
            "a     g       null      2         -            -\n"
            "gone  (run)   present   (absent)  missing run  -\n"
            "a: failed: f above max\n"
            "teleop check: 1 run, 3 figures compared with " +
                b.path + ": 3 changes, 1 failed, 0 in error\n");
  const ResultsTable t8 = Table({MakeRun("a", {{"f", 100.0}, {"g", {}}, {"h", 0.0}})});
  const CheckReport same = Compare(t8, ReadText(kBaseline), {});
  EXPECT_EQ(CheckReportText(same),
            "teleop check: 1 run, 3 figures compared with " + b.path + ": no changes\n");
}

TEST(CheckCompareTest, UpdatedBaselineKeepsTolerancesAndDropsTimingFigures) {
  const std::string old_text =
      "# notes\n"
      "tolerances:\n"
      "  # why: solver residuals\n"
      "  seiko.max_residual_n_m: {atol: 1.0e-7}\n"
      "\n"
      "runs:\n"
      "  a:\n"
      "    f: 1\n";
  const Baseline old_baseline = ReadText(old_text);
  EXPECT_EQ(old_baseline.tolerances_text,
            "tolerances:\n  # why: solver residuals\n  seiko.max_residual_n_m: {atol: 1.0e-7}\n");
  const ResultsTable t = Table({MakeRun("a", {{"f", 0.1 + 0.2}, {"wall_s", 1.0}, {"g", {}}}),
                                MakeRun("odd: id", {{"x", -2.5}})});
  const std::string text = BaselineYaml(t, old_baseline.tolerances_text);
  EXPECT_EQ(text,
            "# teleop check baseline (app/study/check.h), written by teleop check\n"
            "# --update-baseline from study/results.csv\n"
            "tolerances:\n  # why: solver residuals\n  seiko.max_residual_n_m: {atol: 1.0e-7}\n"
            "runs:\n"
            "  a:\n"
            "    f: 0.30000000000000004\n"
            "    g: null\n"
            "  \"odd: id\":\n"
            "    x: -2.5\n");
  const Baseline back = ReadText(text);
  EXPECT_FALSE(Compare(t, back, {0.0, 0.0}).Regressed());  // exact round trip
  EXPECT_EQ(back.rules.size(), 1u);
}

TEST(CheckCompareTest, BadBaselinesNameFileLineAndKey) {
  const auto error = [](const std::string& text) {
    try {
      ReadText(text);
    } catch (const BaselineError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.exit_code(), kExitBadInput);
      return what.substr(what.find("baseline.yaml"));
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("tolerances: {}\n"),
            "baseline.yaml:1: runs: missing; expected a map of run ids to their figures");
  EXPECT_EQ(error("runs:\n  a:\n    f: fast\n"),
            "baseline.yaml:3: runs.a.f: expected a finite number or null");
  EXPECT_EQ(error("runs:\n  a:\n    f: 1\n    f: 2\n"), "baseline.yaml:4: runs.a.f: appears twice");
  EXPECT_EQ(error("runs:\n  a:\n    feedback:\n      max_force_n: 1\n"),
            "baseline.yaml:4: runs.a.feedback: expected a number or null (figures are dotted "
            "names, not nested)");
  EXPECT_EQ(error("tolerances:\n  f: {rtol: -1}\nruns: {}\n"),
            "baseline.yaml:2: tolerances.f.rtol: expected a number >= 0");
  EXPECT_EQ(error("tolerances:\n  f: {rtoll: 1}\nruns: {}\n"),
            "baseline.yaml:2: tolerances.f.rtoll: unknown key; expected rtol or atol");
  EXPECT_EQ(error("runs: {}\nexpect: 1\n"),
            "baseline.yaml:2: expect: unknown key; expected runs or tolerances");
  EXPECT_NE(error("runs: [\n").find("baseline.yaml:"), std::string::npos);
  try {
    ReadBaseline(testing::TestTempDir() + "/none.yaml");
    FAIL();
  } catch (const BaselineError& e) {
    EXPECT_NE(std::string(e.what()).find("none.yaml: cannot read the baseline"), std::string::npos);
  }
}

}  // namespace
}  // namespace teleop::app
