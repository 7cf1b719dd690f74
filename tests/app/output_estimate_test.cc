#include "app/run/output_estimate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "app/scenario/yaml_fields.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

// 10^8 ticks logged every tick: duration_s · haptic_hz = 1e5 s · 1 kHz
Scenario HugeScenario() {
  Scenario s;
  s.duration_s = 1e5;
  s.rates.haptic_hz = 1000.0;
  s.rates.log_every = 1;
  return s;
}

std::string RefusalOf(const OutputEstimate& e, std::optional<double> disk,
                      std::optional<double> memory) {
  try {
    CheckOutputsFit(e, "renders/x", disk, memory);
  } catch (const ScenarioError& error) {
    EXPECT_EQ(error.exit_code(), kExitBadInput);
    return error.what();
  }
  return "";
}

TEST(OutputEstimate, CountsRowsColumnsAndTheMcapOfAKnownScenario) {
  Scenario s;
  s.duration_s = 8.5;  // box_press: 8500 rows of 60 columns, 8.07 MB of log.csv measured
  s.rates.haptic_hz = 1000.0;
  s.rates.log_every = 1;
  const OutputEstimate e = EstimateOutputs(s, RunOptions{}, 60);
  ASSERT_TRUE(e.bounded);
  EXPECT_EQ(e.log_rows, 8500.0);
  EXPECT_EQ(e.log_columns, 60u);
  EXPECT_DOUBLE_EQ(e.log_bytes, 8500.0 * 60 * 17);  // 8.67 MB: above the measured 8.07 MB
  EXPECT_GT(e.log_bytes, 8069018.0);
  EXPECT_DOUBLE_EQ(e.mcap_bytes, e.log_bytes * 0.6);  // zstd
  EXPECT_EQ(e.video_bytes, 0.0);
  EXPECT_DOUBLE_EQ(e.memory_bytes, 40e6);  // gnuplot, measured 27.4-28.0 MB
  EXPECT_DOUBLE_EQ(e.disk_bytes(), e.log_bytes + e.mcap_bytes + 16e6);

  s.rates.log_every = 10;
  RunOptions options;
  options.mcap_compression = McapCompression::kNone;
  options.render = true;
  const OutputEstimate every10 = EstimateOutputs(s, options, 60);
  EXPECT_EQ(every10.log_rows, 850.0);
  EXPECT_DOUBLE_EQ(every10.mcap_bytes, every10.log_bytes * 2.0);
  // 255 frames of 640x480 at 3/32 byte a pixel, written twice (+faststart)
  EXPECT_DOUBLE_EQ(every10.video_bytes, 255.0 * 640 * 480 * 3.0 / 32.0 * 2.0);

  options.mcap = false;
  options.plots = false;
  const OutputEstimate bare = EstimateOutputs(s, options, 60);
  EXPECT_EQ(bare.mcap_bytes, 0.0);
  EXPECT_EQ(bare.memory_bytes, 0.0);
}

TEST(OutputEstimate, RefusesTenToTheEightTicksWithTheEstimateInTheMessage) {
  const OutputEstimate e = EstimateOutputs(HugeScenario(), RunOptions{}, 105);
  EXPECT_EQ(e.log_rows, 1e8);
  EXPECT_DOUBLE_EQ(e.log_bytes, 1e8 * 105 * 17);  // 178.5 GB
  const std::string message = RefusalOf(e, 53e9, std::nullopt);
  EXPECT_EQ(message,
            "renders/x: this run would write about 286 GB (log.csv 1e+08 rows × 105 columns ≈ "
            "178 GB, run.mcap ≈ 107 GB) and the disk has 53 GB free; log fewer rows "
            "(rates.log_every), shorten duration_s or pass --no-mcap");
  // the same with room for it: not refused
  EXPECT_EQ(RefusalOf(e, 400e9, std::nullopt), "");
  // the margin: 10 % and 16 MB above the estimate
  EXPECT_NE(RefusalOf(e, e.disk_bytes() * 1.05, std::nullopt), "");
  EXPECT_EQ(RefusalOf(e, e.disk_bytes() * 1.1 + 17e6, std::nullopt), "");
  // an unknown free space is not checked
  EXPECT_EQ(RefusalOf(e, std::nullopt, std::nullopt), "");
}

TEST(OutputEstimate, RefusesPlotsThatWouldNotFitInMemory) {
  const OutputEstimate e = EstimateOutputs(HugeScenario(), RunOptions{}, 105);
  // a fixed amount, whatever the log's length (the plots are decimated to their pixel columns)
  EXPECT_DOUBLE_EQ(e.memory_bytes, 40e6);
  Scenario short_run = HugeScenario();
  short_run.duration_s = 1.0;
  EXPECT_DOUBLE_EQ(EstimateOutputs(short_run, RunOptions{}, 105).memory_bytes, 40e6);
  EXPECT_EQ(RefusalOf(e, 1e15, 30e6),
            "renders/x: its plots would need about 40 MB of memory (gnuplot) and 30 MB is "
            "available; pass --no-plots");
  EXPECT_EQ(RefusalOf(e, 1e15, 8e9), "");
}

TEST(OutputEstimate, AnEndlessRunIsNotEstimated) {
  Scenario s = HugeScenario();
  s.duration_s = std::numeric_limits<double>::infinity();
  const OutputEstimate e = EstimateOutputs(s, RunOptions{}, 105);
  EXPECT_FALSE(e.bounded);
  EXPECT_EQ(RefusalOf(e, 0.0, 0.0), "");
}

TEST(OutputEstimate, FiguresOnlyWritesNothing) {
  RunOptions options;
  options.write_outputs = false;
  EXPECT_FALSE(EstimateOutputs(HugeScenario(), options, 105).bounded);
}

TEST(OutputEstimate, FreeSpaceIsThatOfTheNearestExistingFolder) {
  const std::string dir = testing::TestTempDir();
  const std::optional<double> here = FreeDiskBytes(dir);
  ASSERT_TRUE(here.has_value());
  EXPECT_GT(*here, 0.0);
  // a folder the run would create is on its parent's file system
  const std::optional<double> below = FreeDiskBytes(dir + "/not/yet/there");
  ASSERT_TRUE(below.has_value());
  EXPECT_GT(*below, 0.0);
  EXPECT_LT(std::abs(*below - *here), 1e9);
}

TEST(OutputEstimate, FormatsBytesInDecimalUnits) {
  EXPECT_EQ(FormatBytes(512), "512 B");
  EXPECT_EQ(FormatBytes(3.24e6), "3.2 MB");
  EXPECT_EQ(FormatBytes(61.4e9), "61 GB");
  EXPECT_EQ(FormatBytes(178.5e9), "178 GB");
}

}  // namespace
}  // namespace teleop::app
