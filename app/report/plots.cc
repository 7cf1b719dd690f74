#include "app/report/plots.h"

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <future>
#include <iterator>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include "app/report/atomic_file.h"
#include "app/report/csv_log_writer.h"
#include "app/report/gnuplot.h"
#include "app/report/series_decimation.h"

namespace teleop::app {
namespace {

constexpr int kMinSizePx = 64;
// the gnuplots that draw the four plots, each handed the next as it becomes free (Prepare): two. A
// gnuplot's start costs about 17 ms of CPU (its 82 libraries, fontconfig, cairo; started with the
// run, so it overlaps the simulation) and each 1200x800 plot 10-16 ms once warm with its PNG at
// zlib level 3, the first a third more: cairo's drawing most of it, the compression 4-9 ms, which
// PngDeflate (libteleop_gnuplot_png.so) now does in 1.5-4. One gnuplot saves a start's CPU but
// draws all four plots after the loop: on this 2-core machine idle, box_press's plots were 27 % of
// a whole run with one and 25 % with two (medians of 9 alternating runs). Drawing each plot once
// during the run, for the second drawing's speed at the end, cost more CPU than it saved
constexpr std::size_t kGnuplotProcesses = 2;
constexpr int kMaxSizePx = 8192;

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

// the header row of log.csv, split into trimmed names, and the first data row after it
std::vector<std::string> ReadHeader(const std::string& path, std::string* first_row) {
  std::ifstream in(path);
  if (!in) throw OutputError(path + ": cannot open (" + std::strerror(errno) + ")");
  std::string line;
  if (!std::getline(in, line) || Trim(line).empty()) {
    throw OutputError(path + ": no header row; expected the log.csv columns (t, ee/x, ...)");
  }
  if (!std::getline(in, *first_row) || Trim(*first_row).empty()) {
    throw OutputError(path + ": no data rows; expected one row per logged tick");
  }
  std::vector<std::string> names;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    names.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string::npos) return names;
    start = comma + 1;
  }
}

// the log's columns by name, as gnuplot's 1-based column numbers
class LogColumns {
 public:
  LogColumns(std::string path, std::vector<std::string> names)
      : path_(std::move(path)), names_(std::move(names)) {}

  /// The joint names, from the q/<joint> columns in header order; each needs its q_cmd/<joint>.
  std::vector<std::string> Joints() const {
    std::vector<std::string> joints;
    for (const std::string& name : names_) {
      if (name.rfind("q/", 0) == 0) joints.push_back(name.substr(2));
    }
    if (joints.size() != static_cast<std::size_t>(kNumArmJoints)) {
      throw OutputError(path_ + ": " + std::to_string(joints.size()) +
                        " q/<joint> columns; expected " + std::to_string(kNumArmJoints));
    }
    return joints;
  }

  /// Throws OutputError listing every name the header lacks.
  void Require(const std::vector<std::string>& required) const {
    std::string missing;
    for (const std::string& name : required) {
      if (Find(name) == 0) missing += (missing.empty() ? "'" : ", '") + name + "'";
    }
    if (!missing.empty()) {
      throw OutputError(path_ + ": no column " + missing + " in the header; expected log.csv " +
                        "as `teleop run` writes it");
    }
  }

  /// The 0-based column of a required column.
  int Index(const std::string& name) const { return Find(name) - 1; }

 private:
  int Find(const std::string& name) const {
    for (std::size_t i = 0; i < names_.size(); ++i) {
      if (names_[i] == name) return static_cast<int>(i) + 1;
    }
    return 0;
  }

  std::string path_;
  std::vector<std::string> names_;
};

std::vector<std::string> RequiredColumns(const std::vector<std::string>& joints) {
  std::vector<std::string> required{"t", "contact/in"};
  for (const char* group : {"target", "expected", "ee", "feedback", "feedback_raw"}) {
    for (const char* axis : {"/x", "/y", "/z"}) required.push_back(group + std::string(axis));
  }
  for (const char* axis : {"/fx", "/fy", "/fz"}) required.push_back("contact" + std::string(axis));
  for (const std::string& joint : joints) {
    required.push_back("q/" + joint);
    required.push_back("q_cmd/" + joint);
  }
  return required;
}

// the plot area's horizontal extent [px] of the time plots, as gnuplot drew it before these
// margins were fixed in pixels ("set lmargin 12", "set rmargin 24": 8 px a character in
// pngcairo's Sans 10); fixed so the pixel column of every sample is known (PixelColumnDecimator)
constexpr double kLeftMarginPx = 96.0;
constexpr double kRightMarginPx = 192.0;
// joints.png: "set multiplot layout 3,2 margins 0.07,0.98,... spacing 0.08,..." (screen fractions)
constexpr double kJointsLeft = 0.07;
constexpr double kJointsRight = 0.98;
constexpr double kJointsSpacing = 0.08;

// a panel's plot area across the image [px], as gnuplot maps screen fractions (0 .. width − 1)
struct PanelX {
  double left_px;
  double right_px;
};

PanelX TimePanel(int width_px) {
  const double last = width_px - 1.0;
  double left = kLeftMarginPx, right = kRightMarginPx;
  // a very small image (under 360 px): the margins shrink so the plot keeps a fifth of it
  if (left + right > 0.8 * last) {
    const double scale = 0.8 * last / (left + right);
    left *= scale;
    right *= scale;
  }
  return {left, last - right};
}

PanelX JointPanel(int width_px, int column) {
  const double last = width_px - 1.0;
  const double w = (kJointsRight - kJointsLeft - kJointsSpacing) / 2.0;
  const double left = kJointsLeft + column * (w + kJointsSpacing);
  return {left * last, (left + w) * last};
}

// a datablock number: the log's own shortest round-trip text (AppendNumber,
// app/report/csv_log_writer.h), "NaN" for a gap
void AppendDatum(double value, std::string* out) {
  if (std::isnan(value)) {
    *out += "NaN";
    return;
  }
  AppendNumber(value, out);
}

// the datablock lines of `points`: "t value" each
void AppendData(const std::vector<SeriesDecimator::Point>& points, std::string* out) {
  for (const SeriesDecimator::Point& p : points) {
    AppendDatum(p.t, out);
    *out += ' ';
    AppendDatum(p.value, out);
    *out += '\n';
  }
}

// one plotted series: every sample, or M4 per pixel column of its panel. The decimated points of
// a column are written out as text once a later column has a sample (the samples of a log come
// in time order), so that little is left to write when the log is complete: the text is the same
// as written all at the end, and is written at the end if a sample comes back to an earlier column
class Series {
 public:
  Series(std::string block, PlotResolution resolution, double t_first, double t_last, PanelX x)
      : block_(std::move(block)),
        every_sample_(resolution == PlotResolution::kEverySample),
        decimator_(t_first, t_last, x.left_px, x.right_px) {}

  void Add(double t, double value) {
    if (every_sample_) {
      samples_.push_back({t, value});
      return;
    }
    const std::size_t column = decimator_.ColumnOf(t);
    if (column > written_ && in_order_) {
      points_.clear();
      decimator_.AppendPoints(written_, column, &points_);
      AppendData(points_, &text_);
      written_ = column;
    } else if (column < written_) {
      in_order_ = false;
    }
    decimator_.Add(t, value);
  }

  const std::string& block() const { return block_; }

  /// The datablock "<block> << EOD", a "t value" line per point, "EOD".
  void AppendBlock(std::string* out) const {
    *out += block_ + " << EOD\n";
    if (every_sample_) {
      AppendData(samples_, out);
    } else if (!in_order_) {
      AppendData(decimator_.Points(), out);
    } else {
      *out += text_;
      std::vector<SeriesDecimator::Point> rest;
      decimator_.AppendPoints(written_, decimator_.column_count(), &rest);
      AppendData(rest, out);
    }
    *out += "EOD\n";
  }

 private:
  std::string block_;
  bool every_sample_;
  PixelColumnDecimator decimator_;
  std::vector<SeriesDecimator::Point> samples_;
  std::string text_;  // the points of the columns before written_
  std::size_t written_{0};
  bool in_order_{true};
  std::vector<SeriesDecimator::Point> points_;  // a buffer
};

// a 0/1 series (contact/in) drawn as a filled band: every sample where the value changes and
// the one before it, and the first and last (the band's outline exactly: the samples left out
// lie on a straight edge between two kept ones); M4 per pixel column when it changes more than
// twice a pixel column on average (a chattering contact)
class StepSeries {
 public:
  StepSeries(std::string block, PlotResolution resolution, double t_first, double t_last,
             PanelX x)
      : series_(std::move(block), resolution, t_first, t_last, x),
        every_sample_(resolution == PlotResolution::kEverySample),
        max_points_(4 * static_cast<std::size_t>(x.right_px - x.left_px + 2.0)) {}

  void Add(double t, double value) {
    series_.Add(t, value);
    if (every_sample_ || overflow_) return;
    const SeriesDecimator::Point p{t, value};
    if (!have_last_) {
      points_.push_back(p);
    } else if (!(value == last_.value)) {  // a change (or a NaN)
      if (points_.back().t != last_.t) points_.push_back(last_);
      points_.push_back(p);
    }
    last_ = p;
    have_last_ = true;
    if (points_.size() > max_points_) {
      overflow_ = true;
      points_.clear();
    }
  }

  void AppendBlock(const std::string& block, std::string* out) const {
    if (every_sample_ || overflow_) {
      series_.AppendBlock(out);
      return;
    }
    *out += block + " << EOD\n";
    std::vector<SeriesDecimator::Point> points = points_;
    if (have_last_ && points.back().t != last_.t) points.push_back(last_);
    AppendData(points, out);
    *out += "EOD\n";
  }

 private:
  Series series_;
  bool every_sample_;
  std::size_t max_points_;
  bool overflow_{false};
  bool have_last_{false};
  SeriesDecimator::Point last_{};
  std::vector<SeriesDecimator::Point> points_;
};

// the log's first and last t, from its first data row and its last line
std::pair<double, double> TimeRange(const std::string& path, const std::string& first_row) {
  const auto first_number = [](const std::string& row) {
    double t = std::numeric_limits<double>::quiet_NaN();
    const char* begin = row.data();
    const char* end = begin + row.size();
    while (begin < end && *begin == ' ') ++begin;
    std::from_chars(begin, end, t);
    return t;
  };
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  constexpr std::streamoff kTail = 1 << 16;  // a row is at most a few kB
  const std::streamoff from = size > kTail ? size - kTail : 0;
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  in.seekg(from);
  in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  while (!tail.empty() && (tail.back() == '\n' || tail.back() == '\r' || tail.back() == ' ')) {
    tail.pop_back();
  }
  const std::size_t newline = tail.rfind('\n');
  const std::string last = newline == std::string::npos ? tail : tail.substr(newline + 1);
  return {first_number(first_row), first_number(last)};
}

// every series the four plots draw, filled from the log in one pass
class PlotData {
 public:
  PlotData(const LogColumns& log, const std::vector<std::string>& joints, const PlotSpec& spec,
           PlotResolution resolution, double t_first, double t_last)
      : contact_("$contact", resolution, t_first, t_last, TimePanel(spec.width_px)) {
    const PanelX wide = TimePanel(spec.width_px);
    const auto add = [&](const std::string& block, PanelX x) {
      series_.emplace_back(block, resolution, t_first, t_last, x);
    };
    for (const char* group : {"target", "expected", "ee"}) {
      for (const char* axis : {"x", "y", "z"}) {
        add("$" + std::string(group) + "_" + axis, wide);
        columns_.push_back({log.Index(group + std::string("/") + axis)});
      }
    }
    add("$error_target", wide);
    add("$error_expected", wide);
    add("$contact_force", wide);
    add("$feedback", wide);
    add("$feedback_raw", wide);
    for (const char* group : {"q", "q_cmd"}) {
      for (int i = 0; i < kNumArmJoints; ++i) {
        add("$" + std::string(group) + "_" + std::to_string(i), JointPanel(spec.width_px, i % 2));
        columns_.push_back({log.Index(group + std::string("/") + joints[static_cast<std::size_t>(i)])});
      }
    }
    for (const char* name :
         {"target/x", "target/y", "target/z", "expected/x", "expected/y", "expected/z", "ee/x",
          "ee/y", "ee/z", "contact/fx", "contact/fy", "contact/fz", "feedback/x", "feedback/y",
          "feedback/z", "feedback_raw/x", "feedback_raw/y", "feedback_raw/z"}) {
      vectors_.push_back(log.Index(name));
    }
    t_ = log.Index("t");
    in_ = log.Index("contact/in");
  }

  /// Adds one row of the log: `row` holds a number for each of the log's columns, in its order.
  void Add(const double* row) {
    const double t = row[t_];
    std::size_t s = 0;
    for (int i = 0; i < 9; ++i) series_[s++].Add(t, row[columns_[i]]);
    double vec[18];
    for (int i = 0; i < 18; ++i) vec[i] = row[vectors_[static_cast<std::size_t>(i)]];
    const auto norm = [](double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); };
    // |target − ee|, |expected − ee| (target 0..2, expected 3..5, ee 6..8)
    series_[s++].Add(t, norm(vec[0] - vec[6], vec[1] - vec[7], vec[2] - vec[8]));
    series_[s++].Add(t, norm(vec[3] - vec[6], vec[4] - vec[7], vec[5] - vec[8]));
    series_[s++].Add(t, norm(vec[9], vec[10], vec[11]));
    series_[s++].Add(t, norm(vec[12], vec[13], vec[14]));
    series_[s++].Add(t, norm(vec[15], vec[16], vec[17]));
    for (std::size_t i = 9; i < columns_.size(); ++i) series_[s++].Add(t, row[columns_[i]]);
    contact_.Add(t, row[in_]);
  }

  /// Reads every data row of the log (after its header) into the series: only the columns the
  /// plots use are parsed (NaN where a field is missing or not a number).
  void Read(const std::string& path) {
    std::vector<int> used = columns_;
    used.insert(used.end(), vectors_.begin(), vectors_.end());
    used.push_back(t_);
    used.push_back(in_);
    const int last_column = *std::max_element(used.begin(), used.end());
    std::vector<double> row(static_cast<std::size_t>(last_column) + 1);
    std::ifstream in(path, std::ios::binary);
    std::string line;
    std::getline(in, line);  // the header
    std::vector<const char*> fields;
    while (std::getline(in, line)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      fields.clear();
      fields.push_back(line.data());
      for (std::size_t i = 0; i < line.size(); ++i) {
        if (line[i] == ',') fields.push_back(line.data() + i + 1);
      }
      const char* end = line.data() + line.size();
      for (const int column : used) {
        double& value = row[static_cast<std::size_t>(column)];
        value = std::numeric_limits<double>::quiet_NaN();
        if (column >= static_cast<int>(fields.size())) continue;
        const char* begin = fields[static_cast<std::size_t>(column)];
        const char* stop =
            column + 1 < static_cast<int>(fields.size()) ? fields[column + 1] - 1 : end;
        while (begin < stop && *begin == ' ') ++begin;
        if (std::from_chars(begin, stop, value).ec != std::errc()) {
          value = std::numeric_limits<double>::quiet_NaN();
        }
      }
      Add(row.data());
    }
  }

  /// The datablocks `commands` draw from ("$name using").
  std::string Blocks(const std::string& commands) const {
    std::string out;
    for (const Series& series : series_) {
      if (commands.find(series.block() + " using") != std::string::npos) series.AppendBlock(&out);
    }
    if (commands.find("$contact using") != std::string::npos) contact_.AppendBlock("$contact", &out);
    return out;
  }

 private:
  std::vector<Series> series_;
  std::vector<int> columns_;  // 0-based columns of the 9 tracking and 12 joint series
  std::vector<int> vectors_;  // 0-based columns of the 18 vector components
  int t_{0};
  int in_{0};
  StepSeries contact_;
};

// one PNG: its file and the commands that draw it from PlotData's datablocks
struct PlotJob {
  std::string file;
  std::string commands;
};

std::string Short(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", value);
  return text;
}

// the ticks in contact as a band over the whole panel height
std::string ContactShading() {
  return "$contact using 1:($2 > 0.5 ? 1 : 0) axes x1y2 with filledcurves x1 fs transparent solid "
         "0.5 noborder lc rgb '#fdd0a2' title 'in contact', \\\n";
}

PlotJob TrackingPlot() {
  PlotJob job{"tracking.png", ""};
  std::string& c = job.commands;
  c += "set multiplot layout 3,1 title 'Tracking: end effector vs target (robot base frame)' "
       "font ',13'\n";
  for (const std::string axis : {"x", "y", "z"}) {
    c += "set ylabel '" + axis + " [m]'\n";
    c += "plot " + ContactShading();
    c += "  $target_" + axis + " using 1:2 with lines lw 1.5 lc rgb '#000000' title 'target/" +
         axis + "', \\\n";
    c += "  $expected_" + axis +
         " using 1:2 with lines dt 2 lw 1.5 lc rgb '#2ca02c' title 'expected/" + axis + "', \\\n";
    c += "  $ee_" + axis + " using 1:2 with lines lw 1.5 lc rgb '#1f77b4' title 'ee/" + axis +
         " (measured)'\n";
  }
  c += "unset multiplot\n";
  return job;
}

PlotJob TrackingErrorPlot(const PlotSpec& spec) {
  PlotJob job{"tracking_error.png", ""};
  std::string& c = job.commands;
  c += "set title 'Tracking error (|expected - ee| is what the coupling sees)' font ',13'\n";
  c += "set ylabel 'error [m]'\nset yrange [0:*]\n";
  c += "plot " + ContactShading();
  c += "  $error_target using 1:2 with lines lw 1.5 lc rgb '#1f77b4' title '|target - ee|', \\\n";
  c += "  $error_expected using 1:2 with lines lw 1.5 lc rgb '#2ca02c' title '|expected - ee|', "
       "\\\n";
  c += "  " + GnuplotNumber(spec.deadband_m) +
       " with lines dt 2 lw 2 lc rgb '#d62728' title 'deadband " + Short(spec.deadband_m) + " m'\n";
  return job;
}

PlotJob ForcePlot(const PlotSpec& spec) {
  PlotJob job{"force.png", ""};
  std::string& c = job.commands;
  c += "set multiplot layout 2,1 title 'Contact force and force feedback' "
       "font ',13'\n";
  c += "set yrange [0:*]\nset ylabel 'contact force [N]'\n";
  c += "plot " + ContactShading();
  c += "  $contact_force using 1:2 with lines lw 1.5 lc rgb '#000000' title '|contact/f|'\n";
  c += "set ylabel 'feedback [N]'\n";
  c += "plot " + ContactShading();
  c += "  $feedback_raw using 1:2 with lines dt 2 lw 1.5 lc rgb '#9467bd' title "
       "'|feedback_raw|', \\\n";
  c += "  $feedback using 1:2 with lines lw 1.5 lc rgb '#1f77b4' title '|feedback|', \\\n";
  c += "  " + GnuplotNumber(spec.max_force_n) +
       " with lines dt 2 lw 2 lc rgb '#d62728' title 'saturation " + Short(spec.max_force_n) +
       " N'\n";
  c += "unset multiplot\n";
  return job;
}

PlotJob JointsPlot(const std::vector<std::string>& joints, const PlotSpec& spec) {
  PlotJob job{"joints.png", ""};
  std::string& c = job.commands;
  // fixed margins leave a row under the title for the one legend all six panels share
  c += "set multiplot layout 3,2 margins " + GnuplotNumber(kJointsLeft) + "," +
       GnuplotNumber(kJointsRight) + ",0.07,0.89 spacing " + GnuplotNumber(kJointsSpacing) +
       ",0.09 title 'Joints: measured q, commanded q_cmd and the joint limits' font ',13'\n";
  c += "set key at screen 0.5,0.935 center center horizontal maxcols 3 width -3\n";
  for (int i = 0; i < kNumArmJoints; ++i) {
    const std::string& joint = joints[static_cast<std::size_t>(i)];
    const std::string n = std::to_string(i);
    c += "set ylabel " + GnuplotQuoted(joint + " [rad]") + "\n";
    c += "plot $q_" + n + " using 1:2 with lines lw 1.5 lc rgb '#1f77b4' title 'q (measured)', \\\n";
    c += "  $q_cmd_" + n + " using 1:2 with lines dt 2 lw 1.5 lc rgb '#ff7f0e' title 'q_cmd', \\\n";
    c += "  " + GnuplotNumber(spec.lower_rad[i]) +
         " with lines lw 1.5 lc rgb '#d62728' title 'limits', \\\n";
    c += "  " + GnuplotNumber(spec.upper_rad[i]) + " with lines lw 1.5 lc rgb '#d62728' notitle\n";
    if (i == 0) c += "unset key\n";
  }
  c += "unset multiplot\n";
  return job;
}

// the axes of every panel drawn so far, one line per panel, for PlotDrawing::print_axes
std::string PrintAxes(const std::string& file) {
  return "print sprintf('axes %s %.17g %.17g %.17g %.17g %.17g %.17g', " + GnuplotQuoted(file) +
         ", GPVAL_X_MIN, GPVAL_X_MAX, GPVAL_Y_MIN, GPVAL_Y_MAX, GPVAL_TERM_XMIN, "
         "GPVAL_TERM_XMAX)\n";
}

// the commands of one plot into `partial_path`, after `reset` (datablocks stay)
std::string Script(const std::string& partial_path, const PlotJob& job, const PlotSpec& spec,
                   const PlotDrawing& drawing) {
  const PanelX wide = TimePanel(spec.width_px);
  const double last = spec.width_px - 1.0;
  std::string s = "reset\n" + GnuplotFileMarker(partial_path);
  s += "set output " + GnuplotQuoted(partial_path) + "\n";
  s += "set grid\nset autoscale xfix\nset xlabel 't [s]'\n";
  s += "set key outside right top\n";
  s += "set lmargin at screen " + GnuplotNumber(wide.left_px / last) + "\n";
  s += "set rmargin at screen " + GnuplotNumber(wide.right_px / last) + "\n";
  s += "set y2range [0:1]\nunset y2tics\n";
  std::string commands = job.commands;
  if (drawing.print_axes) {
    // after every panel's plot command (its last line ends without a continuation)
    std::string with_axes;
    std::size_t start = 0;
    bool continued = false;
    while (start < commands.size()) {
      const std::size_t end = commands.find('\n', start);
      const std::string line = commands.substr(start, end - start);
      with_axes += line + "\n";
      const bool plot = line.rfind("plot ", 0) == 0;
      if ((plot || continued) && line.back() != '\\') with_axes += PrintAxes(job.file);
      continued = (plot || continued) && line.back() == '\\';
      start = end + 1;
    }
    commands = with_axes;
  }
  s += commands;
  s += "unset output\n";
  return s;
}

void WriteScript(const std::string& path, const std::string& text) {
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (file == nullptr) {
    throw OutputError(path + ": cannot create (" + std::strerror(errno) + ")");
  }
  const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
  const int error = errno;
  if (std::fclose(file) != 0 || !written) {
    throw OutputError(path + ": write failed (" + std::strerror(written ? errno : error) + ")");
  }
}

bool InRange(double value, double lo, double hi) { return value >= lo && value <= hi; }

}  // namespace

std::string PlotSpec::Validate() const {
  if (!InRange(deadband_m, 0.0, 0.1)) return "deadband_m must be in [0, 0.1] m";
  if (!(max_force_n > 0.0 && max_force_n <= 100.0)) return "max_force_n must be in (0, 100] N";
  for (int i = 0; i < kNumArmJoints; ++i) {
    if (!std::isfinite(lower_rad[i]) || !std::isfinite(upper_rad[i]) ||
        !(lower_rad[i] <= upper_rad[i])) {
      return "lower_rad[" + std::to_string(i) + "], upper_rad[" + std::to_string(i) +
             "] must be finite with lower_rad <= upper_rad";
    }
  }
  if (width_px < kMinSizePx || width_px > kMaxSizePx) return "width_px must be in [64, 8192] px";
  if (height_px < kMinSizePx || height_px > kMaxSizePx) return "height_px must be in [64, 8192] px";
  return {};
}

std::vector<std::string> PlotFileNames() {
  return {"tracking.png", "tracking_error.png", "force.png", "joints.png"};
}

// the rows seen through ObserveRows, decimated over the span they were expected to cover
struct RunPlots::Observed {
  std::vector<std::string> joints;
  PlotData data;
  double t_first;
  double t_last;
  std::size_t columns;
  int t_column;
  std::size_t rows{0};
  bool mismatched{false};  // a row of another width
  double first_t{std::numeric_limits<double>::quiet_NaN()};
  double last_t{std::numeric_limits<double>::quiet_NaN()};

  void Add(const double* row, std::size_t count) {
    if (count != columns) mismatched = true;
    if (mismatched) return;
    if (rows++ == 0) first_t = row[t_column];
    last_t = row[t_column];
    data.Add(row);
  }

  // the rows spanned what the pixel columns were placed for: reading the file would place them
  // where they are (its first and last t) and add the same numbers
  bool Complete() const {
    return !mismatched && rows > 0 && first_t == t_first && last_t == t_last;
  }
};

RunPlots::RunPlots(const PlotSpec& spec, const PlotDrawing& drawing)
    : spec_(spec), drawing_(drawing) {
  if (const std::string error = spec.Validate(); !error.empty()) {
    throw std::invalid_argument("PlotSpec: " + error);
  }
  // the terminal, and a plot with text into /dev/null: gnuplot's libraries, cairo and the fonts
  // are loaded while the run goes on
  // (a small image: its PNG costs nothing to encode)
  const std::string warm_up = GnuplotPngTerminal(64, 64) +
                              "set output '/dev/null'\nset title 'warm-up'\nplot 0 title 'x'\n"
                              "unset output\nreset\n" +
                              GnuplotPngTerminal(spec.width_px, spec.height_px);
  for (std::size_t p = 0; p < kGnuplotProcesses; ++p) {
    processes_.push_back(std::make_unique<GnuplotProcess>("plots", warm_up, drawing_.png_library));
  }
}

RunPlots::~RunPlots() {
  // Prepare uses the members
  if (preparing_.valid()) preparing_.wait();
}

void RunPlots::Start(const std::string& log_csv_path, const std::string& plots_dir) {
  // the log is read beside the caller's next work (the report reads it too, on the other core)
  preparing_ = std::async(std::launch::async, [this, log_csv_path, plots_dir] {
    Prepare(log_csv_path, plots_dir);
  });
}

CsvLogWriter::RowObserver RunPlots::ObserveRows(const std::vector<std::string>& columns,
                                                double t_first, double t_last) {
  observed_.reset();
  const auto ignore = [](const double*, std::size_t) {};
  if (!(t_first <= t_last)) return ignore;
  try {
    const LogColumns log("log.csv", columns);
    std::vector<std::string> joints = log.Joints();
    log.Require(RequiredColumns(joints));
    PlotData data(log, joints, spec_, drawing_.resolution, t_first, t_last);
    observed_.reset(new Observed{std::move(joints), std::move(data), t_first, t_last,
                                 columns.size(), log.Index("t")});
  } catch (const OutputError&) {
    return ignore;  // Start reads the file and names what it lacks
  }
  return [observed = observed_.get()](const double* row, std::size_t count) {
    observed->Add(row, count);
  };
}

void RunPlots::Prepare(const std::string& log_csv_path, const std::string& plots_dir) {
  for (const std::string* path : {&log_csv_path, &plots_dir}) {
    if (path->find('\n') != std::string::npos) {
      throw OutputError(*path + ": a path with a newline cannot be passed to gnuplot");
    }
  }
  // the observed rows, or one pass over the log, every series decimated to its pixel columns
  std::unique_ptr<PlotData> read;
  const PlotData* data = nullptr;
  std::vector<std::string> joints;
  drew_observed_rows_ = observed_ && observed_->Complete();
  if (drew_observed_rows_) {
    joints = observed_->joints;
    data = &observed_->data;
  } else {
    std::string first_row;
    const LogColumns log(log_csv_path, ReadHeader(log_csv_path, &first_row));
    joints = log.Joints();
    log.Require(RequiredColumns(joints));
    const auto [t_first, t_last] = TimeRange(log_csv_path, first_row);
    read = std::make_unique<PlotData>(log, joints, spec_, drawing_.resolution, t_first, t_last);
    read->Read(log_csv_path);
    data = read.get();
  }
  const std::vector<PlotJob> jobs{TrackingPlot(), TrackingErrorPlot(spec_), ForcePlot(spec_),
                                  JointsPlot(joints, spec_)};

  CreateDirectories(plots_dir);
  // draw every plot under its partial name first, so a failure leaves no new plot at all
  for (const PlotJob& job : jobs) {
    paths_.push_back(plots_dir + "/" + job.file);
    pngs_.Add(paths_.back() + kPartialSuffix);
  }
  // each plot's script (its datablocks and commands) written to a file beside the plots by a
  // thread of its own (the datablocks' text is most of the time between the loop's end and the
  // drawing): gnuplot reads its stdin a byte at a time (1.1 MB of datablocks: 1.1 million read
  // calls, 1.5 s of system time) but a file it loads through stdio
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    script_files_.push_back(plots_dir + "/.gnuplot-" + std::to_string(j) + ".gp" + kPartialSuffix);
    scripts_.Add(script_files_.back());
  }
  std::vector<std::shared_future<void>> written;  // waited for by the gnuplots' threads too
  for (std::size_t j = 0; j < jobs.size(); ++j) {
    written.push_back(std::async(std::launch::async, [&, j] {
      WriteScript(script_files_[j],
                  data->Blocks(jobs[j].commands) +
                      Script(paths_[j] + kPartialSuffix, jobs[j], spec_, drawing_) + "print " +
                      GnuplotQuoted(GnuplotDrawnLine(paths_[j])) + "\n");
    }));
  }
  // the plots handed out as the gnuplots become free, the costliest first (tracking, joints, then
  // tracking_error and force: box_press's 22, 16, 13 and 14 ms of drawing, tremor_filtering's
  // tracking 30): whichever gnuplot the machine gives more time takes more of them
  static constexpr std::size_t kCostliestFirst[] = {0, 3, 1, 2};
  static_assert(std::size(kCostliestFirst) == 4, "every plot of PlotFileNames()");
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  // each gnuplot's failure, with the place in kCostliestFirst of the plot it failed in
  std::vector<std::pair<std::size_t, std::exception_ptr>> failures(processes_.size());
  const auto draw = [&](std::size_t p) {
    for (std::size_t k; !failed && (k = next++) < jobs.size();) {
      const std::size_t j = kCostliestFirst[k];
      written[j].wait();
      processes_[p]->set_file(paths_[j]);
      try {
        // an error in a loaded script returns gnuplot to its stdin, which stays open here: the
        // error ends gnuplot then (exit status 1, as at the end of its input before)
        processes_[p]->SendAndAwait("load " + GnuplotQuoted(script_files_[j]) +
                                        "\nif (GPVAL_ERRNO != 0) { exit status 1 }\n",
                                    GnuplotDrawnLine(paths_[j]), [this] { return cancel_.load(); });
      } catch (...) {
        failures[p] = {k, std::current_exception()};
        failed = true;
        return;
      }
    }
  };
  std::vector<std::future<void>> drawing;
  for (std::size_t p = 0; p < processes_.size(); ++p) {
    drawing.push_back(std::async(std::launch::async, draw, p));
  }
  for (std::future<void>& f : drawing) f.wait();
  for (std::shared_future<void>& f : written) f.wait();
  // a script not written first (the gnuplot that could not load it fails after), then the
  // failure in the plot handed out first, whichever gnuplot took it (both fail when gnuplot
  // cannot start: the error names tracking.png either way)
  for (std::shared_future<void>& f : written) f.get();
  std::exception_ptr failure;
  std::size_t first = jobs.size();
  for (const auto& [k, error] : failures) {
    if (error && k < first) {
      first = k;
      failure = error;
    }
  }
  if (failure) std::rethrow_exception(failure);
}

std::string RunPlots::Finish(const std::function<bool()>& cancelled) {
  // the drawing, with its errors (the log, the folder, gnuplot) first; asked to stop, the
  // gnuplots drawing are killed and Prepare throws PlotsCancelled
  if (preparing_.valid()) {
    while (preparing_.wait_for(std::chrono::milliseconds(20)) != std::future_status::ready) {
      if (cancelled && cancelled()) cancel_ = true;
    }
    preparing_.get();
  }
  std::vector<std::future<std::string>> running;
  for (std::size_t p = 0; p < processes_.size(); ++p) {
    running.push_back(std::async(std::launch::async, [this, &cancelled, p] {
      return processes_[p]->Finish("", cancelled);
    }));
  }
  std::exception_ptr failure;
  std::string axes;
  for (std::future<std::string>& plot : running) {
    try {
      const std::string output = plot.get();
      for (std::size_t start = 0; start < output.size();) {
        std::size_t end = output.find('\n', start);
        if (end == std::string::npos) end = output.size();
        if (output.compare(start, 5, "axes ") == 0) axes += output.substr(start, end - start) + "\n";
        start = end + 1;
      }
    } catch (...) {
      if (!failure) failure = std::current_exception();
    }
  }
  // every gnuplot has exited: their scripts go now, before the folder is swapped in
  for (const std::string& file : script_files_) std::remove(file.c_str());
  if (failure) std::rethrow_exception(failure);
  RenamePartialsIntoPlace(paths_);
  pngs_.Release();
  return axes;
}

std::string WritePlots(const std::string& log_csv_path, const std::string& plots_dir,
                       const PlotSpec& spec, const std::function<bool()>& cancelled,
                       const PlotDrawing& drawing) {
  RunPlots plots(spec, drawing);
  plots.Start(log_csv_path, plots_dir);
  return plots.Finish(cancelled);
}

}  // namespace teleop::app
