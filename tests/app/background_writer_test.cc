// BackgroundWriter: bytes in order, from a thread of their own; a failed write is reported.
#include "app/report/background_writer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

TEST(BackgroundWriter, WritesEveryByteInOrderAcrossManyChunks) {
  const std::string path = ::testing::TempDir() + "/background_writer_order.txt";
  std::FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  std::string expected;
  {
    BackgroundWriter writer(file);
    // rows of varying length, some 3 MB in all: a dozen chunks handed over
    for (int i = 0; i < 60000; ++i) {
      const std::string row = std::to_string(i) + "," + std::string(i % 97, 'x') + "\n";
      writer.Append(row.data(), row.size());
      expected += row;
    }
    EXPECT_TRUE(writer.Finish());
    EXPECT_TRUE(writer.Finish());  // idempotent
  }
  std::fclose(file);
  EXPECT_EQ(testing::ReadWholeFile(path), expected);
}

TEST(BackgroundWriter, AFullDiskIsReportedByFinish) {
  // /dev/full: every write fails with ENOSPC (a character device, not a terminal)
  std::FILE* file = std::fopen("/dev/full", "wb");
  if (file == nullptr) GTEST_SKIP() << "no /dev/full";
  BackgroundWriter writer(file);
  const std::string row(1000, 'y');
  for (int i = 0; i < 1000; ++i) writer.Append(row.data(), row.size());
  EXPECT_FALSE(writer.Finish());
  std::fclose(file);
}

TEST(BackgroundWriter, NothingAppendedWritesNothing) {
  const std::string path = ::testing::TempDir() + "/background_writer_empty.txt";
  std::FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  { BackgroundWriter writer(file); }
  std::fclose(file);
  EXPECT_EQ(testing::ReadWholeFile(path), "");
}

}  // namespace
}  // namespace teleop::app
