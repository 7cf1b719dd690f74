// A run's plots: decimated from the rows as the log writes them (RunPlots::ObserveRows over
// PlannedLogSpan), they are the plots WritePlots draws from the run's log.csv; the span a run
// logs is the one planned, to the bit; and `teleop` has its plots written through the PNG
// library built beside it (libteleop_gnuplot_png.so).
#include <gtest/gtest.h>

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "app/model/source_tree.h"
#include "app/report/plots.h"
#include "app/run/rig_model.h"
#include "app/run/scenario_runner.h"
#include "app/scenario/scenario_loader.h"
#include "tests/support/child_teleop.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

// a fresh folder in the running test's own
std::string FreshDir(const std::string& name) {
  const std::string dir = testing::TestTempDir() + "/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// the first field of a CSV line as a double
double FirstNumber(const std::string& line) {
  double value = -1.0;
  std::from_chars(line.data(), line.data() + line.size(), value);
  return value;
}

// the t of the first and the last row of a log.csv
std::pair<double, double> LoggedSpan(const std::string& path) {
  std::ifstream in(path);
  std::string line, first, last;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    if (first.empty()) first = line;
    last = line;
  }
  return {FirstNumber(first), FirstNumber(last)};
}

TEST(RunPlotsTest, ARunLogsThePlannedSpanToTheBit) {
  for (const std::vector<std::string>& overrides :
       {std::vector<std::string>{"duration_s=1.5"},
        std::vector<std::string>{"duration_s=0.95", "rates.log_every=7"}}) {
    SCOPED_TRACE(overrides.back());
    const Scenario scenario =
        LoadScenario(SourceTreeRoot() + "/scenarios/box_press.yaml", overrides);
    RunOptions options;
    options.out_dir = FreshDir("span");
    options.plots = false;
    options.report = false;
    options.mcap = false;
    RunScenario(scenario, options);
    const auto planned = PlannedLogSpan(scenario);
    ASSERT_TRUE(planned.has_value());
    const auto [first, last] = LoggedSpan(options.out_dir + "/log.csv");
    EXPECT_EQ(first, planned->first);
    EXPECT_EQ(last, planned->second);
  }
  Scenario live = LoadScenario(SourceTreeRoot() + "/scenarios/box_press.yaml");
  live.duration_s = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(PlannedLogSpan(live).has_value());
}

TEST(RunPlotsTest, ARunsPlotsAreThePlotsOfItsLogFile) {
  const Scenario scenario =
      LoadScenario(SourceTreeRoot() + "/scenarios/box_press.yaml", {"duration_s=3"});
  const std::string dir = FreshDir("same");
  RunOptions options;
  options.out_dir = dir + "/run";
  options.report = false;
  options.mcap = false;
  RunScenario(scenario, options);

  // the spec the runner draws with
  const PlotSpec spec = PlotSpecOf(scenario, *RigModel::Build(scenario));
  WritePlots(options.out_dir + "/log.csv", dir + "/from_file", spec);
  for (const std::string& name : PlotFileNames()) {
    SCOPED_TRACE(name);
    const std::string run = testing::ReadWholeFile(options.out_dir + "/plots/" + name);
    EXPECT_GT(run.size(), 10000u);
    EXPECT_TRUE(run == testing::ReadWholeFile(dir + "/from_file/" + name));
  }
}

TEST(RunPlotsTest, TeleopWritesItsPlotsThroughThePngLibraryBesideIt) {
  ASSERT_TRUE(fs::exists(fs::path(TELEOP_BINARY).parent_path() / "libteleop_gnuplot_png.so"));
  const std::string dir = FreshDir("binary");
  const testing::ChildResult run =
      testing::RunTeleopBinary({"run", SourceTreeRoot() + "/scenarios/box_press.yaml", "--out",
                                dir + "/out", "--quiet", "--no-report", "--set", "duration_s=1"},
                               dir);
  ASSERT_LE(run.code, 1) << run.err;
  for (const std::string& name : PlotFileNames()) {
    SCOPED_TRACE(name);
    const std::string png = testing::ReadWholeFile(dir + "/out/plots/" + name);
    // the chunks after the signature (ISO/IEC 15948, 5.3: length, type, data, CRC): one IDAT,
    // whose zlib header (RFC 1950, 2.2) says FLEVEL 0, "fastest", PngDeflate's; libpng's default
    // of zlib level 6 would say FLEVEL 2, in IDAT chunks of 8 KiB
    std::vector<std::size_t> idats;
    for (std::size_t at = 8; at + 12 <= png.size();) {
      std::uint32_t length = 0;
      for (int i = 0; i < 4; ++i) length = length << 8 | static_cast<unsigned char>(png[at + i]);
      if (png.compare(at + 4, 4, "IDAT") == 0) idats.push_back(at + 8);
      at += 12 + length;
    }
    ASSERT_EQ(idats.size(), 1u);
    ASSERT_GT(png.size(), idats[0] + 2);
    EXPECT_EQ(static_cast<unsigned char>(png[idats[0]]), 0x78);
    EXPECT_EQ(static_cast<unsigned char>(png[idats[0] + 1]) >> 6, 0);
  }
}

}  // namespace
}  // namespace teleop::app
