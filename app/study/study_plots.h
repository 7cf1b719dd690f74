#pragma once
/// The plots of a study: the `plot:` entries (app/study/study.h, StudyPlot) drawn from its results
/// (app/study/results_table.h, a row per run) into the results folder's plots/, by gnuplot like
/// the run plots (app/report/gnuplot.h): PNG, pngcairo, 1200 × 800 px.
///
/// Keys. A plot's x, y and by name varied keys: the table's varied-key columns
/// (ResultsTable::varied_keys), then "seed" and "scenario" (the fixed columns RunRecord::seed and
/// RunRecord::scenario) when they hold two or more distinct values (StudyPlotKeys). A key's value
/// in a run is its text as the override wrote it. A key's values are numeric when every one reads
/// as a finite number (strtod, whole text): then they are ordered by number and, on a line plot's
/// x, drawn at their number; otherwise they are categories in first-seen (run) order, drawn at
/// 0, 1, 2, ... with their texts as tic labels.
///
/// Values. A run's value of a figure is its number in the table. A run whose status is `error`,
/// or whose figure is empty (null) or missing, has none: it is a gap, never a zero. A `failed`
/// run (an expectation not met) is drawn like an `ok` one.
///
/// The three kinds:
/// - Line plot (y empty, x a varied key): the figure (vertical) against x (horizontal), a line
///   per distinct combination of the other varied keys' values, in first-seen order, titled
///   "key=value, key=value" in StudyPlotKeys order (no legend entry when no other key varies).
///   A line's points are its runs ordered by x (runs sharing an x keep run order); a run without
///   a value breaks the line there.
/// - Figure against a figure (y empty, x a figure of the table, not a varied key): the figure
///   against the figure x, a line per value of the varied key `by` (default: the last of
///   StudyPlotKeys; none varies: one line), titled "by=value", in the order above; a line's
///   points are its runs in run order, joined with markers. A run lacking either figure is a gap.
///   In both line kinds gnuplot cycles 8 colors: lines 9–16 are dashed with square markers, the
///   next 8 with another dash and marker, and so on (5 of each).
/// - Heatmap (y set): the figure over x (horizontal, columns) × y (vertical, rows), each key's
///   values in the order above, one colored cell per pair with the value printed in it ("%.3g";
///   a value within 1e-9 × the largest magnitude of 0 is printed as 0, so a rounding residue
///   such as 1e-17 J reads 0); a cell with no run that has a value is left empty (grey). One
///   panel per combination of the other varied keys' values (first-seen order, titled as a line
///   above), in one PNG (a gnuplot multiplot, about square); every panel shares one color range.
///   Runs that fall into one cell of one panel (only when runs repeat a combination of every
///   varied key) are shown as the mean of their values.
///
/// Files: "<figure>_vs_<x>.png" (line plots) or "<figure>_vs_<x>_<y>.png" (heatmaps), every
/// character outside [A-Za-z0-9_.-] replaced by '_'; a name already taken by an earlier entry
/// gets "_2", "_3", ... before ".png". Title: the figure; axis labels: the key (or figure) names;
/// a heatmap's color box is the figure.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "app/study/results_table.h"
#include "app/study/study.h"

namespace teleop::app {

inline constexpr int kStudyPlotWidthPx = 1200;
inline constexpr int kStudyPlotHeightPx = 800;

enum class StudyPlotKind { kLine, kFigureLine, kHeatmap };

/// One point of a line.
struct LinePoint {
  /// Where it is drawn: the key's number (numeric x), its category's index (categorical x), or
  /// the x figure's value; 0 for a gap whose x figure has no value.
  double x{0.0};
  std::optional<double> value;  ///< nullopt: a gap (the line breaks here)
  std::string run_id;
};

struct PlotLine {
  std::string title;              ///< "key=value, ..."; "" when no other key varies
  std::vector<LinePoint> points;  ///< in drawing order
};

struct HeatmapCell {
  std::optional<double> value;  ///< the mean of the cell's runs' values; nullopt: empty cell
  int runs{0};                  ///< how many runs' values the mean is of
};

struct HeatmapPanel {
  std::string title;                            ///< "key=value, ..."; "" when no other key varies
  std::vector<std::vector<HeatmapCell>> cells;  ///< cells[row = y index][column = x index]
};

/// One plot, ready to draw.
struct StudyPlotData {
  StudyPlotKind kind{StudyPlotKind::kLine};
  std::string file;     ///< the PNG's name in plots/
  std::string figure;   ///< the title and the vertical axis (a heatmap's color box)
  std::string x_label;  ///< the x key or figure
  std::string y_label;  ///< heatmap: the y key; lines: the figure
  /// Categorical x (and a heatmap's columns): the tic labels of 0, 1, ...; empty for numeric x
  /// of a line plot and for a figure x.
  std::vector<std::string> x_categories;
  std::vector<std::string> y_categories;  ///< a heatmap's rows, from the bottom
  std::vector<PlotLine> lines;            ///< kLine, kFigureLine
  std::vector<HeatmapPanel> panels;       ///< kHeatmap
};

/// The varied keys of `results`, in the order legends name them (see "Keys" above).
std::vector<std::string> StudyPlotKeys(const ResultsTable& results);

/// "<figure>_vs_<x>[_<y>].png" with characters outside [A-Za-z0-9_.-] replaced by '_' (before
/// the "_2" suffix of a duplicate, which BuildStudyPlots adds).
std::string StudyPlotFileName(const StudyPlot& plot);

/// The data of every plot, in the order of `plots` (pure). Throws OutputError
/// (app/report/atomic_file.h) naming the plot's file if its x is neither a varied key nor a
/// figure of the table, its y or by is not a varied key (StudyPlotKeys), or it is a heatmap
/// against a figure.
std::vector<StudyPlotData> BuildStudyPlots(const ResultsTable& results,
                                           const std::vector<StudyPlot>& plots);

/// The gnuplot script that draws `plot` into `output_path` (pure).
std::string StudyPlotScript(const StudyPlotData& plot, const std::string& output_path);

/// Draws every entry of `plots` into `plots_dir` (created if missing), replacing earlier plots of
/// the same names; nothing when `plots` is empty. Each PNG is drawn as "<file>.partial" and every
/// one renamed into place only when all have been drawn. Throws OutputError, naming the file, if
/// the data cannot be built (BuildStudyPlots), gnuplot is missing (the message names gnuplot) or
/// fails, or a plot cannot be moved into place; no "*.partial" is left behind. `cancelled`
/// (optional) is asked before each plot and every 20 ms while gnuplot draws: once it returns
/// true, PlotsCancelled (app/report/gnuplot.h) is thrown, leaving no new plot.
void WriteStudyPlots(const ResultsTable& results, const std::vector<StudyPlot>& plots,
                     const std::string& plots_dir, const std::function<bool()>& cancelled = {});

}  // namespace teleop::app
