#pragma once
/// Drawing PNGs with gnuplot, shared by the run plots (app/report/plots.h) and the study plots
/// (app/study/study_plots.h): one gnuplot process per plot, fed its script on stdin; each PNG
/// written as "<file>.partial" and renamed into place only when every plot of the set has been
/// drawn, so a failure leaves no plot that looks finished.
///
/// Needs `gnuplot` (Debian gnuplot-nox, 5.4 or later, pngcairo terminal) on PATH.

#include <functional>
#include <string>
#include <vector>

#include "app/report/atomic_file.h"

namespace teleop::app {

/// A set of plots stopped by its `cancelled` callback.
class PlotsCancelled : public OutputError {
 public:
  using OutputError::OutputError;
};

/// What gnuplot writes to before a plot is renamed into place: "<file>.partial".
inline constexpr const char* kPartialSuffix = ".partial";

/// A gnuplot single-quoted string: nothing inside is interpreted but '' for a quote.
std::string GnuplotQuoted(const std::string& text);

/// `value` with every digit ("%.17g"), as gnuplot reads it back exactly.
std::string GnuplotNumber(double value);

/// The terminal line every plot starts with: pngcairo, noenhanced (names keep their '_'), the
/// size in pixels, font Sans 10; preceded by "set encoding utf8".
std::string GnuplotPngTerminal(int width_px, int height_px);

/// Runs gnuplot with `script` on stdin. Throws OutputError naming `file` unless it exits with 0:
/// gnuplot missing from PATH (the message names gnuplot and its Debian package), killed, or
/// failing (with its messages). `cancelled` (optional) is asked every 20 ms while gnuplot runs:
/// once it returns true, gnuplot is killed and PlotsCancelled thrown.
void RunGnuplot(const std::string& script, const std::string& file,
                const std::function<bool()>& cancelled = {});

/// Renames every "<path>.partial" of `paths` to <path>, after checking that all exist (else
/// OutputError "<path>: gnuplot wrote nothing", nothing renamed) and that every .png among them
/// is complete (gnuplot exits 0 on a full disk, leaving a PNG cut short: OutputError "<path>:
/// write failed (...)", nothing renamed). Throws OutputError naming the path if a rename fails.
void RenamePartialsIntoPlace(const std::vector<std::string>& paths);

/// Removes every registered "<plot>.partial" still there when it goes out of scope.
class PartialFiles {
 public:
  PartialFiles() = default;
  PartialFiles(const PartialFiles&) = delete;
  PartialFiles& operator=(const PartialFiles&) = delete;
  ~PartialFiles();
  void Add(const std::string& path) { paths_.push_back(path); }
  /// Forgets every path (they have been renamed into place).
  void Release() { paths_.clear(); }

 private:
  std::vector<std::string> paths_;
};

}  // namespace teleop::app
