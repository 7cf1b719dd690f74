// BackgroundWriter: bytes in order, from a thread of their own; a failed write is reported; an
// encoder sees whole appends, on the writer thread.
#include "app/report/background_writer.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>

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

TEST(BackgroundWriter, AnEncoderSeesWholeAppendsOnTheWriterThread) {
  const std::string path = ::testing::TempDir() + "/background_writer_encoded.txt";
  std::FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr);
  // 12-byte records (three int32), some 1.2 MB: several chunks, none a multiple of 12 bytes long
  // unless whole records are kept together
  constexpr std::size_t kRecord = 3 * sizeof(std::int32_t);
  const std::thread::id producer = std::this_thread::get_id();
  bool on_producer = false;
  bool torn = false;
  std::string expected;
  {
    BackgroundWriter writer(file, [&](const std::vector<char>& in, std::vector<char>* out) {
      on_producer = on_producer || std::this_thread::get_id() == producer;
      torn = torn || in.size() % kRecord != 0;
      for (std::size_t at = 0; at + kRecord <= in.size(); at += kRecord) {
        std::int32_t r[3];
        std::memcpy(r, in.data() + at, kRecord);
        const std::string line = std::to_string(r[0]) + " " + std::to_string(r[1] - r[2]) + "\n";
        out->insert(out->end(), line.begin(), line.end());
      }
    });
    for (std::int32_t i = 0; i < 100000; ++i) {
      const std::int32_t r[3] = {i, 3 * i, i};
      writer.Append(reinterpret_cast<const char*>(r), kRecord);
      expected += std::to_string(i) + " " + std::to_string(2 * i) + "\n";
    }
    EXPECT_TRUE(writer.Finish());
  }
  std::fclose(file);
  EXPECT_FALSE(on_producer);
  EXPECT_FALSE(torn);
  EXPECT_EQ(testing::ReadWholeFile(path), expected);
}

}  // namespace
}  // namespace teleop::app
