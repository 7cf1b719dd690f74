#include "app/run/output_estimate.h"

#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "app/scenario/yaml_fields.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

// Bytes per logged value, the comma included. Measured on the shipped scenarios' log.csv
// (body bytes / rows / columns): box_press 15.8, seiko_press 15.4, free_motion 15.0,
// tremor_filtering 15.0, rrmc_circle 13.5; a value is at most 24 characters (std::to_chars'
// shortest round trip, app/report/csv_log_writer.cc), so 17 is a little above every measured run.
constexpr double kLogBytesPerValue = 17.0;
// run.mcap / log.csv, measured on the same runs: zstd 0.35 to 0.57, lz4 0.61 (box_press),
// uncompressed 1.89 (box_press: CDR doubles plus the message and chunk headers)
constexpr double kMcapRatioZstd = 0.6;
constexpr double kMcapRatioLz4 = 0.7;
constexpr double kMcapRatioNone = 2.0;
// video.mp4 per frame: a bound of 1/32 of the raw RGB frame (28.8 kB at 640x480); box_press
// measured 540 B a frame (138 kB for 255 frames, libx264 veryfast, app/render/video_encoder.cc).
constexpr double kVideoBytesPerPixel = 3.0 / 32.0;
// ffmpeg's -movflags +faststart writes the file a second time to move its index to the front
constexpr double kVideoRewriteFactor = 2.0;
// summary.json, scenario.resolved.yaml, plots/*.png (about 250 kB) and report.html (about 0.9 MB,
// its series decimated to a fixed width whatever the run's length): a fixed allowance
constexpr double kOtherBytes = 16e6;
// the plots' peak memory, whatever the log's length: app/report/plots.cc hands gnuplot at most
// four points per pixel column of each series (PixelColumnDecimator), and its gnuplot peaked at
// 27.4-28.0 MB for box_press at 8.5, 60 and 240 s of log
constexpr double kPlotMemoryBytes = 40e6;
// the disk must hold the estimate times this, plus kDiskSlackBytes
constexpr double kDiskMargin = 1.1;
constexpr double kDiskSlackBytes = 16e6;

double McapRatio(McapCompression compression) {
  switch (compression) {
    case McapCompression::kZstd:
      return kMcapRatioZstd;
    case McapCompression::kLz4:
      return kMcapRatioLz4;
    case McapCompression::kNone:
      return kMcapRatioNone;
  }
  return kMcapRatioNone;
}

std::string FormatCount(double n) {
  char text[32];
  if (n >= 1e6) {
    std::snprintf(text, sizeof(text), "%.3g", n);
  } else {
    std::snprintf(text, sizeof(text), "%.0f", n);
  }
  return text;
}

}  // namespace

OutputEstimate EstimateOutputs(const Scenario& scenario, const RunOptions& options,
                               std::size_t log_columns) {
  OutputEstimate e;
  if (!std::isfinite(scenario.duration_s) || !options.write_outputs) return e;
  e.bounded = true;
  const double ticks = std::round(scenario.duration_s * scenario.rates.haptic_hz);
  if (options.write_log) {
    e.log_rows = std::ceil(ticks / std::max(1, scenario.rates.log_every));
    e.log_columns = log_columns;
    e.log_bytes = e.log_rows * static_cast<double>(log_columns) * kLogBytesPerValue;
    if (options.mcap) e.mcap_bytes = e.log_bytes * McapRatio(options.mcap_compression);
    if (options.plots) e.memory_bytes = kPlotMemoryBytes;
  }
  // as RunScenario decides it
  const bool render = (options.render || scenario.render.enabled) && options.video && !options.view;
  if (render) {
    const double frames = std::ceil(scenario.duration_s * scenario.render.fps);
    e.video_bytes = frames * scenario.render.width * scenario.render.height * kVideoBytesPerPixel *
                    kVideoRewriteFactor;
  }
  e.other_bytes = kOtherBytes;
  return e;
}

std::optional<double> FreeDiskBytes(const std::string& dir) {
  std::error_code error;
  fs::path p = fs::absolute(dir.empty() ? "." : dir, error);
  if (error) return std::nullopt;
  while (!fs::exists(p, error)) {
    if (p == p.parent_path()) return std::nullopt;
    p = p.parent_path();
  }
  struct statvfs s {};
  if (statvfs(p.c_str(), &s) != 0) return std::nullopt;
  return static_cast<double>(s.f_bavail) * static_cast<double>(s.f_frsize);
}

std::optional<double> AvailableMemoryBytes() {
  std::ifstream in("/proc/meminfo");
  std::string key;
  double kb = 0.0;
  std::string unit;
  while (in >> key >> kb >> unit) {
    if (key == "MemAvailable:") return kb * 1024.0;
  }
  return std::nullopt;
}

std::string FormatBytes(double bytes) {
  static const char* const kUnits[] = {"B", "kB", "MB", "GB", "TB", "PB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 5) {
    bytes /= 1000.0;
    ++u;
  }
  char text[32];
  std::snprintf(text, sizeof(text), bytes >= 10.0 || u == 0 ? "%.0f %s" : "%.1f %s", bytes,
                kUnits[u]);
  return text;
}

void CheckOutputsFit(const OutputEstimate& estimate, const std::string& out_dir,
                     std::optional<double> free_disk_bytes,
                     std::optional<double> available_memory_bytes) {
  if (!estimate.bounded) return;
  const double disk = estimate.disk_bytes();
  const bool disk_short =
      free_disk_bytes && disk * kDiskMargin + kDiskSlackBytes > *free_disk_bytes;
  const bool memory_short =
      available_memory_bytes && estimate.memory_bytes > *available_memory_bytes;
  if (!disk_short && !memory_short) return;

  std::string parts;
  const auto part = [&parts](const std::string& text) {
    parts += (parts.empty() ? "" : ", ") + text;
  };
  if (estimate.log_bytes > 0.0) {
    part("log.csv " + FormatCount(estimate.log_rows) + " rows × " +
         std::to_string(estimate.log_columns) + " columns ≈ " + FormatBytes(estimate.log_bytes));
  }
  if (estimate.mcap_bytes > 0.0) part("run.mcap ≈ " + FormatBytes(estimate.mcap_bytes));
  if (estimate.video_bytes > 0.0) part("video.mp4 ≈ " + FormatBytes(estimate.video_bytes));
  std::string message = out_dir + ": ";
  std::string advice;
  if (disk_short) {
    message += "this run would write about " + FormatBytes(disk) + " (" + parts +
               ") and the disk has " + FormatBytes(*free_disk_bytes) + " free";
    advice = "log fewer rows (rates.log_every), shorten duration_s";
    if (estimate.mcap_bytes > 0.0) advice += ", pass --no-mcap";
    if (estimate.video_bytes > 0.0) advice += ", render fewer frames (render.fps)";
  }
  if (memory_short) {
    message += std::string(disk_short ? "; and its " : "its ") + "plots would need about " +
               FormatBytes(estimate.memory_bytes) + " of memory (gnuplot) and " +
               FormatBytes(*available_memory_bytes) + " is available";
    // a fixed amount: a shorter log would not make it smaller
    advice += advice.empty() ? "pass --no-plots" : ", pass --no-plots";
  }
  // "a, b, c" -> "a, b or c"
  const std::size_t last = advice.rfind(", ");
  if (last != std::string::npos) advice.replace(last, 2, " or ");
  throw ScenarioError(message + "; " + advice);
}

}  // namespace teleop::app
