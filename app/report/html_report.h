#pragma once
/// report.html of one run: one self-contained page (it opens from file:// with no network: its
/// script, its style, Chart.js and the data are inlined; only the video is a relative link to
/// video.mp4 beside it) that shows
///   - the scenario's name, the version and commit of the binary (app/build_info.h), the date;
///   - the expectations (ok / FAIL, value, bounds, reason), the warnings, and every figure of
///     summary.json, grouped as summary.json groups them (variants too);
///   - with a log.csv: interactive charts of the log (Chart.js 3; wheel or shift-drag zooms the
///     time axis of every chart at once, drag pans, double-click or "reset zoom" resets, hover
///     shows the values): tracking per axis (target, expected, ee), |target − ee| and
///     |expected − ee| with the deadband, |contact force|, |feedback| and |feedback_raw| with the
///     force limit, q and q_cmd per joint with its limits, and with seiko/ columns SEIKO's normal
///     forces (target, request, measured) and its equilibrium residual; the ticks in contact
///     shaded on every chart. Without a log.csv, a line saying no log was kept (and no Chart.js);
///   - with a video.mp4: a <video> of it;
///   - scenario.resolved.yaml as text.
///
/// The log is read once, streaming, row by row, and every plotted series is decimated to at
/// most `max_columns` min/max columns (app/report/series_decimation.h; a log of at most
/// 2 · max_columns rows is kept whole), so a 10-minute 1 kHz log makes a page of the same size as
/// a 10-second one and is never held in memory.
///
/// The page's script sets window.teleopReport = {charts: N, rendered: R, errors: [...]}: the
/// number of charts, how many have drawn (R reaches N once all have), and every script error, so a
/// test in a browser can tell that the page worked.

#include <cstddef>
#include <string>

#include "app/report/plots.h"

namespace teleop::app {

struct RunReportSpec {
  /// The run's folder: summary.json and scenario.resolved.yaml must be there; log.csv and
  /// video.mp4 are shown when present.
  std::string run_dir;
  /// The deadband, the force limit and the joint limits, as for the PNG plots (width and height
  /// are not used).
  PlotSpec plot;
  /// When the report was written, as shown ("2026-12-17 19:20:00 UTC"); "" : now (UTC).
  std::string date;
  /// Min/max columns per series, ≥ 2.
  std::size_t max_columns{2000};
};

/// "report.html".
const char* ReportFileName();

/// The page's text for `spec`. Throws std::invalid_argument if spec.plot.Validate() fails, and
/// OutputError naming the file if summary.json or scenario.resolved.yaml cannot be read, or the
/// log lacks a column the charts need (as WritePlots names them).
std::string RunReportHtml(const RunReportSpec& spec);

/// Writes RunReportHtml(spec) to <run_dir>/report.html atomically (app/report/atomic_file.h).
/// Throws as RunReportHtml, and OutputError naming report.html if it cannot be written.
void WriteRunReport(const RunReportSpec& spec);

// The pieces every report page shares (the study report's too).

/// The page up to and including <body>: doctype, charset, `title`, the inlined style.
std::string HtmlPageStart(const std::string& title);
/// `text` as a JSON string (quoted) that is safe inside a <script> block: '<' is written \u003c.
std::string JsonStringInHtml(const std::string& text);
/// "now" as "YYYY-MM-DD HH:MM:SS UTC".
std::string UtcNow();
/// A number as the reports show it: up to 6 significant digits; NaN "not measured".
std::string FormatFigure(double value);

}  // namespace teleop::app
