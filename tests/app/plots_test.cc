// WritePlots on a small synthetic log.csv with the runner's own columns: every PNG appears at the
// spec's size, and every failure (no log, a missing column, no gnuplot, gnuplot failing, a bad
// spec) is an error that names the file and leaves nothing behind.
#include "app/report/plots.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/report/atomic_file.h"
#include "app/report/csv_log_writer.h"
#include "app/report/gnuplot.h"
#include "app/run/tick_log.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kExpectedPlots{"tracking.png", "tracking_error.png", "force.png",
                                              "joints.png"};

// a fresh, empty directory of the test's own
std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/plots_test_" + name;
  fs::remove_all(dir);
  CreateDirectories(dir);
  return dir;
}

const SerialChain& Chain() {
  static const SerialChain chain = LoadUrdfChain(DefaultUrdfPath());
  return chain;
}

// the columns `teleop run` writes, from the same TickLog the runner uses
std::vector<std::string> LogColumns() { return TickLog(Chain()).columns(); }

// `rows` rows of smooth made-up values for `columns`; in contact for the middle third
std::string SyntheticLog(const std::vector<std::string>& columns, int rows) {
  std::string csv;
  for (std::size_t c = 0; c < columns.size(); ++c) csv += (c ? "," : "") + columns[c];
  csv += "\n";
  char number[32];
  for (int i = 0; i < rows; ++i) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      double value = 0.01 * std::sin(0.05 * i + static_cast<double>(c));
      if (columns[c] == "t") value = 0.001 * i;
      if (columns[c] == "contact/in") value = (i >= rows / 3 && i < 2 * rows / 3) ? 1.0 : 0.0;
      std::snprintf(number, sizeof(number), "%.17g", value);
      csv += (c ? "," : "") + std::string(number);
    }
    csv += "\n";
  }
  return csv;
}

std::string WriteLog(const std::string& dir, const std::string& csv) {
  const std::string path = dir + "/log.csv";
  std::ofstream(path, std::ios::binary) << csv;
  return path;
}

PlotSpec SmallSpec() {
  PlotSpec spec;
  spec.lower_rad = Chain().lower_limits();
  spec.upper_rad = Chain().upper_limits();
  spec.width_px = 480;
  spec.height_px = 360;
  return spec;
}

std::vector<unsigned char> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::uint32_t BigEndian32(const std::vector<unsigned char>& bytes, std::size_t at) {
  return (std::uint32_t{bytes[at]} << 24) | (std::uint32_t{bytes[at + 1]} << 16) |
         (std::uint32_t{bytes[at + 2]} << 8) | std::uint32_t{bytes[at + 3]};
}

// every file in `dir` whose name ends with `suffix`
std::vector<std::string> FilesEndingWith(const std::string& dir, const std::string& suffix) {
  std::vector<std::string> found;
  if (!fs::exists(dir)) return found;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.size() >= suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0) {
      found.push_back(name);
    }
  }
  return found;
}

std::string ErrorOf(const std::string& log, const std::string& plots_dir, const PlotSpec& spec) {
  try {
    WritePlots(log, plots_dir, spec);
  } catch (const OutputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "WritePlots did not throw OutputError";
  return {};
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// sets PATH for the scope of the object
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& path) {
    const char* old = std::getenv("PATH");
    had_ = old != nullptr;
    if (had_) old_ = old;
    setenv("PATH", path.c_str(), 1);
  }
  ~ScopedPath() {
    if (had_) {
      setenv("PATH", old_.c_str(), 1);
    } else {
      unsetenv("PATH");
    }
  }

 private:
  bool had_{false};
  std::string old_;
};

// a PNG as its bytes say (ISO/IEC 15948): its chunks' types in order (every chunk's CRC checked),
// the zlib stream's FLEVEL field (RFC 1950, 2.2: 0 for zlib's levels 0-1, 1 for 2-5, 2 for 6, 3
// for 7-9), every row's filter type, and the pixels with the filters undone. Only what cairo
// writes: 8-bit RGB or RGBA, not interlaced.
struct DecodedPng {
  std::vector<std::string> chunks;
  int channels{0};
  int zlib_level_field{-1};
  std::vector<int> row_filters;
  std::vector<unsigned char> pixels;
};

DecodedPng DecodePng(const std::string& path) {
  const std::vector<unsigned char> bytes = ReadBytes(path);
  DecodedPng png;
  std::uint32_t width = 0, height = 0;
  std::size_t channels = 0;
  std::vector<unsigned char> idat;
  for (std::size_t at = 8; at + 12 <= bytes.size();) {
    const std::uint32_t length = BigEndian32(bytes, at);
    const std::string type(bytes.begin() + static_cast<long>(at) + 4,
                           bytes.begin() + static_cast<long>(at) + 8);
    const auto data = bytes.begin() + static_cast<long>(at) + 8;
    png.chunks.push_back(type);
    // the CRC covers the type and the data (ISO/IEC 15948, 5.3)
    EXPECT_EQ(BigEndian32(bytes, at + 8 + length),
              crc32(0, &bytes[at + 4], static_cast<uInt>(4 + length)))
        << path << ": " << type << "'s CRC";
    if (type == "IHDR") {
      width = BigEndian32(bytes, at + 8);
      height = BigEndian32(bytes, at + 12);
      EXPECT_EQ(bytes[at + 16], 8) << path << ": bit depth";
      channels = bytes[at + 17] == 6 ? 4 : 3;
      png.channels = static_cast<int>(channels);
      EXPECT_EQ(bytes[at + 20], 0) << path << ": interlaced";
    } else if (type == "IDAT") {
      idat.insert(idat.end(), data, data + length);
    }
    at += 12 + length;
  }
  if (idat.size() < 2) {
    ADD_FAILURE() << path << ": no image data";
    return png;
  }
  png.zlib_level_field = idat[1] >> 6;
  const std::size_t stride = width * channels;
  std::vector<unsigned char> rows(height * (stride + 1));
  uLongf size = static_cast<uLongf>(rows.size());
  if (uncompress(rows.data(), &size, idat.data(), static_cast<uLong>(idat.size())) != Z_OK ||
      size != rows.size()) {
    ADD_FAILURE() << path << ": image data does not inflate to " << rows.size() << " bytes";
    return png;
  }
  png.pixels.assign(height * stride, 0);
  for (std::size_t y = 0; y < height; ++y) {
    const int filter = rows[y * (stride + 1)];
    png.row_filters.push_back(filter);
    const unsigned char* in = &rows[y * (stride + 1) + 1];
    unsigned char* out = &png.pixels[y * stride];
    const unsigned char* up = y > 0 ? out - stride : nullptr;
    for (std::size_t x = 0; x < stride; ++x) {
      const int a = x >= channels ? out[x - channels] : 0;
      const int b = up ? up[x] : 0;
      const int c = up && x >= channels ? up[x - channels] : 0;
      int predicted = 0;
      if (filter == 1) predicted = a;
      if (filter == 2) predicted = b;
      if (filter == 3) predicted = (a + b) / 2;
      if (filter == 4) {
        const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
        predicted = pa <= pb && pa <= pc ? a : (pb <= pc ? b : c);
      }
      out[x] = static_cast<unsigned char>(in[x] + predicted);
    }
  }
  return png;
}

TEST(PlotsTest, WritesEveryPlotAsAPngOfTheSpecSize) {
  const std::string dir = FreshDir("ok");
  const std::string log = WriteLog(dir, SyntheticLog(LogColumns(), 300));
  const std::string plots = dir + "/plots";
  // an earlier, broken plot is replaced
  CreateDirectories(plots);
  std::ofstream(plots + "/tracking.png") << "stale";

  EXPECT_EQ(PlotFileNames(), kExpectedPlots);
  WritePlots(log, plots, SmallSpec());
  // PNG signature (ISO/IEC 15948 §5.2), then the IHDR chunk: length 13, "IHDR", width, height
  const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  for (const std::string& name : kExpectedPlots) {
    SCOPED_TRACE(name);
    const std::vector<unsigned char> png = ReadBytes(plots + "/" + name);
    ASSERT_GE(png.size(), 24u);
    EXPECT_TRUE(std::equal(signature, signature + 8, png.begin()));
    EXPECT_EQ(std::string(png.begin() + 12, png.begin() + 16), "IHDR");
    EXPECT_EQ(BigEndian32(png, 16), 480u);
    EXPECT_EQ(BigEndian32(png, 20), 360u);
  }
  EXPECT_EQ(FilesEndingWith(plots, ".png").size(), kExpectedPlots.size());
  EXPECT_TRUE(FilesEndingWith(plots, ".partial").empty());
}

// "axes <file> <x_min> <x_max> <y_min> <y_max> <left_px> <right_px>" lines, by file, in order
std::map<std::string, std::vector<std::vector<double>>> AxesByFile(const std::string& lines) {
  std::map<std::string, std::vector<std::vector<double>>> axes;
  std::istringstream in(lines);
  std::string word, file;
  while (in >> word >> file) {
    EXPECT_EQ(word, "axes");
    std::vector<double> values(6);
    for (double& v : values) in >> v;
    axes[file].push_back(values);
  }
  return axes;
}

TEST(PlotsTest, DecimatedPlotsHaveTheSizeAndAxesOfEverySampleAndTheOldPlotArea) {
  // 6000 rows on a 480 px image (191 px of plot area: about 31 samples a pixel column), with
  // single-sample spikes that set the y ranges: a plot that lost one would have other axes
  const std::string dir = FreshDir("axes");
  const std::vector<std::string> columns = LogColumns();
  const int rows = 6000;
  std::string csv = SyntheticLog(columns, rows);
  std::vector<std::string> lines;
  for (std::size_t start = 0; start < csv.size();) {
    const std::size_t end = csv.find('\n', start);
    lines.push_back(csv.substr(start, end - start));
    start = end + 1;
  }
  const auto set = [&](int row, const std::string& name, double value) {
    std::vector<std::string> fields;
    std::string& line = lines[static_cast<std::size_t>(row) + 1];
    for (std::size_t start = 0;;) {
      const std::size_t comma = line.find(',', start);
      fields.push_back(line.substr(start, comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    const auto at = std::find(columns.begin(), columns.end(), name) - columns.begin();
    char number[32];
    std::snprintf(number, sizeof(number), "%.17g", value);
    fields[static_cast<std::size_t>(at)] = number;
    line.clear();
    for (std::size_t f = 0; f < fields.size(); ++f) line += (f ? "," : "") + fields[f];
  };
  set(1234, "ee/x", 0.7);
  set(4321, "target/z", -0.9);
  set(2999, "contact/fz", 42.0);
  set(777, "feedback_raw/y", -7.5);
  set(5001, "q/elbow", 2.5);
  set(3333, "q_cmd/waist", -4.0);
  csv.clear();
  for (const std::string& line : lines) csv += line + "\n";
  const std::string log = WriteLog(dir, csv);

  PlotDrawing every;
  every.resolution = PlotResolution::kEverySample;
  every.print_axes = true;
  PlotDrawing decimated;
  decimated.print_axes = true;
  const auto reference = AxesByFile(WritePlots(log, dir + "/every", SmallSpec(), {}, every));
  const auto axes = AxesByFile(WritePlots(log, dir + "/decimated", SmallSpec(), {}, decimated));
  // panels: tracking 3, tracking_error 1, force 2, joints 6
  const std::map<std::string, std::size_t> panels{
      {"tracking.png", 3}, {"tracking_error.png", 1}, {"force.png", 2}, {"joints.png", 6}};
  ASSERT_EQ(reference.size(), panels.size());
  for (const auto& [file, count] : panels) {
    SCOPED_TRACE(file);
    ASSERT_EQ(reference.at(file).size(), count);
    ASSERT_EQ(axes.at(file).size(), count);
    for (std::size_t p = 0; p < count; ++p) {
      // the x and y ranges gnuplot chose, and the plot area, exactly
      EXPECT_EQ(axes.at(file)[p], reference.at(file)[p]) << "panel " << p;
    }
    const std::vector<unsigned char> a = ReadBytes(dir + "/every/" + file);
    const std::vector<unsigned char> b = ReadBytes(dir + "/decimated/" + file);
    ASSERT_GE(a.size(), 24u);
    ASSERT_GE(b.size(), 24u);
    EXPECT_EQ(BigEndian32(a, 16), BigEndian32(b, 16));
    EXPECT_EQ(BigEndian32(a, 20), BigEndian32(b, 20));
  }
  // the spikes are in the ranges (gnuplot extends them to a tic)
  EXPECT_GE(axes.at("tracking.png")[0][3], 0.7);
  EXPECT_LE(axes.at("tracking.png")[2][2], -0.9);
  EXPECT_GE(axes.at("force.png")[0][3], 42.0);
  EXPECT_GE(axes.at("joints.png")[2][3], 2.5);
  EXPECT_LE(axes.at("joints.png")[0][2], -4.0);
  // x: the log's first and last t
  EXPECT_EQ(axes.at("tracking.png")[0][0], 0.0);
  EXPECT_EQ(axes.at("tracking.png")[0][1], 0.001 * (rows - 1));
  // the plot area where the decimation puts its pixel columns, and where the character margins
  // of the plots before decimation put it ("set lmargin 12", "set rmargin 24": 8 px a character):
  // 96 px from the left, 192 px from the right of pixel 479; joints' panels at their screen
  // fractions of 479 px
  for (const char* file : {"tracking.png", "tracking_error.png", "force.png"}) {
    for (const std::vector<double>& panel : axes.at(file)) {
      EXPECT_NEAR(panel[4], 96.0, 0.01) << file;
      EXPECT_NEAR(panel[5], 479.0 - 192.0, 0.01) << file;
    }
  }
  for (std::size_t p = 0; p < 6; ++p) {
    const double left = p % 2 == 0 ? 0.07 : 0.565;
    EXPECT_NEAR(axes.at("joints.png")[p][4], left * 479.0, 0.01) << p;
    EXPECT_NEAR(axes.at("joints.png")[p][5], (left + 0.415) * 479.0, 0.01) << p;
  }
}

TEST(PlotsTest, ADecimatedLogIsReadInFewPointsWhateverItsLength) {
  // 60,000 rows: the scripts gnuplot reads hold at most 4 points a pixel column a series
  const std::string dir = FreshDir("long");
  const std::string log = WriteLog(dir, SyntheticLog(LogColumns(), 60000));
  PlotDrawing drawing;
  drawing.print_axes = true;
  const auto axes = AxesByFile(WritePlots(log, dir + "/plots", SmallSpec(), {}, drawing));
  EXPECT_EQ(axes.at("tracking.png")[0][1], 0.001 * 59999);
  EXPECT_EQ(FilesEndingWith(dir + "/plots", ".png").size(), kExpectedPlots.size());
  // no script or partial file is left beside the plots
  EXPECT_TRUE(FilesEndingWith(dir + "/plots", ".partial").empty());
  EXPECT_EQ(std::distance(fs::directory_iterator(dir + "/plots"), fs::directory_iterator()), 4);
}

// libteleop_gnuplot_png.so (app/report/gnuplot_png_preload.cc) changes how gnuplot's PNGs are
// compressed and nothing else: every plot decodes to the same pixels as with libpng's defaults,
// in the same chunks but for the image data, which is one IDAT chunk of PngDeflate (its zlib
// header says "fastest", where libpng's default level 6 says so), every row with the None filter
// where libpng's adaptive choice picks others
TEST(PlotsTest, ThePngLibraryWritesThePixelsLibpngWouldInLessTime) {
  const std::string dir = FreshDir("png_library");
  const std::string log = WriteLog(dir, SyntheticLog(LogColumns(), 2000));
  PlotDrawing plain;
  plain.png_library = "";
  PlotDrawing fast;
  fast.png_library = TELEOP_GNUPLOT_PNG_LIBRARY;
  WritePlots(log, dir + "/plain", SmallSpec(), {}, plain);
  WritePlots(log, dir + "/fast", SmallSpec(), {}, fast);
  for (const std::string& name : kExpectedPlots) {
    SCOPED_TRACE(name);
    const DecodedPng a = DecodePng(dir + "/plain/" + name);
    const DecodedPng b = DecodePng(dir + "/fast/" + name);
    ASSERT_EQ(a.pixels.size(), 480u * 360u * 3u);
    EXPECT_TRUE(a.pixels == b.pixels);
    EXPECT_EQ(a.zlib_level_field, 2);
    EXPECT_EQ(b.zlib_level_field, 0);
    std::vector<std::string> other_chunks;
    for (const std::string& chunk : a.chunks) {
      if (chunk != "IDAT") other_chunks.push_back(chunk);
    }
    other_chunks.insert(other_chunks.end() - 1, "IDAT");  // before IEND
    EXPECT_EQ(b.chunks, other_chunks);
    EXPECT_NE(std::count(a.row_filters.begin(), a.row_filters.end(), 0), 360);
    EXPECT_EQ(std::count(b.row_filters.begin(), b.row_filters.end(), 0), 360);
  }
}

// an image the library does not write itself (RGBA: pngcairo's "transparent") goes to libpng, at
// zlib level 3 with the None filter: the same pixels as libpng's defaults
TEST(PlotsTest, ThePngLibraryLeavesAnRgbaImageToLibpngAtAFasterSetting) {
  const std::string dir = FreshDir("png_library_rgba");
  const auto draw = [&](const std::string& file, const std::string& library) {
    GnuplotProcess gnuplot(file, "", library);
    gnuplot.Finish("set terminal pngcairo transparent size 320,240\nset output " +
                   GnuplotQuoted(file) + "\nplot sin(x) lw 2\nunset output\n");
  };
  draw(dir + "/plain.png", "");
  draw(dir + "/fast.png", TELEOP_GNUPLOT_PNG_LIBRARY);
  const DecodedPng a = DecodePng(dir + "/plain.png");
  const DecodedPng b = DecodePng(dir + "/fast.png");
  ASSERT_EQ(b.channels, 4);
  ASSERT_EQ(a.pixels.size(), 320u * 240u * 4u);
  EXPECT_TRUE(a.pixels == b.pixels);
  EXPECT_EQ(a.zlib_level_field, 2);
  EXPECT_EQ(b.zlib_level_field, 1);
  EXPECT_EQ(std::count(b.row_filters.begin(), b.row_filters.end(), 0), 240);
}

// the library is preloaded before any other the environment names, and those stay
TEST(PlotsTest, GnuplotKeepsTheEnvironmentsPreloadsAfterThePngLibrary) {
  const char* old = std::getenv("LD_PRELOAD");
  const std::string kept = old != nullptr ? old : "";
  // a library every process has loaded already, so preloading it changes nothing
  setenv("LD_PRELOAD", "libc.so.6", 1);
  GnuplotProcess gnuplot("env", "", TELEOP_GNUPLOT_PNG_LIBRARY);
  const std::string printed = gnuplot.Finish("print system('printenv LD_PRELOAD')\n");
  if (old != nullptr) {
    setenv("LD_PRELOAD", kept.c_str(), 1);
  } else {
    unsetenv("LD_PRELOAD");
  }
  EXPECT_EQ(printed, std::string(TELEOP_GNUPLOT_PNG_LIBRARY) + ":libc.so.6\n");
}

// RunPlots fed the rows as CsvLogWriter writes them (CsvLogWriter::ObserveRows) draws the very
// PNGs WritePlots draws from the file it wrote; a run that ends before the span it was expected
// to cover is read from the file instead, with the same result
TEST(PlotsTest, ObservedRowsDrawTheSamePlotsAsTheirLogFile) {
  const std::vector<std::string> columns = LogColumns();
  const int rows = 3000;
  for (const bool stopped_early : {false, true}) {
    SCOPED_TRACE(stopped_early ? "stopped early" : "whole");
    const std::string dir = FreshDir(stopped_early ? "observed_early" : "observed");
    const double t_last = 0.001 * (rows - 1);
    RunPlots plots(SmallSpec());
    CsvLogWriter log(dir + "/log.csv", columns);
    log.ObserveRows(plots.ObserveRows(columns, 0.0, stopped_early ? t_last + 1.0 : t_last));
    log.WriteInBackground();
    std::vector<double> row(columns.size());
    for (int i = 0; i < rows; ++i) {
      for (std::size_t c = 0; c < columns.size(); ++c) {
        row[c] = columns[c] == "t" ? 0.001 * i
                 : columns[c] == "contact/in"
                     ? (i >= rows / 3 && i < 2 * rows / 3 ? 1.0 : 0.0)
                     : 0.01 * std::sin(0.05 * i + static_cast<double>(c)) + 1e-4 * (i % 7);
      }
      log.WriteRow(row.data(), row.size());
    }
    log.Commit();
    plots.Start(dir + "/log.csv", dir + "/observed");
    plots.Finish();
    EXPECT_EQ(plots.drew_observed_rows(), !stopped_early);
    WritePlots(dir + "/log.csv", dir + "/from_file", SmallSpec());
    for (const std::string& name : kExpectedPlots) {
      SCOPED_TRACE(name);
      const std::vector<unsigned char> observed = ReadBytes(dir + "/observed/" + name);
      EXPECT_GT(observed.size(), 1000u);
      EXPECT_TRUE(observed == ReadBytes(dir + "/from_file/" + name));
    }
  }
}

TEST(PlotsTest, MissingLogIsAnOutputErrorNamingIt) {
  const std::string dir = FreshDir("no_log");
  const std::string error = ErrorOf(dir + "/absent.csv", dir + "/plots", SmallSpec());
  EXPECT_TRUE(Contains(error, dir + "/absent.csv")) << error;
  EXPECT_FALSE(fs::exists(dir + "/plots"));
}

TEST(PlotsTest, MissingColumnIsNamed) {
  const std::string dir = FreshDir("no_column");
  std::vector<std::string> columns = LogColumns();
  for (std::string& name : columns) {
    if (name == "feedback_raw/y") name = "feedback_raw/why";
  }
  const std::string log = WriteLog(dir, SyntheticLog(columns, 20));
  const std::string error = ErrorOf(log, dir + "/plots", SmallSpec());
  EXPECT_TRUE(Contains(error, log)) << error;
  EXPECT_TRUE(Contains(error, "'feedback_raw/y'")) << error;
  EXPECT_FALSE(fs::exists(dir + "/plots"));
}

TEST(PlotsTest, NoGnuplotOnPathIsAnOutputErrorNamingThePlot) {
  const std::string dir = FreshDir("no_gnuplot");
  const std::string log = WriteLog(dir, SyntheticLog(LogColumns(), 20));
  std::string error;
  {
    const ScopedPath path(dir);  // a directory without gnuplot
    error = ErrorOf(log, dir + "/plots", SmallSpec());
  }
  EXPECT_TRUE(Contains(error, dir + "/plots/tracking.png")) << error;
  EXPECT_TRUE(Contains(error, "gnuplot-nox")) << error;
  EXPECT_TRUE(FilesEndingWith(dir + "/plots", ".png").empty());
  EXPECT_TRUE(FilesEndingWith(dir + "/plots", ".partial").empty());
}

// asked to stop, Finish kills the gnuplots wherever they are (drawing a plot, or waiting for the
// next) and throws PlotsCancelled; no plot and no partial file is left
TEST(PlotsTest, FinishAskedToStopLeavesNoPlot) {
  const std::string dir = FreshDir("cancelled");
  const std::string log = WriteLog(dir, SyntheticLog(LogColumns(), 2000));
  {
    RunPlots plots(SmallSpec());
    plots.Start(log, dir + "/plots");
    EXPECT_THROW(plots.Finish([] { return true; }), PlotsCancelled);
  }
  EXPECT_TRUE(FilesEndingWith(dir + "/plots", ".png").empty());
  EXPECT_TRUE(FilesEndingWith(dir + "/plots", ".partial").empty());
}

TEST(PlotsTest, LogWithoutRowsIsAnOutputErrorNamingIt) {
  const std::string dir = FreshDir("no_rows");
  const std::string log = WriteLog(dir, SyntheticLog(LogColumns(), 0));
  const std::string error = ErrorOf(log, dir + "/plots", SmallSpec());
  EXPECT_EQ(error, log + ": no data rows; expected one row per logged tick");
  EXPECT_FALSE(fs::exists(dir + "/plots"));
}

TEST(PlotsTest, GnuplotFailingLeavesNothingBehind) {
  // rows of nothing but nan: gnuplot finds no valid point to plot and exits with an error
  const std::string dir = FreshDir("gnuplot_fails");
  const std::vector<std::string> columns = LogColumns();
  std::string csv = SyntheticLog(columns, 0);
  for (int i = 0; i < 10; ++i) {
    for (std::size_t c = 0; c < columns.size(); ++c) csv += c ? ",nan" : "nan";
    csv += "\n";
  }
  const std::string log = WriteLog(dir, csv);
  const std::string error = ErrorOf(log, dir + "/plots", SmallSpec());
  EXPECT_TRUE(Contains(error, dir + "/plots/tracking.png: gnuplot failed (exit status 1): "))
      << error;
  EXPECT_TRUE(FilesEndingWith(dir + "/plots", ".png").empty());
  EXPECT_TRUE(FilesEndingWith(dir + "/plots", ".partial").empty());
}

TEST(PlotsTest, InvalidSpecIsRejectedBeforeAnythingRuns) {
  const std::string dir = FreshDir("bad_spec");
  const std::string log = WriteLog(dir, SyntheticLog(LogColumns(), 20));
  PlotSpec spec = SmallSpec();
  EXPECT_EQ(spec.Validate(), "");
  spec.width_px = 63;
  EXPECT_EQ(spec.Validate(), "width_px must be in [64, 8192] px");
  EXPECT_THROW(WritePlots(log, dir + "/plots", spec), std::invalid_argument);
  spec = SmallSpec();
  spec.lower_rad[2] = spec.upper_rad[2] + 0.1;
  EXPECT_EQ(spec.Validate(),
            "lower_rad[2], upper_rad[2] must be finite with lower_rad <= upper_rad");
  spec = SmallSpec();
  spec.max_force_n = 0.0;
  EXPECT_EQ(spec.Validate(), "max_force_n must be in (0, 100] N");
  spec = SmallSpec();
  spec.deadband_m = std::nan("");
  EXPECT_EQ(spec.Validate(), "deadband_m must be in [0, 0.1] m");
  EXPECT_FALSE(fs::exists(dir + "/plots"));
}

}  // namespace
}  // namespace teleop::app
