// log.csv with its numbers formatted on the writer's thread (CsvLogWriter::WriteInBackground): the
// same bytes as formatted in the loop, and a whole run's log reads back to the last bit of every
// value the loop held.
#include "app/report/csv_log_writer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <vector>

#include "app/io/time_series_csv.h"
#include "app/model/source_tree.h"
#include "app/run/rig_model.h"
#include "app/run/scenario_runner.h"
#include "app/run/session.h"
#include "app/run/tick_log.h"
#include "app/scenario/scenario_loader.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

std::string Dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/csv_log_writer_test/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// the same bits (so -0 is not 0, and every NaN is a NaN)
bool SameBits(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  return std::memcmp(&a, &b, sizeof(double)) == 0;
}

TEST(CsvLogWriterBackground, WritesTheBytesTheLoopWouldHaveWritten) {
  // 40,000 rows of 7 columns: the doubles a log holds (every exponent, subnormals, signed zeros,
  // the non-finite ones), some 8 MB, many chunks
  std::mt19937_64 random(20261218);
  std::uniform_int_distribution<std::uint64_t> bits;
  const double specials[] = {0.0,
                             -0.0,
                             1.0,
                             -1.0,
                             1e-320,
                             std::numeric_limits<double>::max(),
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN()};
  std::vector<double> values;
  for (int i = 0; i < 40000 * 7; ++i) {
    double v;
    if (i % 5 == 0) {
      v = specials[i / 5 % std::size(specials)];
    } else {
      const std::uint64_t b = bits(random);
      std::memcpy(&v, &b, sizeof(v));
    }
    values.push_back(v);
  }
  const std::string dir = Dir("bytes");
  const std::vector<std::string> columns = {"t", "a", "b", "c", "d", "e", "f"};
  for (const bool background : {false, true}) {
    CsvLogWriter log(dir + (background ? "/background.csv" : "/loop.csv"), columns);
    if (background) log.WriteInBackground();
    for (std::size_t row = 0; row < values.size() / 7; ++row) log.WriteRow(&values[row * 7], 7);
    EXPECT_EQ(log.rows(), 40000u);
    log.Commit();
  }
  const std::string loop = testing::ReadWholeFile(dir + "/loop.csv");
  EXPECT_GT(loop.size(), 4000000u);
  EXPECT_TRUE(loop == testing::ReadWholeFile(dir + "/background.csv"));
}

// what the observer sees is what the file holds, row for row and bit for bit, whether the rows
// are formatted in the loop or on the writer's thread
TEST(CsvLogWriterBackground, TheRowObserverSeesEveryRowWithTheNumbersWritten) {
  const std::string dir = Dir("observer");
  const std::vector<std::string> columns = {"t", "a", "b"};
  std::vector<double> values;
  for (int i = 0; i < 30000 * 3; ++i) {
    values.push_back(i % 3 == 0 ? 0.001 * (i / 3) : std::sin(i) / 3.0);  // t, a, b
  }
  for (const bool background : {false, true}) {
    SCOPED_TRACE(background ? "background" : "loop");
    const std::string path = dir + (background ? "/background.csv" : "/loop.csv");
    std::vector<double> seen;
    std::size_t calls = 0;
    CsvLogWriter log(path, columns);
    log.ObserveRows([&seen, &calls](const double* row, std::size_t count) {
      EXPECT_EQ(count, 3u);
      seen.insert(seen.end(), row, row + count);
      ++calls;
    });
    if (background) log.WriteInBackground();
    for (std::size_t row = 0; row < values.size() / 3; ++row) log.WriteRow(&values[row * 3], 3);
    log.Commit();
    EXPECT_EQ(calls, 30000u);
    TimeSeriesCsv read;
    ASSERT_EQ(ReadTimeSeriesCsv(path, &read), "");
    ASSERT_EQ(seen.size(), read.values.size());
    std::size_t differing = 0;
    for (std::size_t i = 0; i < seen.size(); ++i) {
      if (!SameBits(seen[i], read.values[i]) || !SameBits(seen[i], values[i])) ++differing;
    }
    EXPECT_EQ(differing, 0u);
  }
}

// every row the loop logged, as TickLog filled it
class RowRecorder final : public TickSink {
 public:
  explicit RowRecorder(const TickLog& log) : log_(log), row_(log.columns().size()) {}
  void OnTick(const TickView& tick) override {
    log_.Fill(*tick.sample, *tick.robot, *tick.out, row_.data());
    rows_.insert(rows_.end(), row_.begin(), row_.end());
  }
  const std::vector<double>& rows() const { return rows_; }

 private:
  const TickLog& log_;
  std::vector<double> row_;
  std::vector<double> rows_;
};

TEST(CsvLogWriterBackground, AWholeRunsLogReadsBackToTheLastBit) {
  // box_press as `teleop run` writes it, and the same run again in memory (the simulation is
  // deterministic: same scenario, same seed, same values)
  const Scenario scenario = LoadScenario(SourceTreeRoot() + "/scenarios/box_press.yaml");
  const std::string dir = Dir("run");
  RunOptions options;
  options.out_dir = dir + "/out";
  options.plots = false;
  options.report = false;
  options.mcap = false;
  RunScenario(scenario, options);
  TimeSeriesCsv log;
  ASSERT_EQ(ReadTimeSeriesCsv(dir + "/out/log.csv", &log), "");

  Session session(RigModel::Build(scenario));
  const TickLog tick_log(session.model().chain(), &session.pipeline().ik());
  RowRecorder recorder(tick_log);
  RunTicks(&session, {&recorder});

  ASSERT_EQ(log.names, tick_log.columns());
  ASSERT_EQ(log.rows(), 8500u);
  ASSERT_EQ(log.values.size(), recorder.rows().size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < log.values.size(); ++i) {
    if (!SameBits(log.values[i], recorder.rows()[i])) {
      if (differing++ < 5) {
        ADD_FAILURE() << "row " << i / log.names.size() << ", " << log.names[i % log.names.size()]
                      << ": read back " << log.values[i] << ", held " << recorder.rows()[i];
      }
    }
  }
  EXPECT_EQ(differing, 0u);
}

}  // namespace
}  // namespace teleop::app
