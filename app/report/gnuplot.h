#pragma once
/// Drawing PNGs with gnuplot, shared by the run plots (app/report/plots.h) and the study plots
/// (app/study/study_plots.h): gnuplot processes fed their scripts on stdin (one or more plots
/// each, every plot introduced by GnuplotFileMarker); each PNG
/// written as "<file>.partial" and renamed into place only when every plot of the set has been
/// drawn, so a failure leaves no plot that looks finished.
///
/// Needs `gnuplot` (Debian gnuplot-nox, 5.4 or later, pngcairo terminal) on PATH.

#include <sys/types.h>

#include <functional>
#include <string>
#include <utility>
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

/// The command that starts the commands of the plot into `file` in a script of several plots:
/// gnuplot prints "teleop-plot: <file>", so a failure names the plot it failed in.
std::string GnuplotFileMarker(const std::string& file);

/// The line a script prints (`print` GnuplotQuoted of it) once the plot into `file` is drawn and
/// its file closed, for GnuplotProcess::SendAndAwait: "teleop-plot-drawn: <file>". Left out of
/// gnuplot's messages in errors.
std::string GnuplotDrawnLine(const std::string& file);

/// Runs gnuplot with `script` on stdin and returns what it printed (stdout and stderr, without
/// the GnuplotFileMarker lines). Throws OutputError naming the file of the last
/// GnuplotFileMarker gnuplot printed (`file` before any) unless it exits with 0: gnuplot missing
/// from PATH (the message names gnuplot and its Debian package), killed, or failing (with its
/// messages). `cancelled` (optional) is asked every 20 ms while gnuplot runs: once it returns
/// true, gnuplot is killed and PlotsCancelled thrown.
std::string RunGnuplot(const std::string& script, const std::string& file,
                       const std::function<bool()>& cancelled = {});

/// The library that makes gnuplot's PNGs cheaper to write (app/report/gnuplot_png_preload.cc:
/// the image data of an RGB PNG compressed by PngDeflate, app/report/png_deflate.h, and any other
/// at zlib level 3 with the None filter, instead of libpng's defaults; the same pixels, a tenth
/// of libpng's time, files about a third larger): "libteleop_gnuplot_png.so" in the folder of the
/// running executable, where the build puts it beside `teleop`. "" when it is not there, or when
/// its path holds a space or a colon (LD_PRELOAD separates paths with both): gnuplot then writes
/// its PNGs with libpng's defaults. Looked up once per process.
const std::string& GnuplotPngLibrary();

/// One gnuplot process, started before its script is known (so that its start, its libraries and
/// its fonts cost nothing when the plots are due): stdin, stdout and stderr are one socket.
class GnuplotProcess {
 public:
  /// Starts gnuplot and sends it `preamble` (e.g. the terminal and a warm-up plot). A failure to
  /// start is thrown by Finish, as RunGnuplot throws it, naming `file`. `png_library` (a path, ""
  /// for none) is preloaded into gnuplot (LD_PRELOAD, before any the environment names).
  explicit GnuplotProcess(std::string file, const std::string& preamble = "",
                          const std::string& png_library = GnuplotPngLibrary());
  GnuplotProcess(const GnuplotProcess&) = delete;
  GnuplotProcess& operator=(const GnuplotProcess&) = delete;
  /// Kills gnuplot if Finish has not waited for it.
  ~GnuplotProcess();

  /// The file errors name before gnuplot prints a GnuplotFileMarker.
  void set_file(std::string file) { file_ = std::move(file); }

  /// Sends `text` now, as far as the socket takes it without waiting (Finish sends the rest).
  void Send(const std::string& text);

  /// Sends `text` after what was sent and waits until gnuplot prints the line `line` (e.g. of a
  /// `print` at the end of `text`), keeping stdin open for more; what gnuplot printed is kept for
  /// Finish. Throws as RunGnuplot if gnuplot ends first (its exit status and messages), and
  /// PlotsCancelled as there.
  void SendAndAwait(const std::string& text, const std::string& line,
                    const std::function<bool()>& cancelled = {});

  /// Sends `script` after what was sent, closes gnuplot's stdin and waits for it to exit: returns
  /// (all gnuplot printed) and throws as RunGnuplot.
  std::string Finish(const std::string& script, const std::function<bool()>& cancelled = {});

 private:
  // sends what is pending and reads what gnuplot prints into output_: until it prints the line
  // `line` (true), or with `line` empty until it closes its end, stdin closed once all is sent
  // (false, as when gnuplot ends first); kills gnuplot and throws PlotsCancelled on `cancelled`
  bool Pump(const std::string& line, const std::function<bool()>& cancelled);
  // waits for gnuplot's exit: its output without the markers, or OutputError
  std::string Reap();

  std::string file_;
  std::string error_;  // gnuplot could not start
  pid_t pid_{-1};
  int fd_{-1};
  bool stdin_closed_{false};
  std::string pending_;      // sent by Pump
  std::string output_;       // what gnuplot printed
  std::size_t searched_{0};  // output_ up to here searched for an awaited line
};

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
