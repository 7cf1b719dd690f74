#include "app/report/html_report.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "app/build_info.h"
#include "app/report/atomic_file.h"
#include "app/report/markup_escape.h"
#include "app/report/report_assets.h"
#include "app/report/series_decimation.h"
#include "core/types.h"

namespace teleop::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw OutputError(path + ": cannot open for the report");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool Exists(const std::string& path) {
  std::ifstream in(path);
  return static_cast<bool>(in);
}

// a number for the page's JSON: compact (6 significant digits are below a pixel of any chart),
// null for NaN and infinities, which JSON lacks
void AppendChartNumber(double value, std::string* out) {
  if (!std::isfinite(value)) {
    *out += "null";
    return;
  }
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  *out += text;
}

// a time: microseconds are kept whatever the run's length (6 significant digits are not enough
// past 10 s at 1 kHz)
void AppendTime(double t, std::string* out) {
  if (!std::isfinite(t)) {
    *out += "null";
    return;
  }
  char text[40];
  int n = std::snprintf(text, sizeof(text), "%.6f", t);
  while (n > 1 && text[n - 1] == '0') --n;
  if (n > 1 && text[n - 1] == '.') --n;
  out->append(text, static_cast<std::size_t>(n));
}

// a JSON string; '<' as \u003c so that no "</script" can end the data block early
void AppendJsonString(const std::string& text, std::string* out) {
  *out += '"';
  for (const char c : text) {
    switch (c) {
      case '"':
        *out += "\\\"";
        break;
      case '\\':
        *out += "\\\\";
        break;
      case '\n':
        *out += "\\n";
        break;
      case '\r':
        *out += "\\r";
        break;
      case '\t':
        *out += "\\t";
        break;
      case '<':
        *out += "\\u003c";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char esc[8];
          std::snprintf(esc, sizeof(esc), "\\u%04x", c);
          *out += esc;
        } else {
          *out += c;
        }
    }
  }
  *out += '"';
}

// ---- the log: one streaming pass, every plotted series decimated --------------------------

// what a plotted series is computed from: one column, or the norm of three (a difference of two
// triples when `minus` is set)
struct SeriesSource {
  std::string key;  // the name in the page's data
  std::vector<int> plus;
  std::vector<int> minus;
};

struct LogSeries {
  std::string key;
  std::vector<SeriesDecimator::Point> points;
};

struct LogData {
  std::size_t rows{0};
  double t_first{kNaN}, t_last{kNaN};
  std::vector<std::string> joints;
  bool seiko{false};
  std::vector<LogSeries> series;
  std::vector<std::pair<double, double>> contact;
};

std::vector<std::string> SplitHeader(const std::string& line) {
  std::vector<std::string> names;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    std::string name = line.substr(start, comma == std::string::npos ? comma : comma - start);
    while (!name.empty() && (name.back() == '\r' || name.back() == ' ')) name.pop_back();
    while (!name.empty() && name.front() == ' ') name.erase(0, 1);
    names.push_back(name);
    if (comma == std::string::npos) return names;
    start = comma + 1;
  }
}

class ColumnIndex {
 public:
  ColumnIndex(std::string path, std::vector<std::string> names)
      : path_(std::move(path)), names_(std::move(names)) {}
  int Find(const std::string& name) const {
    for (std::size_t i = 0; i < names_.size(); ++i) {
      if (names_[i] == name) return static_cast<int>(i);
    }
    return -1;
  }
  /// Throws OutputError listing every name the header lacks.
  void Require(const std::vector<std::string>& required) const {
    std::string missing;
    for (const std::string& name : required) {
      if (Find(name) < 0) missing += (missing.empty() ? "'" : ", '") + name + "'";
    }
    if (!missing.empty()) {
      throw OutputError(path_ + ": no column " + missing +
                        " in the header; expected log.csv as `teleop run` writes it");
    }
  }
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::string path_;
  std::vector<std::string> names_;
};

std::vector<int> Triple(const ColumnIndex& index, const std::string& group) {
  return {index.Find(group + "/x"), index.Find(group + "/y"), index.Find(group + "/z")};
}

// the series the charts plot, by the names run_report.js knows
std::vector<SeriesSource> PlottedSeries(const ColumnIndex& index, const LogData& log) {
  std::vector<SeriesSource> series;
  for (const char* group : {"target", "expected", "ee"}) {
    for (const char* axis : {"/x", "/y", "/z"}) {
      const std::string name = group + std::string(axis);
      series.push_back({name, {index.Find(name)}, {}});
    }
  }
  series.push_back({"|target-ee|", Triple(index, "target"), Triple(index, "ee")});
  series.push_back({"|expected-ee|", Triple(index, "expected"), Triple(index, "ee")});
  series.push_back({"|contact|",
                    {index.Find("contact/fx"), index.Find("contact/fy"), index.Find("contact/fz")},
                    {}});
  series.push_back({"|feedback|", Triple(index, "feedback"), {}});
  series.push_back({"|feedback_raw|", Triple(index, "feedback_raw"), {}});
  for (const std::string& joint : log.joints) {
    series.push_back({"q/" + joint, {index.Find("q/" + joint)}, {}});
    series.push_back({"q_cmd/" + joint, {index.Find("q_cmd/" + joint)}, {}});
  }
  if (log.seiko) {
    for (const char* name :
         {"seiko/target_n", "seiko/request_n", "seiko/measured_n", "seiko/residual_n_m"}) {
      series.push_back({name, {index.Find(name)}, {}});
    }
  }
  return series;
}

// the fields of one CSV row at `wanted` (sorted, unique) parsed into `values` (aligned with it)
bool ParseRow(const std::string& line, const std::vector<int>& wanted,
              std::vector<double>* values) {
  const char* p = line.data();
  const char* const end = p + line.size();
  int column = 0;
  std::size_t next = 0;
  while (next < wanted.size()) {
    const char* field_end = p;
    while (field_end < end && *field_end != ',') ++field_end;
    if (column == wanted[next]) {
      const char* q = p;
      while (q < field_end && *q == ' ') ++q;
      double value = kNaN;
      const auto [ptr, ec] = std::from_chars(q, field_end, value);
      if (ec != std::errc() || ptr == q) value = kNaN;
      (*values)[next++] = value;
    }
    if (field_end == end) break;
    p = field_end + 1;
    ++column;
  }
  return next == wanted.size();
}

LogData ReadLog(const std::string& path, std::size_t max_columns) {
  std::ifstream in(path);
  if (!in) throw OutputError(path + ": cannot open for the report");
  std::string line;
  if (!std::getline(in, line)) {
    throw OutputError(path + ": no header row; expected the log.csv columns (t, ee/x, ...)");
  }
  const ColumnIndex index(path, SplitHeader(line));
  LogData log;
  for (const std::string& name : index.names()) {
    if (name.rfind("q/", 0) == 0) log.joints.push_back(name.substr(2));
    if (name.rfind("seiko/", 0) == 0) log.seiko = true;
  }
  if (log.joints.size() != static_cast<std::size_t>(kNumArmJoints)) {
    throw OutputError(path + ": " + std::to_string(log.joints.size()) +
                      " q/<joint> columns; expected " + std::to_string(kNumArmJoints));
  }
  std::vector<std::string> required{"t", "contact/in", "contact/fx", "contact/fy", "contact/fz"};
  for (const char* group : {"target", "expected", "ee", "feedback", "feedback_raw"}) {
    for (const char* axis : {"/x", "/y", "/z"}) required.push_back(group + std::string(axis));
  }
  for (const std::string& joint : log.joints) {
    required.push_back("q/" + joint);
    required.push_back("q_cmd/" + joint);
  }
  if (log.seiko) {
    for (const char* name :
         {"seiko/target_n", "seiko/request_n", "seiko/measured_n", "seiko/residual_n_m"}) {
      required.push_back(name);
    }
  }
  index.Require(required);

  const std::vector<SeriesSource> sources = PlottedSeries(index, log);
  // the columns a row is parsed at, and each source's slots among them
  std::vector<int> wanted{index.Find("t"), index.Find("contact/in")};
  for (const SeriesSource& s : sources) {
    wanted.insert(wanted.end(), s.plus.begin(), s.plus.end());
    wanted.insert(wanted.end(), s.minus.begin(), s.minus.end());
  }
  std::sort(wanted.begin(), wanted.end());
  wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
  const auto slot = [&wanted](int column) {
    return static_cast<std::size_t>(std::lower_bound(wanted.begin(), wanted.end(), column) -
                                    wanted.begin());
  };
  struct Slots {
    std::vector<std::size_t> plus, minus;
  };
  std::vector<Slots> slots;
  for (const SeriesSource& s : sources) {
    Slots sl;
    for (int c : s.plus) sl.plus.push_back(slot(c));
    for (int c : s.minus) sl.minus.push_back(slot(c));
    slots.push_back(sl);
  }
  const std::size_t t_slot = slot(index.Find("t"));
  const std::size_t in_slot = slot(index.Find("contact/in"));

  std::vector<SeriesDecimator> decimators(sources.size(), SeriesDecimator(max_columns));
  SeriesDecimator contact(max_columns);
  std::vector<double> values(wanted.size());
  long line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line == "\r") continue;
    if (!ParseRow(line, wanted, &values)) {
      throw OutputError(path + ":" + std::to_string(line_number) + ": fewer fields than the " +
                        std::to_string(index.names().size()) + " columns of the header");
    }
    const double t = values[t_slot];
    if (log.rows == 0) log.t_first = t;
    log.t_last = t;
    ++log.rows;
    contact.Add(t, values[in_slot]);
    for (std::size_t i = 0; i < sources.size(); ++i) {
      const Slots& sl = slots[i];
      double v;
      if (sl.plus.size() == 1) {
        v = values[sl.plus[0]];
      } else {
        double sum = 0.0;
        for (std::size_t k = 0; k < sl.plus.size(); ++k) {
          const double d = values[sl.plus[k]] - (sl.minus.empty() ? 0.0 : values[sl.minus[k]]);
          sum += d * d;
        }
        v = std::sqrt(sum);
      }
      decimators[i].Add(t, v);
    }
  }
  for (std::size_t i = 0; i < sources.size(); ++i) {
    log.series.push_back({sources[i].key, decimators[i].Points()});
  }
  log.contact = IntervalsAbove(contact.columns(), 0.5);
  return log;
}

// ---- the charts: which series on which chart, as run_report.js draws them --------------------

struct Line {
  std::string key;  // a series of LogData, or "" for a constant
  std::string label;
  std::string color;
  bool dashed{false};
  double value{kNaN};  // the constant of a limit line
};

struct Chart {
  std::string id, title, y_label;
  std::vector<Line> lines;
  bool wide{true};
};

std::vector<Chart> Charts(const LogData& log, const PlotSpec& spec) {
  // Okabe & Ito's colour-blind-safe palette for the lines that are compared with each other
  const char* kTarget = "#0072b2";
  const char* kExpected = "#e69f00";
  const char* kMeasured = "#009e73";
  const char* kLimit = "#d55e00";
  const char* kOther = "#cc79a7";
  std::vector<Chart> charts;
  for (const char* axis : {"x", "y", "z"}) {
    const std::string a = axis;
    charts.push_back({"tracking_" + a,
                      "Tracking, " + a,
                      a + " [m]",
                      {{"target/" + a, "target", kTarget},
                       {"expected/" + a, "expected", kExpected},
                       {"ee/" + a, "ee (measured)", kMeasured}}});
  }
  charts.push_back({"tracking_error",
                    "Tracking error",
                    "[m]",
                    {{"|target-ee|", "|target − ee|", kTarget},
                     {"|expected-ee|", "|expected − ee|", kExpected},
                     {"", "deadband", kLimit, true, spec.deadband_m}}});
  charts.push_back({"force",
                    "Contact and rendered force",
                    "[N]",
                    {{"|contact|", "|contact force|", kMeasured},
                     {"|feedback|", "|feedback|", kTarget},
                     {"|feedback_raw|", "|feedback_raw|", kExpected},
                     {"", "force limit", kLimit, true, spec.max_force_n}}});
  for (std::size_t j = 0; j < log.joints.size(); ++j) {
    const std::string& joint = log.joints[j];
    const int i = static_cast<int>(j);
    charts.push_back({"joint_" + joint,
                      "Joint " + joint,
                      "[rad]",
                      {{"q/" + joint, "q", kMeasured},
                       {"q_cmd/" + joint, "q_cmd", kTarget},
                       {"", "lower limit", kLimit, true, spec.lower_rad[i]},
                       {"", "upper limit", kLimit, true, spec.upper_rad[i]}},
                      false});
  }
  if (log.seiko) {
    charts.push_back({"seiko_force",
                      "SEIKO normal force",
                      "[N]",
                      {{"seiko/target_n", "target", kTarget},
                       {"seiko/request_n", "request", kExpected},
                       {"seiko/measured_n", "measured", kMeasured}}});
    charts.push_back({"seiko_residual",
                      "SEIKO equilibrium residual",
                      "[N·m]",
                      {{"seiko/residual_n_m", "residual", kOther}}});
  }
  return charts;
}

std::string ChartData(const LogData& log, const PlotSpec& spec) {
  std::string out = "{\"rows\":" + std::to_string(log.rows) + ",\"t\":[";
  AppendTime(log.t_first, &out);
  out += ',';
  AppendTime(log.t_last, &out);
  out += "],\"contact\":[";
  for (std::size_t i = 0; i < log.contact.size(); ++i) {
    if (i > 0) out += ',';
    out += '[';
    AppendTime(log.contact[i].first, &out);
    out += ',';
    AppendTime(log.contact[i].second, &out);
    out += ']';
  }
  out += "],\"series\":{";
  for (std::size_t i = 0; i < log.series.size(); ++i) {
    const LogSeries& s = log.series[i];
    if (i > 0) out += ',';
    AppendJsonString(s.key, &out);
    out += ":{\"t\":[";
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      if (k > 0) out += ',';
      AppendTime(s.points[k].t, &out);
    }
    out += "],\"v\":[";
    for (std::size_t k = 0; k < s.points.size(); ++k) {
      if (k > 0) out += ',';
      AppendChartNumber(s.points[k].value, &out);
    }
    out += "]}";
  }
  out += "},\"charts\":[";
  const std::vector<Chart> charts = Charts(log, spec);
  for (std::size_t c = 0; c < charts.size(); ++c) {
    const Chart& chart = charts[c];
    if (c > 0) out += ',';
    out += "{\"id\":";
    AppendJsonString(chart.id, &out);
    out += ",\"title\":";
    AppendJsonString(chart.title, &out);
    out += ",\"y\":";
    AppendJsonString(chart.y_label, &out);
    out += chart.wide ? ",\"wide\":true" : ",\"wide\":false";
    out += ",\"lines\":[";
    for (std::size_t l = 0; l < chart.lines.size(); ++l) {
      const Line& line = chart.lines[l];
      if (l > 0) out += ',';
      out += "{\"label\":";
      AppendJsonString(line.label, &out);
      out += ",\"color\":";
      AppendJsonString(line.color, &out);
      if (line.key.empty()) {
        out += ",\"value\":";
        AppendChartNumber(line.value, &out);
      } else {
        out += ",\"series\":";
        AppendJsonString(line.key, &out);
      }
      if (line.dashed) out += ",\"dashed\":true";
      out += '}';
    }
    out += "]}";
  }
  out += "]}";
  return out;
}

// ---- summary.json as tables -------------------------------------------------------------------

bool IsMetadata(const std::string& key) {
  return key == "scenario" || key == "version" || key == "commit" || key == "duration_s" ||
         key == "interrupted" || key == "warnings" || key == "variants" || key == "expectations";
}

double NumberOf(const YAML::Node& node) {
  if (!node || !node.IsScalar() || node.Scalar() == "null") return kNaN;
  try {
    return node.as<double>();
  } catch (const YAML::Exception&) {
    return kNaN;
  }
}

std::string ScalarText(const YAML::Node& node) {
  return node && node.IsScalar() ? node.Scalar() : std::string();
}

// the figure rows of one summary object: its top-level numbers under "run", then each group
void FigureTables(const YAML::Node& object, std::string* html) {
  std::string run_rows;
  for (const auto& entry : object) {
    const std::string key = entry.first.Scalar();
    if (IsMetadata(key) || !entry.second.IsScalar()) continue;
    run_rows += "<tr><td>" + EscapeMarkup(key) + "</td><td class=\"num\">" +
                EscapeMarkup(FormatFigure(NumberOf(entry.second))) + "</td></tr>\n";
  }
  const auto table = [html](const std::string& title, const std::string& rows) {
    *html += "<table class=\"figures\"><caption>" + EscapeMarkup(title) + "</caption>\n<tbody>\n" +
             rows + "</tbody></table>\n";
  };
  if (!run_rows.empty()) table("run", run_rows);
  for (const auto& entry : object) {
    const std::string key = entry.first.Scalar();
    if (IsMetadata(key) || !entry.second.IsMap()) continue;
    std::string rows;
    for (const auto& figure : entry.second) {
      rows += "<tr><td>" + EscapeMarkup(figure.first.Scalar()) + "</td><td class=\"num\">" +
              EscapeMarkup(FormatFigure(NumberOf(figure.second))) + "</td></tr>\n";
    }
    table(key, rows);
  }
}

std::string BoundText(const YAML::Node& node) {
  const double v = NumberOf(node);
  return std::isfinite(v) ? FormatFigure(v) : "—";
}

// the expectations' verdict and table, then the warnings
std::string ExpectationsHtml(const YAML::Node& summary) {
  std::string html;
  const YAML::Node expectations = summary["expectations"];
  std::size_t failed = 0, total = 0;
  std::string rows;
  if (expectations && expectations.IsSequence()) {
    for (const YAML::Node& e : expectations) {
      ++total;
      const bool ok = e["ok"] && e["ok"].as<bool>(false);
      failed += !ok;
      rows += std::string("<tr class=\"") + (ok ? "ok" : "fail") + "\"><td>" +
              (ok ? "ok" : "FAIL") + "</td><td>" + EscapeMarkup(ScalarText(e["name"])) +
              "</td><td class=\"num\">" + EscapeMarkup(FormatFigure(NumberOf(e["value"]))) +
              "</td><td class=\"num\">" + EscapeMarkup(BoundText(e["min"])) +
              "</td><td class=\"num\">" + EscapeMarkup(BoundText(e["max"])) + "</td><td>" +
              EscapeMarkup(ScalarText(e["reason"])) + "</td></tr>\n";
    }
  }
  html += "<section id=\"expectations\"><h2>Expectations</h2>\n";
  if (total == 0) {
    html += "<p>The scenario has no expectations.</p>\n";
  } else {
    html += std::string("<p class=\"verdict ") + (failed == 0 ? "ok" : "fail") + "\">" +
            (failed == 0 ? "All " + std::to_string(total) + " expectations met."
                         : std::to_string(failed) + " of " + std::to_string(total) +
                               " expectations failed.") +
            "</p>\n<table class=\"expectations\"><thead><tr><th>result</th><th>figure</th>"
            "<th>value</th><th>min</th><th>max</th><th>reason</th></tr></thead><tbody>\n" +
            rows + "</tbody></table>\n";
  }
  html += "</section>\n";

  const YAML::Node warnings = summary["warnings"];
  if (warnings && warnings.IsSequence() && warnings.size() > 0) {
    html += "<section id=\"warnings\"><h2>Warnings</h2><ul>\n";
    for (const YAML::Node& w : warnings) html += "<li>" + EscapeMarkup(ScalarText(w)) + "</li>\n";
    html += "</ul></section>\n";
  }
  return html;
}

// every figure, grouped as summary.json groups them, the variants' after the run's
std::string FiguresHtml(const YAML::Node& summary) {
  std::string html = "<section id=\"summary\"><h2>Summary</h2>\n<div class=\"tables\">\n";
  FigureTables(summary, &html);
  html += "</div>\n";
  const YAML::Node variants = summary["variants"];
  if (variants && variants.IsMap()) {
    for (const auto& variant : variants) {
      html +=
          "<h3>Variant " + EscapeMarkup(variant.first.Scalar()) + "</h3>\n<div class=\"tables\">\n";
      FigureTables(variant.second, &html);
      html += "</div>\n";
    }
  }
  html += "</section>\n";
  return html;
}

}  // namespace

const char* ReportFileName() { return "report.html"; }

std::string HtmlPageStart(const std::string& title) {
  std::string html = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + EscapeMarkup(title) + "</title>\n<style>\n";
  html += ReportCss();
  html += "</style>\n</head>\n<body>\n";
  return html;
}

std::string JsonStringInHtml(const std::string& text) {
  std::string out;
  AppendJsonString(text, &out);
  return out;
}

std::string UtcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[40];
  std::strftime(text, sizeof(text), "%Y-%m-%d %H:%M:%S UTC", &utc);
  return text;
}

std::string FormatFigure(double value) {
  if (std::isnan(value)) return "not measured";
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

std::string RunReportHtml(const RunReportSpec& spec) {
  if (const std::string error = spec.plot.Validate(); !error.empty()) {
    throw std::invalid_argument("report: " + error);
  }
  const std::string dir = spec.run_dir.empty() ? "." : spec.run_dir;
  const std::string summary_path = dir + "/summary.json";
  YAML::Node summary;
  try {
    summary = YAML::Load(ReadText(summary_path));
  } catch (const YAML::Exception& e) {
    throw OutputError(summary_path + ": not JSON the report can read (" + e.what() + ")");
  }
  if (!summary.IsMap()) throw OutputError(summary_path + ": expected a JSON object");
  const std::string resolved = ReadText(dir + "/scenario.resolved.yaml");
  const std::string log_path = dir + "/log.csv";
  std::unique_ptr<LogData> log;
  if (Exists(log_path)) log = std::make_unique<LogData>(ReadLog(log_path, spec.max_columns));
  const bool video = Exists(dir + "/video.mp4");

  const std::string name = ScalarText(summary["scenario"]);
  const bool interrupted = summary["interrupted"] && summary["interrupted"].as<bool>(false);
  std::string html = HtmlPageStart(name + " — teleop run report");
  // first, so that an error anywhere later is recorded
  html +=
      "<script>window.teleopReport={charts:0,rendered:0,errors:[]};"
      "window.addEventListener('error',function(e){window.teleopReport.errors.push(String(e."
      "message||e));});</script>\n";
  html += "<header><h1>" + EscapeMarkup(name) + "</h1>\n<p class=\"meta\">teleop " +
          EscapeMarkup(BuildVersion()) + " (commit <code>" + EscapeMarkup(BuildCommit()) +
          "</code>) · report written " + EscapeMarkup(spec.date.empty() ? UtcNow() : spec.date) +
          " · duration_s " + EscapeMarkup(ScalarText(summary["duration_s"])) +
          (interrupted ? " · <strong class=\"fail\">interrupted</strong>" : "") + "</p>\n";
  html += "<nav><a href=\"#expectations\">expectations</a> <a href=\"#plots\">plots</a>";
  if (video) html += " <a href=\"#video\">video</a>";
  html += " <a href=\"#summary\">summary</a> <a href=\"#scenario\">scenario</a></nav></header>\n";
  html += "<main>\n" + ExpectationsHtml(summary);

  html += "<section id=\"plots\"><h2>Plots</h2>\n";
  if (!log) {
    html +=
        "<p class=\"nolog\">No log was kept for this run (no log.csv), so there are no "
        "plots.</p>\n</section>\n";
  } else if (log->rows == 0) {
    html +=
        "<p class=\"nolog\">The log has no rows (the run ended before its first tick), so "
        "there are no plots.</p>\n</section>\n";
  } else {
    char rows_text[160];
    std::snprintf(rows_text, sizeof(rows_text),
                  "%zu log rows, t %.6g–%.6g s. Wheel or shift-drag: zoom the time axis of every "
                  "chart; drag: pan; double-click: reset.",
                  log->rows, log->t_first, log->t_last);
    html += "<p class=\"help\">" + EscapeMarkup(rows_text) +
            " <button type=\"button\" id=\"reset-zoom\">reset zoom</button></p>\n";
    html += "<div id=\"charts\"></div>\n</section>\n";
  }
  if (video) {
    html +=
        "<section id=\"video\"><h2>Video</h2>\n"
        "<video controls preload=\"metadata\" src=\"video.mp4\"></video>\n</section>\n";
  }
  html += FiguresHtml(summary);
  html +=
      "<section id=\"scenario\"><h2>Resolved scenario</h2>\n<details><summary>"
      "scenario.resolved.yaml</summary>\n<pre>" +
      EscapeMarkup(resolved) + "</pre></details>\n</section>\n</main>\n";
  if (log && log->rows > 0) {
    html += "<script>\n";
    html += ChartJs();
    html += "\n</script>\n<script type=\"application/json\" id=\"teleop-data\">";
    html += ChartData(*log, spec.plot);
    html += "</script>\n<script>\n";
    html += RunReportJs();
    html += "\n</script>\n";
  }
  html += "</body>\n</html>\n";
  return html;
}

void WriteRunReport(const RunReportSpec& spec) {
  const std::string html = RunReportHtml(spec);
  WriteFileAtomically((spec.run_dir.empty() ? "." : spec.run_dir) + "/" + ReportFileName(), html);
}

}  // namespace teleop::app
