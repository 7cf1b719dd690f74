#pragma once
/// What a run will write, estimated before it writes anything, and the check that the output
/// folder's file system (and the memory, for what is held there) can take it.
///
/// The estimate is slightly pessimistic, from measured shipped runs (the constants in
/// output_estimate.cc say where each comes from):
///   log.csv      rows = duration_s · haptic_hz / log_every, times columns, times kLogBytesPerValue
///   run.mcap     log.csv times its measured ratio for the chosen compression (unless --no-mcap)
///   video.mp4    render.fps · duration_s frames times a per-frame bound, twice (ffmpeg's
///                +faststart rewrites the file at the end)
///   the rest     summary.json, scenario.resolved.yaml, plots/*.png, report.html: a fixed allowance
///   memory       the plots: gnuplot, a fixed amount whatever the log's length (it gets at
///                most four points per pixel column of each series, app/report/plots.h); nothing
///                grows with the run (log, run.mcap, the report and the video stream to disk)
/// An endless run (duration_s: .inf) has no total: it is not estimated (bounded is false) and
/// never refused, as its log streams to disk until it is stopped.

#include <cstddef>
#include <optional>
#include <string>

#include "app/run/scenario_runner.h"
#include "app/scenario/scenario.h"

namespace teleop::app {

struct OutputEstimate {
  bool bounded{false};  ///< false: an endless run, nothing estimated
  double log_rows{0.0};
  std::size_t log_columns{0};
  double log_bytes{0.0};
  double mcap_bytes{0.0};
  double video_bytes{0.0};
  double other_bytes{0.0};   ///< summary, resolved YAML, plots, report
  double memory_bytes{0.0};  ///< the plots' peak memory (gnuplot), 0 without plots
  double disk_bytes() const { return log_bytes + mcap_bytes + video_bytes + other_bytes; }
};

/// What RunScenario(scenario, options) writes, for a log of `log_columns` columns.
OutputEstimate EstimateOutputs(const Scenario& scenario, const RunOptions& options,
                               std::size_t log_columns);

/// The bytes an unprivileged process may still write on the file system that holds `dir` (the
/// nearest existing ancestor of it, as the run creates the missing ones); nullopt if unknown.
std::optional<double> FreeDiskBytes(const std::string& dir);

/// The memory available to a new process (MemAvailable of /proc/meminfo); nullopt if unknown.
std::optional<double> AvailableMemoryBytes();

/// Throws ScenarioError (exit 2: the run is refused before anything is written, as the other
/// up-front checks of RunScenario are) if the estimate, with a margin (kDiskMargin), exceeds
/// `free_disk_bytes`, or the plots' memory exceeds `available_memory_bytes`. The message names
/// `out_dir`, gives the estimate by file and what is free, and what to change. An unknown free
/// value (nullopt) is not checked; an unbounded estimate never throws.
void CheckOutputsFit(const OutputEstimate& estimate, const std::string& out_dir,
                     std::optional<double> free_disk_bytes,
                     std::optional<double> available_memory_bytes);

/// "61 GB", "3.2 MB", "512 B": decimal units, two or three significant digits.
std::string FormatBytes(double bytes);

}  // namespace teleop::app
