// Output files: atomic appearance, CSV number format, JSON structure.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "app/report/atomic_file.h"
#include "app/report/csv_log_writer.h"
#include "app/report/json_writer.h"

namespace teleop::app {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string TempPath(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/report_test";
  CreateDirectories(dir);
  return dir + "/" + name;
}

TEST(AtomicFileTest, AppearsOnlyAfterCommit) {
  const std::string path = TempPath("a.txt");
  std::filesystem::remove(path);
  {
    AtomicFile file(path);
    file.Write("hello");
    EXPECT_FALSE(std::filesystem::exists(path));
    EXPECT_TRUE(std::filesystem::exists(path + ".partial"));
    file.Commit();
  }
  EXPECT_EQ(Slurp(path), "hello");
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

TEST(AtomicFileTest, AbandonedFileLeavesNothing) {
  const std::string path = TempPath("b.txt");
  std::filesystem::remove(path);
  {
    AtomicFile file(path);
    file.Write("half");
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
}

TEST(AtomicFileTest, UnwritableDirectoryNamesThePath) {
  try {
    AtomicFile file("/nonexistent-dir/x.csv");
    FAIL();
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.csv"), std::string::npos);
  }
}

TEST(CsvLogWriterTest, WritesHeaderAndRoundTripNumbers) {
  const std::string path = TempPath("log.csv");
  CsvLogWriter log(path, {"t", "ee/x", "q/elbow"});
  const double row1[] = {0.001, 0.1, -1.7627825445142729};
  const double row2[] = {0.002, std::numeric_limits<double>::quiet_NaN(), 1e-300};
  log.WriteRow(row1, 3);
  log.WriteRow(row2, 3);
  EXPECT_THROW(log.WriteRow(row1, 2), OutputError);
  log.Commit();
  EXPECT_EQ(Slurp(path), "t,ee/x,q/elbow\n0.001,0.1,-1.7627825445142729\n0.002,nan,1e-300\n");
}

TEST(JsonWriterTest, CompactAndPretty) {
  JsonWriter json;
  json.BeginObject()
      .Key("name")
      .String("box \"press\"\n")
      .Key("n")
      .Number(3)
      .Key("x")
      .Number(0.1)
      .Key("bad")
      .Number(std::numeric_limits<double>::infinity())
      .Key("list")
      .BeginArray()
      .Bool(true)
      .Null()
      .EndArray()
      .Key("empty")
      .BeginObject()
      .EndObject()
      .EndObject();
  EXPECT_EQ(json.str(),
            R"({"name":"box \"press\"\n","n":3,"x":0.1,"bad":null,"list":[true,null],"empty":{}})");
  JsonWriter pretty(2);
  pretty.BeginObject().Key("a").BeginObject().Key("b").Number(1).EndObject().EndObject();
  EXPECT_EQ(pretty.str(), "{\n  \"a\": {\n    \"b\": 1\n  }\n}");
}

}  // namespace
}  // namespace teleop::app
