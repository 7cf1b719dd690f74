// What compressing a run's four plots costs (the image data of tracking, tracking_error, force and
// joints.png, 1200x800 RGB, as pngcairo draws them): PngDeflate (app/report/png_deflate.h, what
// libteleop_gnuplot_png.so writes) against zlib's compress2 at level 1 (its fastest) and 3 (what
// the library set before), on the same scanlines with the None filter. The plots of box_press
// and of tremor_filtering (its dense tremor the costliest to compress) are drawn once, outside
// the timing. Counter "bytes": the four streams together.
//   build/tests/bench/png_deflate_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <zlib.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/model/source_tree.h"
#include "app/report/plots.h"
#include "app/report/png_deflate.h"
#include "app/run/rig_model.h"
#include "app/run/scenario_runner.h"
#include "app/scenario/scenario_loader.h"

namespace teleop::app {
namespace {

struct Scanlines {
  std::size_t width_px;
  std::size_t height;
  std::vector<std::uint8_t> bytes;  // every scanline: filter type 0, then width_px RGB pixels
};

std::uint32_t BigEndian32(const std::vector<std::uint8_t>& b, std::size_t at) {
  return std::uint32_t{b[at]} << 24 | std::uint32_t{b[at + 1]} << 16 |
         std::uint32_t{b[at + 2]} << 8 | b[at + 3];
}

// the scanlines of a PNG the library wrote (8-bit RGB, every row with the None filter)
Scanlines ReadScanlines(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  const std::vector<std::uint8_t> png((std::istreambuf_iterator<char>(file)), {});
  Scanlines image{0, 0, {}};
  std::vector<std::uint8_t> idat;
  for (std::size_t at = 8; at + 12 <= png.size();) {
    const std::uint32_t length = BigEndian32(png, at);
    const std::string type(png.begin() + static_cast<long>(at) + 4,
                           png.begin() + static_cast<long>(at) + 8);
    if (type == "IHDR") {
      image.width_px = BigEndian32(png, at + 8);
      image.height = BigEndian32(png, at + 12);
    }
    if (type == "IDAT") idat.insert(idat.end(), &png[at + 8], &png[at + 8] + length);
    at += 12 + length;
  }
  image.bytes.resize(image.height * (1 + 3 * image.width_px));
  uLongf size = static_cast<uLongf>(image.bytes.size());
  if (uncompress(image.bytes.data(), &size, idat.data(), static_cast<uLong>(idat.size())) != Z_OK ||
      size != image.bytes.size()) {
    throw std::runtime_error(path + ": not an 8-bit RGB PNG");
  }
  for (std::size_t y = 0; y < image.height; ++y) {
    if (image.bytes[y * (1 + 3 * image.width_px)] != 0) {
      throw std::runtime_error(path + ": a row with a filter other than None");
    }
  }
  return image;
}

// the four plots of `scenario_name` as shipped, drawn once
const std::vector<Scanlines>& Plots(const std::string& scenario_name) {
  static std::map<std::string, std::vector<Scanlines>> drawn;
  std::vector<Scanlines>& plots = drawn[scenario_name];
  if (!plots.empty()) return plots;
  const Scenario scenario =
      LoadScenario(SourceTreeRoot() + "/scenarios/" + scenario_name + ".yaml");
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("teleop_png_deflate_bench_" + scenario_name))
          .string();
  RunOptions options;
  options.out_dir = dir;
  options.plots = false;
  options.report = false;
  RunScenario(scenario, options);
  PlotDrawing drawing;
  drawing.png_library = TELEOP_GNUPLOT_PNG_LIBRARY;
  WritePlots(dir + "/log.csv", dir + "/plots", PlotSpecOf(scenario, *RigModel::Build(scenario)), {},
             drawing);
  for (const std::string& name : PlotFileNames()) {
    plots.push_back(ReadScanlines(dir + "/plots/" + name));
  }
  std::filesystem::remove_all(dir);
  return plots;
}

void BM_PngDeflate(benchmark::State& state, const std::string& scenario) {
  const std::vector<Scanlines>& plots = Plots(scenario);
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    for (const Scanlines& image : plots) {
      PngDeflate deflate(image.width_px, 3);
      for (std::size_t y = 0; y < image.height; ++y) {
        deflate.AddRow(&image.bytes[y * (1 + 3 * image.width_px) + 1]);
      }
      bytes += deflate.Finish().size();
    }
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

void BM_Zlib(benchmark::State& state, const std::string& scenario, int level) {
  const std::vector<Scanlines>& plots = Plots(scenario);
  std::vector<std::uint8_t> out;
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    for (const Scanlines& image : plots) {
      out.resize(compressBound(static_cast<uLong>(image.bytes.size())));
      uLongf size = static_cast<uLongf>(out.size());
      compress2(out.data(), &size, image.bytes.data(), static_cast<uLong>(image.bytes.size()),
                level);
      bytes += size;
    }
    benchmark::DoNotOptimize(bytes);
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}

BENCHMARK_CAPTURE(BM_PngDeflate, box_press, std::string("box_press"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Zlib, box_press_level_1, std::string("box_press"), 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Zlib, box_press_level_3, std::string("box_press"), 3)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PngDeflate, tremor_filtering, std::string("tremor_filtering"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Zlib, tremor_filtering_level_1, std::string("tremor_filtering"), 1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Zlib, tremor_filtering_level_3, std::string("tremor_filtering"), 3)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace teleop::app

BENCHMARK_MAIN();
