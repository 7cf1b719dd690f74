#include "app/study/study_plots.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <utility>

#include "app/report/atomic_file.h"
#include "app/report/gnuplot.h"

namespace teleop::app {
namespace {

// ---- the table ----

bool ParseNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(*value);
}

// the text of `key` in `run` (a varied-key column, or the fixed seed and scenario columns)
std::string KeyValue(const ResultsTable& table, const RunRecord& run, const std::string& key) {
  for (std::size_t i = 0; i < table.varied_keys.size(); ++i) {
    if (table.varied_keys[i] == key) return i < run.varied.size() ? run.varied[i] : "";
  }
  if (key == "seed") return run.seed;
  if (key == "scenario") return run.scenario;
  return "";
}

// a run's value of `figure`: none for a run in error, a null or a missing figure
std::optional<double> FigureValue(const RunRecord& run, const std::string& figure) {
  if (run.status == RunStatus::kError) return std::nullopt;
  const NamedFigure* f = run.Find(figure);
  return f != nullptr ? f->value : std::nullopt;
}

// the distinct values of a key, ordered as the header says (numbers by number, else first seen)
struct KeyAxis {
  std::vector<std::string> values;
  std::vector<double> numbers;  ///< aligned with values when numeric
  bool numeric{true};

  std::size_t IndexOf(const std::string& value) const {
    return static_cast<std::size_t>(std::find(values.begin(), values.end(), value) -
                                    values.begin());
  }
};

KeyAxis AxisOf(const ResultsTable& table, const std::string& key) {
  KeyAxis axis;
  for (const RunRecord& run : table.runs) {
    const std::string value = KeyValue(table, run, key);
    if (std::find(axis.values.begin(), axis.values.end(), value) == axis.values.end()) {
      axis.values.push_back(value);
    }
  }
  std::vector<std::pair<double, std::string>> numbered;
  for (const std::string& value : axis.values) {
    double number = 0.0;
    axis.numeric = axis.numeric && ParseNumber(value, &number);
    numbered.emplace_back(number, value);
  }
  if (!axis.numeric) return axis;
  std::stable_sort(numbered.begin(), numbered.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  axis.values.clear();
  for (const auto& [number, value] : numbered) {
    axis.values.push_back(value);
    axis.numbers.push_back(number);
  }
  return axis;
}

// the runs grouped by their values of `keys`, groups in first-seen order, titled "k=v, k=v"
struct RunGroup {
  std::string title;
  std::vector<std::size_t> runs;
};

std::vector<RunGroup> GroupRuns(const ResultsTable& table, const std::vector<std::string>& keys) {
  std::vector<RunGroup> groups;
  std::map<std::vector<std::string>, std::size_t> index;
  for (std::size_t r = 0; r < table.runs.size(); ++r) {
    std::vector<std::string> values;
    for (const std::string& key : keys) values.push_back(KeyValue(table, table.runs[r], key));
    const auto [it, added] = index.emplace(values, groups.size());
    if (added) {
      std::string title;
      for (std::size_t k = 0; k < keys.size(); ++k) {
        title += (k ? ", " : "") + keys[k] + "=" + values[k];
      }
      groups.push_back({title, {}});
    }
    groups[it->second].runs.push_back(r);
  }
  return groups;
}

std::vector<std::string> Without(std::vector<std::string> keys,
                                 const std::vector<std::string>& drop) {
  keys.erase(std::remove_if(keys.begin(), keys.end(),
                            [&drop](const std::string& k) {
                              return std::find(drop.begin(), drop.end(), k) != drop.end();
                            }),
             keys.end());
  return keys;
}

bool Contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

// ---- the three kinds ----

void BuildLines(const ResultsTable& table, const StudyPlot& plot,
                const std::vector<std::string>& keys, StudyPlotData* data) {
  const KeyAxis axis = AxisOf(table, plot.x);
  if (!axis.numeric) data->x_categories = axis.values;
  for (const RunGroup& group : GroupRuns(table, Without(keys, {plot.x}))) {
    PlotLine line{group.title, {}};
    for (const std::size_t r : group.runs) {
      const RunRecord& run = table.runs[r];
      const std::size_t i = axis.IndexOf(KeyValue(table, run, plot.x));
      const double x = axis.numeric ? axis.numbers[i] : static_cast<double>(i);
      line.points.push_back({x, FigureValue(run, plot.figure), run.id});
    }
    std::stable_sort(line.points.begin(), line.points.end(),
                     [](const LinePoint& a, const LinePoint& b) { return a.x < b.x; });
    data->lines.push_back(std::move(line));
  }
}

void BuildFigureLines(const ResultsTable& table, const StudyPlot& plot,
                      const std::vector<std::string>& keys, StudyPlotData* data) {
  std::vector<std::string> by;
  if (!plot.by.empty()) {
    by.push_back(plot.by);
  } else if (!keys.empty()) {
    by.push_back(keys.back());
  }
  for (const RunGroup& group : GroupRuns(table, by)) {
    PlotLine line{group.title, {}};
    for (const std::size_t r : group.runs) {
      const RunRecord& run = table.runs[r];
      const std::optional<double> x = FigureValue(run, plot.x);
      const std::optional<double> value = FigureValue(run, plot.figure);
      line.points.push_back({x.value_or(0.0), x ? value : std::nullopt, run.id});
    }
    data->lines.push_back(std::move(line));
  }
}

void BuildHeatmap(const ResultsTable& table, const StudyPlot& plot,
                  const std::vector<std::string>& keys, StudyPlotData* data) {
  const KeyAxis columns = AxisOf(table, plot.x);
  const KeyAxis rows = AxisOf(table, plot.y);
  data->x_categories = columns.values;
  data->y_categories = rows.values;
  for (const RunGroup& group : GroupRuns(table, Without(keys, {plot.x, plot.y}))) {
    HeatmapPanel panel{group.title, {}};
    panel.cells.assign(rows.values.size(), std::vector<HeatmapCell>(columns.values.size()));
    for (const std::size_t r : group.runs) {
      const RunRecord& run = table.runs[r];
      const std::optional<double> value = FigureValue(run, plot.figure);
      if (!value) continue;
      HeatmapCell& cell = panel.cells[rows.IndexOf(KeyValue(table, run, plot.y))]
                                     [columns.IndexOf(KeyValue(table, run, plot.x))];
      cell.value = cell.value.value_or(0.0) + *value;
      ++cell.runs;
    }
    for (auto& row : panel.cells) {
      for (HeatmapCell& cell : row) {
        if (cell.runs > 1) *cell.value /= cell.runs;
      }
    }
    data->panels.push_back(std::move(panel));
  }
}

// ---- gnuplot ----

// "set xtics ('a' 0, 'b' 1)" for categorical tics
std::string CategoryTics(const char* axis, const std::vector<std::string>& labels) {
  std::string tics = std::string("set ") + axis + "tics (";
  for (std::size_t i = 0; i < labels.size(); ++i) {
    tics += (i ? ", " : "") + GnuplotQuoted(labels[i]) + " " + std::to_string(i);
  }
  return tics + ")\n";
}

std::string CategoryRange(const char* axis, std::size_t count) {
  return std::string("set ") + axis + "range [-0.5:" + GnuplotNumber(count - 0.5) + "]\n";
}

// an empty frame saying why (gnuplot fails on a plot with no point at all)
std::string NoValues(const std::string& what) {
  return "set label 1 " + GnuplotQuoted(what) +
         " at graph 0.5, graph 0.5 center\nset xrange [0:1]\nset yrange [0:1]\n"
         "plot -1 notitle\nunset label 1\n";
}

constexpr const char* kNoValues = "no values: every run ended in error or lacks the figure";

bool HasValue(const PlotLine& line) {
  return std::any_of(line.points.begin(), line.points.end(),
                     [](const LinePoint& p) { return p.value.has_value(); });
}

// gnuplot point types: filled circle, square, triangle up, triangle down, diamond
constexpr std::array<const char*, 5> kMarkers = {"7", "5", "9", "11", "13"};

std::string LineCommands(const StudyPlotData& plot) {
  std::string c;
  c += "set title " + GnuplotQuoted(plot.figure) + " font ',13'\n";
  c += "set xlabel " + GnuplotQuoted(plot.x_label) + "\n";
  c += "set ylabel " + GnuplotQuoted(plot.y_label) + "\n";
  c += "set grid\nset key outside right top\n";
  if (std::none_of(plot.lines.begin(), plot.lines.end(), HasValue)) return c + NoValues(kNoValues);
  std::string plots;
  std::size_t drawn = 0;
  for (std::size_t l = 0; l < plot.lines.size(); ++l) {
    const PlotLine& line = plot.lines[l];
    if (!HasValue(line)) continue;
    const std::string block = "$l" + std::to_string(l);
    c += block + " << EOD\n";
    for (const LinePoint& p : line.points) {
      // a blank line breaks the line: a gap where a run has no value
      c += p.value ? GnuplotNumber(p.x) + " " + GnuplotNumber(*p.value) + "\n" : "\n";
    }
    c += "EOD\n";
    // gnuplot cycles 8 colors: each further 8 lines get the next dash and marker
    const std::size_t group = drawn++ / 8;
    plots += std::string(plots.empty() ? "plot " : ", \\\n  ") + block +
             " using 1:2 with linespoints lw 1.5 pt " +
             std::string(kMarkers[group % kMarkers.size()]) + " ps 1 dt " +
             std::to_string(1 + group % 5) + " " +
             (line.title.empty() ? std::string("notitle") : "title " + GnuplotQuoted(line.title));
  }
  if (!plot.x_categories.empty()) {
    c += CategoryTics("x", plot.x_categories) + CategoryRange("x", plot.x_categories.size());
  } else {
    c += "set offsets graph 0.03, graph 0.03, graph 0.05, graph 0.05\n";
  }
  return c + plots + "\n";
}

std::string HeatmapCommands(const StudyPlotData& plot) {
  std::string c;
  bool any = false;
  double lo = 0.0, hi = 0.0;
  for (std::size_t p = 0; p < plot.panels.size(); ++p) {
    c += "$p" + std::to_string(p) + " << EOD\n";
    const auto& cells = plot.panels[p].cells;
    for (std::size_t row = 0; row < cells.size(); ++row) {
      for (std::size_t column = 0; column < cells[row].size(); ++column) {
        const std::optional<double>& value = cells[row][column].value;
        if (!value) continue;
        lo = any ? std::min(lo, *value) : *value;
        hi = any ? std::max(hi, *value) : *value;
        any = true;
        c +=
            std::to_string(column) + " " + std::to_string(row) + " " + GnuplotNumber(*value) + "\n";
      }
    }
    c += "EOD\n";
  }
  if (lo == hi) {  // one value: a range around it, so the color box can be drawn
    const double pad = lo != 0.0 ? 0.05 * std::fabs(lo) : 1.0;
    lo -= pad;
    hi += pad;
  }
  c += "set xlabel " + GnuplotQuoted(plot.x_label) + "\n";
  c += "set ylabel " + GnuplotQuoted(plot.y_label) + "\n";
  c += CategoryTics("x", plot.x_categories) + CategoryRange("x", plot.x_categories.size());
  c += CategoryTics("y", plot.y_categories) + CategoryRange("y", plot.y_categories.size());
  c += "set tics out nomirror\n";
  // empty cells (no run with a value) show the grey behind the colored ones
  c += "set object 1 rectangle from graph 0, graph 0 to graph 1, graph 1 behind fc rgb '#e0e0e0' "
       "fs solid 1.0 noborder\n";
  c += "set palette defined (0 '#f7fbff', 0.5 '#9ecae1', 1 '#4292c6')\n";
  c += "set cbrange [" + GnuplotNumber(lo) + ":" + GnuplotNumber(hi) + "]\n";
  // a value this close to 0 next to the others (rounding, e.g. 1e-17 J) is printed as 0
  const std::string zero = GnuplotNumber(1e-9 * std::max(std::fabs(lo), std::fabs(hi)));
  if (!any) c += "unset colorbox\n";
  const bool panels = plot.panels.size() > 1 || !plot.panels.front().title.empty();
  // one panel: the color box names the figure (panels: the title does; a label would crowd them)
  if (!panels) c += "set cblabel " + GnuplotQuoted(plot.figure) + "\n";
  if (panels) {
    const std::size_t n = plot.panels.size();
    const auto columns = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
    const std::size_t rows = (n + columns - 1) / columns;
    c += "set multiplot layout " + std::to_string(rows) + "," + std::to_string(columns) +
         " title " + GnuplotQuoted(plot.figure) + " font ',13'\n";
  } else {
    c += "set title " + GnuplotQuoted(plot.figure) + " font ',13'\n";
  }
  for (std::size_t p = 0; p < plot.panels.size(); ++p) {
    const HeatmapPanel& panel = plot.panels[p];
    if (panels) c += "set title " + GnuplotQuoted(panel.title) + "\n";
    const bool has_value = std::any_of(panel.cells.begin(), panel.cells.end(), [](const auto& row) {
      return std::any_of(row.begin(), row.end(),
                         [](const HeatmapCell& cell) { return cell.value.has_value(); });
    });
    if (!has_value) {  // below the fixed y range: an empty frame with its tics
      c += "plot -1 notitle\n";
      continue;
    }
    const std::string block = "$p" + std::to_string(p);
    c += "plot " + block +
         " using 1:2:(0.5):(0.5):3 with boxxy fs solid 1.0 noborder lc palette notitle, \\\n  " +
         block + " using 1:2:(sprintf('%.3g', abs($3) <= " + zero +
         " ? 0 : $3)) with labels notitle\n";
  }
  if (panels) c += "unset multiplot\n";
  return c;
}

std::string Sanitized(const std::string& name) {
  std::string out = name;
  for (char& c : out) {
    const bool plain = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                       c == '_' || c == '.' || c == '-';
    if (!plain) c = '_';
  }
  return out;
}

}  // namespace

std::vector<std::string> StudyPlotKeys(const ResultsTable& results) {
  std::vector<std::string> keys = results.varied_keys;
  for (const char* fixed : {"seed", "scenario"}) {
    if (Contains(keys, fixed)) continue;
    std::set<std::string> values;
    for (const RunRecord& run : results.runs) values.insert(KeyValue(results, run, fixed));
    if (values.size() > 1) keys.emplace_back(fixed);
  }
  return keys;
}

std::string StudyPlotFileName(const StudyPlot& plot) {
  return Sanitized(plot.figure + "_vs_" + plot.x + (plot.y.empty() ? "" : "_" + plot.y)) + ".png";
}

std::vector<StudyPlotData> BuildStudyPlots(const ResultsTable& results,
                                           const std::vector<StudyPlot>& plots) {
  const std::vector<std::string> keys = StudyPlotKeys(results);
  std::string varied;
  for (const std::string& key : keys) varied += (varied.empty() ? "" : ", ") + key;
  if (varied.empty()) varied = "none";
  std::set<std::string> taken;
  std::vector<StudyPlotData> out;
  for (const StudyPlot& plot : plots) {
    StudyPlotData data;
    data.file = StudyPlotFileName(plot);
    const std::string stem = data.file.substr(0, data.file.size() - 4);
    for (int n = 2; !taken.insert(data.file).second; ++n) {
      data.file = stem + "_" + std::to_string(n) + ".png";
    }
    const std::string at = data.file + ": plot " + plot.figure + ": ";
    const bool x_key = Contains(keys, plot.x);
    if (!x_key && !Contains(results.figure_names, plot.x)) {
      throw OutputError(at + "x: " + plot.x + " is neither a varied key (" + varied +
                        ") nor a figure of " + results.path);
    }
    for (const std::string* key : {&plot.y, &plot.by}) {
      if (!key->empty() && !Contains(keys, *key)) {
        throw OutputError(at + *key + " is not a varied key of " + results.path +
                          " (varied: " + varied + ")");
      }
    }
    if (!x_key && !plot.y.empty()) {
      throw OutputError(at + "a heatmap's x must be a varied key, not the figure " + plot.x);
    }
    data.figure = plot.figure;
    data.x_label = plot.x;
    if (!plot.y.empty()) {
      data.kind = StudyPlotKind::kHeatmap;
      data.y_label = plot.y;
      BuildHeatmap(results, plot, keys, &data);
    } else if (x_key) {
      data.kind = StudyPlotKind::kLine;
      data.y_label = plot.figure;
      BuildLines(results, plot, keys, &data);
    } else {
      data.kind = StudyPlotKind::kFigureLine;
      data.y_label = plot.figure;
      BuildFigureLines(results, plot, keys, &data);
    }
    out.push_back(std::move(data));
  }
  return out;
}

std::string StudyPlotScript(const StudyPlotData& plot, const std::string& output_path) {
  std::string s = GnuplotPngTerminal(kStudyPlotWidthPx, kStudyPlotHeightPx);
  s += "set output " + GnuplotQuoted(output_path) + "\n";
  if (plot.kind == StudyPlotKind::kHeatmap) {
    s += plot.panels.empty() ? LineCommands(plot) : HeatmapCommands(plot);
  } else {
    s += LineCommands(plot);
  }
  return s + "unset output\n";
}

void WriteStudyPlots(const ResultsTable& results, const std::vector<StudyPlot>& plots,
                     const std::string& plots_dir, const std::function<bool()>& cancelled) {
  if (plots.empty()) return;
  if (plots_dir.find('\n') != std::string::npos) {
    throw OutputError(plots_dir + ": a path with a newline cannot be passed to gnuplot");
  }
  const std::vector<StudyPlotData> data = BuildStudyPlots(results, plots);
  CreateDirectories(plots_dir);
  // every plot under its partial name first, so a failure leaves no new plot at all
  PartialFiles partials;
  std::vector<std::string> paths;
  for (const StudyPlotData& plot : data) {
    const std::string path = plots_dir + "/" + plot.file;
    if (cancelled && cancelled()) throw PlotsCancelled(path + ": cancelled");
    partials.Add(path + kPartialSuffix);
    RunGnuplot(StudyPlotScript(plot, path + kPartialSuffix), path, cancelled);
    paths.push_back(path);
  }
  RenamePartialsIntoPlace(paths);
  partials.Release();
}

}  // namespace teleop::app
