// The study plots: each kind's data from a small hand-made results table (lines per other key,
// numeric against categorical order, gaps for runs in error, panels, cell means, file names), the
// bad entries refused, and the PNGs gnuplot draws from them, atomically.
#include "app/study/study_plots.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "app/report/atomic_file.h"
#include "app/report/gnuplot.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kForce = "feedback.max_force_n";
constexpr const char* kLag = "filter.lag_s";

// a run with its varied values and kForce (nullopt: null); kLag is 10 × kForce
RunRecord MakeRun(const std::string& id, std::vector<std::string> varied,
                  std::optional<double> force, RunStatus status = RunStatus::kOk) {
  RunRecord run;
  run.id = id;
  run.scenario = "box_press";
  run.varied = std::move(varied);
  run.status = status;
  run.figures = {{kForce, force},
                 {kLag, force ? std::optional<double>(*force * 10) : std::nullopt}};
  return run;
}

ResultsTable Table(std::vector<std::string> keys, std::vector<RunRecord> runs) {
  ResultsTable table;
  table.path = "renders/study/results.csv";
  table.varied_keys = std::move(keys);
  table.figure_names = {kForce, kLag};
  table.runs = std::move(runs);
  return table;
}

StudyPlot Plot(const std::string& x, const std::string& y = "", const std::string& by = "",
               const std::string& figure = kForce) {
  StudyPlot plot;
  plot.figure = figure;
  plot.x = x;
  plot.y = y;
  plot.by = by;
  return plot;
}

StudyPlotData BuildOne(const ResultsTable& table, const StudyPlot& plot) {
  const std::vector<StudyPlotData> built = BuildStudyPlots(table, {plot});
  EXPECT_EQ(built.size(), 1u);
  return built.at(0);
}

// the points of a line as "x:value" ("x:-" for a gap)
std::string Points(const PlotLine& line) {
  std::string text;
  for (const LinePoint& p : line.points) {
    char x[32];
    std::snprintf(x, sizeof(x), "%g", p.x);
    text += (text.empty() ? "" : " ") + std::string(x) + ":";
    if (p.value) {
      char v[32];
      std::snprintf(v, sizeof(v), "%g", *p.value);
      text += v;
    } else {
      text += "-";
    }
  }
  return text;
}

// a row of a panel as "value/runs" per cell ("-" for an empty one)
std::string Row(const std::vector<HeatmapCell>& row) {
  std::string text;
  for (const HeatmapCell& cell : row) {
    char v[48] = "-";
    if (cell.value) std::snprintf(v, sizeof(v), "%g/%d", *cell.value, cell.runs);
    text += (text.empty() ? "" : " ") + std::string(v);
  }
  return text;
}

// a 2 × 3 grid, x = "a" numeric in scrambled order (10 before 2: not sorted as text), b the other
// key; one run in error and one with a null figure
ResultsTable Grid() {
  return Table({"a", "b"}, {MakeRun("0000", {"10", "x"}, 1.0), MakeRun("0001", {"2", "x"}, 2.0),
                            MakeRun("0002", {"1.5", "x"}, 3.0), MakeRun("0003", {"10", "y"}, 4.0),
                            MakeRun("0004", {"2", "y"}, 5.0, RunStatus::kError),
                            MakeRun("0005", {"1.5", "y"}, std::nullopt, RunStatus::kFailed)});
}

TEST(StudyPlots, ALinePerOtherKeyNumericXSortedByNumberErrorsAreGaps) {
  const StudyPlotData plot = BuildOne(Grid(), Plot("a"));
  EXPECT_EQ(plot.kind, StudyPlotKind::kLine);
  EXPECT_EQ(plot.file, "feedback.max_force_n_vs_a.png");
  EXPECT_EQ(plot.figure, kForce);
  EXPECT_EQ(plot.x_label, "a");
  EXPECT_EQ(plot.y_label, kForce);
  EXPECT_TRUE(plot.x_categories.empty());
  ASSERT_EQ(plot.lines.size(), 2u);
  EXPECT_EQ(plot.lines[0].title, "b=x");
  EXPECT_EQ(Points(plot.lines[0]), "1.5:3 2:2 10:1");
  EXPECT_EQ(plot.lines[1].title, "b=y");
  // 0004 ended in error (its 5 is not drawn), 0005 has no value: gaps, not zeros
  EXPECT_EQ(Points(plot.lines[1]), "1.5:- 2:- 10:4");
  EXPECT_EQ(plot.lines[1].points[1].run_id, "0004");
}

TEST(StudyPlots, CategoricalXKeepsFirstSeenOrderAndNoOtherKeyMeansNoLegend) {
  const ResultsTable table = Table(
      {"haptics.reference"}, {MakeRun("0000", {"raw"}, 1.0), MakeRun("0001", {"expected"}, 2.0),
                              MakeRun("0002", {"1"}, 3.0)});
  const StudyPlotData plot = BuildOne(table, Plot("haptics.reference"));
  EXPECT_EQ(plot.x_categories, (std::vector<std::string>{"raw", "expected", "1"}));
  ASSERT_EQ(plot.lines.size(), 1u);
  EXPECT_EQ(plot.lines[0].title, "");
  EXPECT_EQ(Points(plot.lines[0]), "0:1 1:2 2:3");
  const std::string script = StudyPlotScript(plot, "/out/x.png.partial");
  EXPECT_NE(script.find("set xtics ('raw' 0, 'expected' 1, '1' 2)\n"), std::string::npos) << script;
  EXPECT_NE(script.find("set xrange [-0.5:2.5]\n"), std::string::npos) << script;
  EXPECT_NE(script.find(" notitle"), std::string::npos) << script;
  EXPECT_NE(script.find("set output '/out/x.png.partial'\n"), std::string::npos) << script;
}

TEST(StudyPlots, TheScriptBreaksALineAtAGapAndTitlesIt) {
  const std::string script = StudyPlotScript(BuildOne(Grid(), Plot("a")), "out.png.partial");
  EXPECT_NE(script.find("$l0 << EOD\n1.5 3\n2 2\n10 1\nEOD\n"), std::string::npos) << script;
  EXPECT_NE(script.find("$l1 << EOD\n\n\n10 4\nEOD\n"), std::string::npos) << script;
  EXPECT_NE(script.find("title 'b=y'"), std::string::npos) << script;
  EXPECT_NE(script.find("set title 'feedback.max_force_n'"), std::string::npos) << script;
  EXPECT_NE(script.find("set terminal pngcairo noenhanced size 1200,800"), std::string::npos);
}

TEST(StudyPlots, SeedAndScenarioAreKeysWhenTheyVary) {
  ResultsTable table = Table({"a"}, {MakeRun("0000", {"1"}, 1.0), MakeRun("0001", {"1"}, 2.0)});
  table.runs[0].seed = "4";
  table.runs[1].seed = "8";
  EXPECT_EQ(StudyPlotKeys(table), (std::vector<std::string>{"a", "seed"}));
  table.runs[1].scenario = "free_motion";
  EXPECT_EQ(StudyPlotKeys(table), (std::vector<std::string>{"a", "seed", "scenario"}));
  const StudyPlotData plot = BuildOne(table, Plot("seed"));
  ASSERT_EQ(plot.lines.size(), 2u);
  EXPECT_EQ(plot.lines[0].title, "a=1, scenario=box_press");
  EXPECT_EQ(Points(plot.lines[0]), "4:1");
  EXPECT_EQ(plot.lines[1].title, "a=1, scenario=free_motion");
}

TEST(StudyPlots, AFigureAgainstAFigureHasALinePerValueOfByInRunOrder) {
  // min_cutoff × beta; lag = 10 × force here, so x and value are tied
  const ResultsTable table =
      Table({"filter.min_cutoff_hz", "filter.beta"},
            {MakeRun("0000", {"1", "0"}, 3.0), MakeRun("0001", {"1", "0.01"}, 2.0),
             MakeRun("0002", {"2", "0"}, 1.0), MakeRun("0003", {"2", "0.01"}, std::nullopt),
             MakeRun("0004", {"4", "0"}, 5.0), MakeRun("0005", {"4", "0.01"}, 6.0)});
  // by defaults to the last varied key
  const StudyPlotData plot = BuildOne(table, Plot(kLag));
  EXPECT_EQ(plot.kind, StudyPlotKind::kFigureLine);
  EXPECT_EQ(plot.file, "feedback.max_force_n_vs_filter.lag_s.png");
  EXPECT_EQ(plot.x_label, kLag);
  ASSERT_EQ(plot.lines.size(), 2u);
  EXPECT_EQ(plot.lines[0].title, "filter.beta=0");
  EXPECT_EQ(Points(plot.lines[0]), "30:3 10:1 50:5");  // run order, not sorted by x
  EXPECT_EQ(plot.lines[1].title, "filter.beta=0.01");
  EXPECT_EQ(Points(plot.lines[1]), "20:2 0:- 60:6");
  const StudyPlotData by_cutoff = BuildOne(table, Plot(kLag, "", "filter.min_cutoff_hz"));
  ASSERT_EQ(by_cutoff.lines.size(), 3u);
  EXPECT_EQ(by_cutoff.lines[2].title, "filter.min_cutoff_hz=4");
  EXPECT_EQ(Points(by_cutoff.lines[2]), "50:5 60:6");
}

TEST(StudyPlots, AHeatmapHasAPanelPerOtherKeyAndTheMeanOfRunsSharingACell) {
  // x = latency (numeric, written out of order), y = stiffness, a panel per passivity; the last
  // two runs repeat a cell of panel "off"
  const ResultsTable table =
      Table({"faults.latency_s", "haptics.stiffness_n_per_m", "passivity"},
            {MakeRun("0000", {"0.1", "200", "off"}, 1.0), MakeRun("0001", {"0", "200", "off"}, 2.0),
             MakeRun("0002", {"0.1", "400", "off"}, 3.0),
             MakeRun("0003", {"0", "400", "off"}, 9.0, RunStatus::kError),
             MakeRun("0004", {"0.1", "200", "on"}, 5.0), MakeRun("0005", {"0", "400", "on"}, 6.0),
             MakeRun("0006", {"0", "200", "off"}, 4.0),
             MakeRun("0007", {"0", "200", "off"}, std::nullopt)});
  const StudyPlotData plot = BuildOne(table, Plot("faults.latency_s", "haptics.stiffness_n_per_m"));
  EXPECT_EQ(plot.kind, StudyPlotKind::kHeatmap);
  EXPECT_EQ(plot.file, "feedback.max_force_n_vs_faults.latency_s_haptics.stiffness_n_per_m.png");
  EXPECT_EQ(plot.x_label, "faults.latency_s");
  EXPECT_EQ(plot.y_label, "haptics.stiffness_n_per_m");
  EXPECT_EQ(plot.x_categories, (std::vector<std::string>{"0", "0.1"}));
  EXPECT_EQ(plot.y_categories, (std::vector<std::string>{"200", "400"}));
  ASSERT_EQ(plot.panels.size(), 2u);
  EXPECT_EQ(plot.panels[0].title, "passivity=off");
  ASSERT_EQ(plot.panels[0].cells.size(), 2u);
  EXPECT_EQ(Row(plot.panels[0].cells[0]), "3/2 1/1");  // (2 + 4) / 2; the null run left out
  EXPECT_EQ(Row(plot.panels[0].cells[1]), "- 3/1");    // 0003 ended in error: an empty cell
  EXPECT_EQ(plot.panels[1].title, "passivity=on");
  EXPECT_EQ(Row(plot.panels[1].cells[0]), "- 5/1");
  EXPECT_EQ(Row(plot.panels[1].cells[1]), "6/1 -");
  const std::string script = StudyPlotScript(plot, "out.png.partial");
  EXPECT_NE(script.find("$p0 << EOD\n0 0 3\n1 0 1\n1 1 3\nEOD\n"), std::string::npos) << script;
  EXPECT_NE(script.find("set multiplot layout 1,2 title 'feedback.max_force_n'"), std::string::npos)
      << script;
  EXPECT_NE(script.find("set cbrange [1:6]\n"), std::string::npos) << script;
  EXPECT_NE(script.find("set title 'passivity=on'\n"), std::string::npos) << script;
}

TEST(StudyPlots, LinesBeyondTheEightColorsGetTheNextDashAndMarker) {
  // 17 lines (b = 0..16), each with two points: lines 0-7 solid circles, 8-15 dashed squares,
  // 16 the third dash with triangles
  std::vector<RunRecord> runs;
  for (int b = 0; b < 17; ++b) {
    for (const char* a : {"1", "2"}) {
      runs.push_back(MakeRun(std::to_string(runs.size()), {a, std::to_string(b)}, 1.0 + b));
    }
  }
  const std::string script =
      StudyPlotScript(BuildOne(Table({"a", "b"}, runs), Plot("a")), "out.png.partial");
  const auto style = [&](int line) {
    const std::string block = "$l" + std::to_string(line) + " using 1:2 with linespoints";
    const std::size_t at = script.find(block);
    if (at == std::string::npos) return std::string("missing");
    const std::size_t end = script.find(" title", at);
    return script.substr(at + block.size(), end - at - block.size());
  };
  EXPECT_EQ(style(0), " lw 1.5 pt 7 ps 1 dt 1") << script;
  EXPECT_EQ(style(7), " lw 1.5 pt 7 ps 1 dt 1");
  EXPECT_EQ(style(8), " lw 1.5 pt 5 ps 1 dt 2");
  EXPECT_EQ(style(15), " lw 1.5 pt 5 ps 1 dt 2");
  EXPECT_EQ(style(16), " lw 1.5 pt 9 ps 1 dt 3");
}

TEST(StudyPlots, AHeatmapPrintsARoundingResidueAsZero) {
  // energies: 0.4 J and a passive run's 1e-17 J; the label prints as 0 what lies within
  // 1e-9 × 0.4 J of 0 (that product in doubles: 4.0000000000000007e-10)
  const ResultsTable table =
      Table({"x", "y"}, {MakeRun("0000", {"0", "0"}, 0.4), MakeRun("0001", {"1", "0"}, 1e-17)});
  const std::string script = StudyPlotScript(BuildOne(table, Plot("x", "y")), "out.png.partial");
  EXPECT_NE(script.find("(sprintf('%.3g', abs($3) <= 4.0000000000000007e-10 ? 0 : $3))"),
            std::string::npos)
      << script;
}

TEST(StudyPlots, FileNamesAreSanitisedAndDuplicatesNumbered) {
  const ResultsTable table = Table({"mapping.offset m/x"}, {MakeRun("0000", {"[0, 0]"}, 1.0)});
  const std::vector<StudyPlotData> plots = BuildStudyPlots(
      table, {Plot("mapping.offset m/x"), Plot("mapping.offset m/x"), Plot("mapping.offset m/x")});
  ASSERT_EQ(plots.size(), 3u);
  EXPECT_EQ(plots[0].file, "feedback.max_force_n_vs_mapping.offset_m_x.png");
  EXPECT_EQ(plots[1].file, "feedback.max_force_n_vs_mapping.offset_m_x_2.png");
  EXPECT_EQ(plots[2].file, "feedback.max_force_n_vs_mapping.offset_m_x_3.png");
}

std::string BuildError(const ResultsTable& table, const StudyPlot& plot) {
  try {
    BuildStudyPlots(table, {plot});
  } catch (const OutputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(StudyPlots, AnEntryTheResultsCannotDrawIsAnOutputErrorNamingThePlot) {
  EXPECT_EQ(BuildError(Grid(), Plot("c")),
            "feedback.max_force_n_vs_c.png: plot feedback.max_force_n: x: c is neither a varied "
            "key (a, b) nor a figure of renders/study/results.csv");
  EXPECT_EQ(BuildError(Grid(), Plot("a", "c")),
            "feedback.max_force_n_vs_a_c.png: plot feedback.max_force_n: c is not a varied key of "
            "renders/study/results.csv (varied: a, b)");
  EXPECT_EQ(BuildError(Grid(), Plot(kLag, "a")),
            "feedback.max_force_n_vs_filter.lag_s_a.png: plot feedback.max_force_n: a heatmap's x "
            "must be a varied key, not the figure filter.lag_s");
}

bool IsPng(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string bytes(8, '\0');
  in.read(&bytes[0], 8);
  return in.gcount() == 8 && bytes == std::string("\x89PNG\r\n\x1a\n", 8);
}

std::vector<std::string> Files(const std::string& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(StudyPlots, DrawsALinePlotAFigureLineAndAHeatmapAsPngs) {
  const std::string dir = testing::TestTempDir() + "/plots";
  fs::remove_all(dir);
  WriteStudyPlots(Grid(), {Plot("a"), Plot(kLag), Plot("a", "b")}, dir);
  const std::vector<std::string> expected{"feedback.max_force_n_vs_a.png",
                                          "feedback.max_force_n_vs_a_b.png",
                                          "feedback.max_force_n_vs_filter.lag_s.png"};
  EXPECT_EQ(Files(dir), expected);  // and no .partial
  for (const std::string& file : expected) EXPECT_TRUE(IsPng(dir + "/" + file)) << file;
}

TEST(StudyPlots, RunsWithoutAnyValueStillGiveAPlot) {
  const std::string dir = testing::TestTempDir() + "/plots";
  fs::remove_all(dir);
  const ResultsTable table = Table({"a", "b"}, {MakeRun("0000", {"1", "x"}, 1.0, RunStatus::kError),
                                                MakeRun("0001", {"2", "y"}, std::nullopt)});
  WriteStudyPlots(table, {Plot("a"), Plot("a", "b")}, dir);
  EXPECT_EQ(Files(dir), (std::vector<std::string>{"feedback.max_force_n_vs_a.png",
                                                  "feedback.max_force_n_vs_a_b.png"}));
}

// sets PATH for the scope of the object
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& path) : old_(std::getenv("PATH")) {
    setenv("PATH", path.c_str(), 1);
  }
  ~ScopedPath() { setenv("PATH", old_.c_str(), 1); }

 private:
  std::string old_;
};

TEST(StudyPlots, NoGnuplotIsAnOutputErrorNamingItAndLeavesNothing) {
  const std::string dir = testing::TestTempDir() + "/plots";
  fs::remove_all(dir);
  std::string error = "no error";
  {
    const ScopedPath path(testing::TestTempDir());  // a directory without gnuplot
    try {
      WriteStudyPlots(Grid(), {Plot("a")}, dir);
    } catch (const OutputError& e) {
      error = e.what();
    }
  }
  EXPECT_EQ(error.find(dir + "/feedback.max_force_n_vs_a.png: cannot run gnuplot ("), 0u) << error;
  EXPECT_TRUE(Files(dir).empty());
}

TEST(StudyPlots, CancelledLeavesNoNewPlot) {
  const std::string dir = testing::TestTempDir() + "/plots";
  fs::remove_all(dir);
  int asked = 0;
  // not cancelled before the first plot; cancelled while it is drawn or before the second
  EXPECT_THROW(
      WriteStudyPlots(Grid(), {Plot("a"), Plot("a", "b")}, dir, [&asked] { return ++asked > 1; }),
      PlotsCancelled);
  EXPECT_GT(asked, 1);
  EXPECT_TRUE(Files(dir).empty());
}

}  // namespace
}  // namespace teleop::app
