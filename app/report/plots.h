#pragma once
/// Plots of one run, drawn by gnuplot from the run's log.csv (the columns TickLog writes, found by
/// name in the header row), or from its rows as the log writes them (RunPlots::ObserveRows). Each
/// PNG is written by gnuplot as "<name>.partial" and renamed into place only when every plot has
/// been drawn, so a failure leaves no plot that looks finished.
///
///   tracking.png        target, expected and measured end effector per axis x/y/z [m] over t [s]
///   tracking_error.png  |target − ee| and |expected − ee| [m] with the coupling's deadband
///   force.png           |contact force| [N]; |feedback| and |feedback_raw| [N] with the
///                       saturation limit; ticks in contact shaded on every time plot
///   joints.png          q and q_cmd per joint [rad] with the joint's limits
///
/// Needs `gnuplot` (Debian gnuplot-nox, 5.4 or later, pngcairo terminal) on PATH.

#include <atomic>
#include <functional>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "app/report/atomic_file.h"
#include "app/report/csv_log_writer.h"
#include "app/report/gnuplot.h"  // PlotsCancelled
#include "core/types.h"

namespace teleop::app {

/// What the plots need to know that the log does not hold, and the image size.
struct PlotSpec {
  /// The coupling's radial deadband [m], drawn on tracking_error.png: |expected − ee| is what the
  /// coupling sees with `haptics.reference: expected`. [0, 0.1].
  double deadband_m{0.004};
  /// The device's force limit [N], drawn on force.png. (0, 100].
  double max_force_n{3.3};
  /// Joint limits [rad] in the log's q/<joint> column order (the chain's joint order); finite,
  /// lower ≤ upper.
  JointVector lower_rad{JointVector::Zero()};
  JointVector upper_rad{JointVector::Zero()};
  /// Size of every PNG [px], each in [64, 8192].
  int width_px{1200};
  int height_px{800};

  /// "" when valid, else the field and its expected range.
  std::string Validate() const;
};

/// Which samples WritePlots draws.
enum class PlotResolution {
  /// Per series its first, lowest, highest and last sample of every pixel column of its panel
  /// (app/report/series_decimation.h, PixelColumnDecimator): every peak is drawn, and gnuplot
  /// reads at most four points per pixel column whatever the run's length; the contact band
  /// keeps every change of contact/in exactly (M4 as well when it changes more than twice a pixel
  /// column on average).
  kPixelColumns,
  /// Every logged sample: the reference the decimated plots are compared with (tests).
  kEverySample,
};

/// How WritePlots draws (the defaults are what `teleop run` does).
struct PlotDrawing {
  PlotResolution resolution{PlotResolution::kPixelColumns};
  /// gnuplot prints, after each panel, "axes <file> <x_min> <x_max> <y_min> <y_max> <left_px>
  /// <right_px>" (GPVAL_X_MIN, GPVAL_X_MAX, GPVAL_Y_MIN, GPVAL_Y_MAX, GPVAL_TERM_XMIN,
  /// GPVAL_TERM_XMAX: the ranges it chose and the plot area across the image, in pixels); WritePlots
  /// returns these lines, in panel order per gnuplot process.
  bool print_axes{false};
  /// Preloaded into every gnuplot to write its PNGs faster (GnuplotProcess; "" for libpng's own
  /// compression): the pixels are the same either way.
  std::string png_library{GnuplotPngLibrary()};
};

/// The files WritePlots writes into its directory, in the order it writes them.
std::vector<std::string> PlotFileNames();

/// Draws every plot of PlotFileNames() from `log_csv_path` into `plots_dir` (created if missing),
/// replacing earlier plots of the same names. Throws std::invalid_argument if spec.Validate()
/// fails, and OutputError (app/report/atomic_file.h), naming the file, if the log cannot be read
/// or lacks a column, if gnuplot is missing or fails, or if a plot cannot be moved into place;
/// no "*.partial" file is left behind. `cancelled` (optional) is asked every 20 ms while gnuplot
/// draws: once it returns true, gnuplot is stopped and PlotsCancelled thrown, leaving no new plot.
///
/// The log is read once, streaming (memory O(width_px), whatever its length); its first and last
/// t span every time plot's x axis, the plot area of the time plots is fixed at 96 px from the
/// left and 192 px from the right edge (the legend's room), and two gnuplots draw the four plots
/// from the series as datablocks (shortest round-trip numbers), each handed the next plot as it
/// is free, the costliest first. Returns the lines PlotDrawing::print_axes asks for ("" without).
std::string WritePlots(const std::string& log_csv_path, const std::string& plots_dir,
                       const PlotSpec& spec, const std::function<bool()>& cancelled = {},
                       const PlotDrawing& drawing = {});

/// WritePlots in two steps around other work, with its gnuplots started before the log is
/// complete: construct it when the run starts (its gnuplot starts and loads its terminal and
/// fonts while the run goes on), Start once log.csv is complete, Finish when the plots are due.
/// With ObserveRows, the series are decimated from the rows as the log writes them, so Start
/// need not read log.csv. Destroyed before Finish returned, it kills its gnuplot and removes
/// every "*.partial" file.
class RunPlots {
 public:
  /// Throws std::invalid_argument if spec.Validate() fails. A gnuplot that cannot start is
  /// thrown by Finish (as WritePlots throws it).
  explicit RunPlots(const PlotSpec& spec, const PlotDrawing& drawing = {});
  RunPlots(const RunPlots&) = delete;
  RunPlots& operator=(const RunPlots&) = delete;
  ~RunPlots();

  /// What to give the log (CsvLogWriter::ObserveRows) to plot its rows as they are written:
  /// `columns` are the log's, and [t_first, t_last] the span of t the rows are expected to cover
  /// (a run's planned first and last logged tick), which places the pixel columns before the
  /// rows come. Start draws from the observed rows only if their first and last t are exactly
  /// t_first and t_last, and reads log.csv otherwise (a run stopped early): the plots are the
  /// same either way, as the observed numbers are those the file holds. The observer must not be
  /// called after Start; it does nothing if `columns` lack one the plots need (Start then reads
  /// the file, and names what it lacks).
  CsvLogWriter::RowObserver ObserveRows(const std::vector<std::string>& columns, double t_first,
                                        double t_last);

  /// Hands the plots to gnuplot, on a thread of its own, from the observed rows or else from
  /// reading `log_csv_path`: returns at once. Finish throws what WritePlots throws for the log
  /// and the folder.
  void Start(const std::string& log_csv_path, const std::string& plots_dir);

  /// Whether the plots Start began are drawn from observed rows (else from log.csv); valid
  /// after Finish.
  bool drew_observed_rows() const { return drew_observed_rows_; }

  /// Waits for the plots Start began and renames them into place; returns and throws as
  /// WritePlots (`cancelled` as there).
  std::string Finish(const std::function<bool()>& cancelled = {});

 private:
  void Prepare(const std::string& log_csv_path, const std::string& plots_dir);

  struct Observed;  // the rows seen through ObserveRows

  PlotSpec spec_;
  PlotDrawing drawing_;
  std::unique_ptr<Observed> observed_;
  bool drew_observed_rows_{false};
  std::vector<std::string> paths_;
  std::vector<std::string> script_files_;
  PartialFiles pngs_;     // renamed into place by Finish
  PartialFiles scripts_;  // always removed
  std::future<void> preparing_;
  std::atomic<bool> cancel_{false};  // Finish was asked to stop: the drawing stops
  // last, so destroyed first: no gnuplot still writes when the partial files are removed
  std::vector<std::unique_ptr<GnuplotProcess>> processes_;
};

}  // namespace teleop::app
