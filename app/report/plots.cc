#include "app/report/plots.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <future>
#include <stdexcept>

#include "app/report/atomic_file.h"
#include "app/report/gnuplot.h"

namespace teleop::app {
namespace {

constexpr int kMinSizePx = 64;
constexpr int kMaxSizePx = 8192;

// one PNG: the log columns gnuplot copies into the datablock $d (one read of log.csv per plot,
// at most 14 columns, gnuplot's limit) and the commands that draw from $d
struct PlotJob {
  std::string file;
  std::string table_using;
  std::string commands;
};

std::string Short(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", value);
  return text;
}

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

// the header row of log.csv, split into trimmed names; the file needs a data row after it
std::vector<std::string> ReadHeader(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw OutputError(path + ": cannot open (" + std::strerror(errno) + ")");
  std::string line, first_row;
  if (!std::getline(in, line) || Trim(line).empty()) {
    throw OutputError(path + ": no header row; expected the log.csv columns (t, ee/x, ...)");
  }
  if (!std::getline(in, first_row) || Trim(first_row).empty()) {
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

  /// "N", the column number of a required column, for a `using` entry.
  std::string operator()(const std::string& name) const { return std::to_string(Find(name)); }

  /// "(sqrt(a**2+b**2+c**2))" of the columns `names` (three of them).
  std::string Norm(const std::vector<std::string>& names) const {
    std::string sum;
    for (const std::string& name : names) sum += (sum.empty() ? "$" : "+$") + (*this)(name) + "**2";
    return "(sqrt(" + sum + "))";
  }

  /// |group − minus| from group/x|y|z and minus/x|y|z.
  std::string NormOfDifference(const std::string& group, const std::string& minus) const {
    std::string sum;
    for (const char* axis : {"/x", "/y", "/z"}) {
      sum += (sum.empty() ? "($" : "+($") + (*this)(group + axis) + "-$" + (*this)(minus + axis) +
             ")**2";
    }
    return "(sqrt(" + sum + "))";
  }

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

// the ticks in contact (datablock column `in_column` = 1) as a band over the whole panel height
std::string ContactShading(int in_column) {
  return "$d using 1:(column(" + std::to_string(in_column) +
         ") > 0.5 ? 1 : 0) axes x1y2 with filledcurves x1 fs transparent solid 0.5 noborder "
         "lc rgb '#fdd0a2' title 'in contact', \\\n";
}

PlotJob TrackingPlot(const LogColumns& log) {
  PlotJob job{"tracking.png", "", ""};
  job.table_using = log("t");
  for (const char* group : {"target", "expected", "ee"}) {
    for (const char* axis : {"/x", "/y", "/z"}) {
      job.table_using += ":" + log(group + std::string(axis));
    }
  }
  job.table_using += ":" + log("contact/in");
  std::string& c = job.commands;
  c += "set multiplot layout 3,1 title 'Tracking: end effector vs target (robot base frame)' "
       "font ',13'\n";
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const std::string axis = axes[i];
    c += "set ylabel '" + axis + " [m]'\n";
    c += "plot " + ContactShading(11);
    c += "  $d using 1:" + std::to_string(2 + i) +
         " with lines lw 1.5 lc rgb '#000000' title 'target/" + axis + "', \\\n";
    c += "  $d using 1:" + std::to_string(5 + i) +
         " with lines dt 2 lw 1.5 lc rgb '#2ca02c' title 'expected/" + axis + "', \\\n";
    c += "  $d using 1:" + std::to_string(8 + i) +
         " with lines lw 1.5 lc rgb '#1f77b4' title 'ee/" + axis + " (measured)'\n";
  }
  c += "unset multiplot\n";
  return job;
}

PlotJob TrackingErrorPlot(const LogColumns& log, const PlotSpec& spec) {
  PlotJob job{"tracking_error.png", "", ""};
  job.table_using = log("t") + ":" + log.NormOfDifference("target", "ee") + ":" +
                    log.NormOfDifference("expected", "ee") + ":" + log("contact/in");
  std::string& c = job.commands;
  c += "set title 'Tracking error (|expected - ee| is what the coupling sees)' font ',13'\n";
  c += "set ylabel 'error [m]'\nset yrange [0:*]\n";
  c += "plot " + ContactShading(4);
  c += "  $d using 1:2 with lines lw 1.5 lc rgb '#1f77b4' title '|target - ee|', \\\n";
  c += "  $d using 1:3 with lines lw 1.5 lc rgb '#2ca02c' title '|expected - ee|', \\\n";
  c += "  " + GnuplotNumber(spec.deadband_m) +
       " with lines dt 2 lw 2 lc rgb '#d62728' title 'deadband " + Short(spec.deadband_m) + " m'\n";
  return job;
}

PlotJob ForcePlot(const LogColumns& log, const PlotSpec& spec) {
  PlotJob job{"force.png", "", ""};
  job.table_using = log("t") + ":" + log.Norm({"contact/fx", "contact/fy", "contact/fz"}) + ":" +
                    log.Norm({"feedback/x", "feedback/y", "feedback/z"}) + ":" +
                    log.Norm({"feedback_raw/x", "feedback_raw/y", "feedback_raw/z"}) + ":" +
                    log("contact/in");
  std::string& c = job.commands;
  c += "set multiplot layout 2,1 title 'Contact force and force feedback' "
       "font ',13'\n";
  c += "set yrange [0:*]\nset ylabel 'contact force [N]'\n";
  c += "plot " + ContactShading(5);
  c += "  $d using 1:2 with lines lw 1.5 lc rgb '#000000' title '|contact/f|'\n";
  c += "set ylabel 'feedback [N]'\n";
  c += "plot " + ContactShading(5);
  c += "  $d using 1:4 with lines dt 2 lw 1.5 lc rgb '#9467bd' title '|feedback_raw|', \\\n";
  c += "  $d using 1:3 with lines lw 1.5 lc rgb '#1f77b4' title '|feedback|', \\\n";
  c += "  " + GnuplotNumber(spec.max_force_n) +
       " with lines dt 2 lw 2 lc rgb '#d62728' title 'saturation " + Short(spec.max_force_n) +
       " N'\n";
  c += "unset multiplot\n";
  return job;
}

PlotJob JointsPlot(const LogColumns& log, const std::vector<std::string>& joints,
                   const PlotSpec& spec) {
  PlotJob job{"joints.png", "", ""};
  job.table_using = log("t");
  for (const std::string& joint : joints) job.table_using += ":" + log("q/" + joint);
  for (const std::string& joint : joints) job.table_using += ":" + log("q_cmd/" + joint);
  std::string& c = job.commands;
  // fixed margins leave a row under the title for the one legend all six panels share
  c += "set multiplot layout 3,2 margins 0.07,0.98,0.07,0.89 spacing 0.08,0.09 "
       "title 'Joints: measured q, commanded q_cmd and the joint limits' font ',13'\n";
  c += "set key at screen 0.5,0.935 center center horizontal maxcols 3 width -3\n";
  for (int i = 0; i < kNumArmJoints; ++i) {
    const std::string& joint = joints[static_cast<std::size_t>(i)];
    c += "set ylabel " + GnuplotQuoted(joint + " [rad]") + "\n";
    c += "plot $d using 1:" + std::to_string(2 + i) +
         " with lines lw 1.5 lc rgb '#1f77b4' title 'q (measured)', \\\n";
    c += "  $d using 1:" + std::to_string(2 + kNumArmJoints + i) +
         " with lines dt 2 lw 1.5 lc rgb '#ff7f0e' title 'q_cmd', \\\n";
    c += "  " + GnuplotNumber(spec.lower_rad[i]) +
         " with lines lw 1.5 lc rgb '#d62728' title 'limits', \\\n";
    c += "  " + GnuplotNumber(spec.upper_rad[i]) + " with lines lw 1.5 lc rgb '#d62728' notitle\n";
    if (i == 0) c += "unset key\n";
  }
  c += "unset multiplot\n";
  return job;
}

std::string Script(const std::string& log_csv_path, const std::string& partial_path,
                   const PlotJob& job, const PlotSpec& spec) {
  std::string s;
  s += GnuplotPngTerminal(spec.width_px, spec.height_px);
  // one pass over log.csv into the datablock $d, then every panel plots from memory
  s += "set datafile separator comma\nset datafile columnheaders\n";
  s += "set table $d\nplot " + GnuplotQuoted(log_csv_path) + " using " + job.table_using +
       " with table\nunset table\n";
  s += "set datafile separator whitespace\nset datafile nocolumnheaders\n";
  s += "set output " + GnuplotQuoted(partial_path) + "\n";
  s += "set grid\nset autoscale xfix\nset xlabel 't [s]'\n";
  s += "set key outside right top\nset lmargin 12\nset rmargin 24\n";
  s += "set y2range [0:1]\nunset y2tics\n";
  s += job.commands;
  s += "unset output\n";
  return s;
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

void WritePlots(const std::string& log_csv_path, const std::string& plots_dir, const PlotSpec& spec,
                const std::function<bool()>& cancelled) {
  if (const std::string error = spec.Validate(); !error.empty()) {
    throw std::invalid_argument("PlotSpec: " + error);
  }
  for (const std::string* path : {&log_csv_path, &plots_dir}) {
    if (path->find('\n') != std::string::npos) {
      throw OutputError(*path + ": a path with a newline cannot be passed to gnuplot");
    }
  }
  const LogColumns log(log_csv_path, ReadHeader(log_csv_path));
  const std::vector<std::string> joints = log.Joints();
  log.Require(RequiredColumns(joints));
  const std::vector<PlotJob> jobs{TrackingPlot(log), TrackingErrorPlot(log, spec),
                                  ForcePlot(log, spec), JointsPlot(log, joints, spec)};

  CreateDirectories(plots_dir);
  // draw every plot under its partial name first, so a failure leaves no new plot at all
  // (one gnuplot per plot, all at once: most of their time is reading the CSV)
  PartialFiles partials;
  std::vector<std::future<void>> running;
  for (const PlotJob& job : jobs) {
    const std::string path = plots_dir + "/" + job.file;
    partials.Add(path + kPartialSuffix);
    running.push_back(
        std::async(std::launch::async, [&log_csv_path, &spec, &job, path, &cancelled] {
          RunGnuplot(Script(log_csv_path, path + kPartialSuffix, job, spec), path, cancelled);
        }));
  }
  std::exception_ptr failure;
  for (std::future<void>& plot : running) {
    try {
      plot.get();
    } catch (...) {
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  std::vector<std::string> paths;
  for (const PlotJob& job : jobs) paths.push_back(plots_dir + "/" + job.file);
  RenamePartialsIntoPlace(paths);
  partials.Release();
}

}  // namespace teleop::app
