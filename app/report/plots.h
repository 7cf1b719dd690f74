#pragma once
/// Plots of one run, drawn by gnuplot from the run's log.csv (the columns TickLog writes, found by
/// name in the header row). Each PNG is written by gnuplot as "<name>.partial" and renamed into
/// place only when every plot has been drawn, so a failure leaves no plot that looks finished.
///
///   tracking.png        target, expected and measured end effector per axis x/y/z [m] over t [s]
///   tracking_error.png  |target − ee| and |expected − ee| [m] with the coupling's deadband
///   force.png           |contact force| [N]; |feedback| and |feedback_raw| [N] with the
///                       saturation limit; ticks in contact shaded on every time plot
///   joints.png          q and q_cmd per joint [rad] with the joint's limits
///
/// Needs `gnuplot` (Debian gnuplot-nox, 5.4 or later, pngcairo terminal) on PATH.

#include <functional>
#include <string>
#include <vector>

#include "app/report/atomic_file.h"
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

/// The files WritePlots writes into its directory, in the order it writes them.
std::vector<std::string> PlotFileNames();

/// Draws every plot of PlotFileNames() from `log_csv_path` into `plots_dir` (created if missing),
/// replacing earlier plots of the same names. Throws std::invalid_argument if spec.Validate()
/// fails, and OutputError (app/report/atomic_file.h), naming the file, if the log cannot be read
/// or lacks a column, if gnuplot is missing or fails, or if a plot cannot be moved into place;
/// no "*.partial" file is left behind. `cancelled` (optional) is asked every 20 ms while gnuplot
/// draws: once it returns true, gnuplot is stopped and PlotsCancelled thrown, leaving no new plot.
void WritePlots(const std::string& log_csv_path, const std::string& plots_dir, const PlotSpec& spec,
                const std::function<bool()>& cancelled = {});

}  // namespace teleop::app
