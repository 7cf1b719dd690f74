// WritePlots on a small synthetic log.csv with the runner's own columns: every PNG appears at the
// spec's size, and every failure (no log, a missing column, no gnuplot, gnuplot failing, a bad
// spec) is an error that names the file and leaves nothing behind.
#include "app/report/plots.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/report/atomic_file.h"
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
