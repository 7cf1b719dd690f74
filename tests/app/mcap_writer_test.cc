// McapWriter: the CRC, the records as the MCAP specification lays them out (read back by a reader
// of the test's own, tests/app/mcap_test_reader.h), chunking, each compression through the
// libraries' own decompressors, and the errors that leave no file.
#include "app/report/mcap_writer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "tests/app/mcap_test_reader.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;
using test::McapContents;
using test::ReadMcap;
using test::ReadMcapFile;

std::string Dir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/mcap_writer_test/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(Crc32, IsTheStandardCheckValue) {
  const std::string check = "123456789";
  EXPECT_EQ(Crc32Update(0, check.data(), check.size()), 0xCBF43926u);
  EXPECT_EQ(Crc32Update(0, "", 0), 0u);
  // chained, split anywhere
  const std::string text = "The quick brown fox jumps over the lazy dog";
  EXPECT_EQ(Crc32Update(0, text.data(), text.size()), 0x414FA339u);
  for (std::size_t split = 0; split <= text.size(); ++split) {
    EXPECT_EQ(
        Crc32Update(Crc32Update(0, text.data(), split), text.data() + split, text.size() - split),
        0x414FA339u);
  }
}

// a file with two channels, `n` messages each; returns its path
std::string WriteSample(const std::string& dir, McapCompression compression, int n,
                        std::size_t chunk_bytes, bool background) {
  const std::string path = dir + "/sample.mcap";
  McapWriterOptions options;
  options.library = "teleop test";
  options.compression = compression;
  options.chunk_bytes = chunk_bytes;
  McapWriter writer(path, options);
  if (background) writer.WriteInBackground();
  const std::uint16_t schema = writer.AddSchema("std_msgs/msg/String", "ros2msg", "string data\n");
  const std::uint16_t a = writer.AddChannel(schema, "/a", "cdr", {{"k", "v"}});
  const std::uint16_t b = writer.AddChannel(schema, "/b", "cdr", {});
  writer.AddMetadata("first", {{"x", "1"}});
  for (int i = 0; i < n; ++i) {
    const std::string text = "message " + std::to_string(i) + std::string(i % 50, '.');
    writer.WriteMessage(a, 1000u * i, 1000u * i + 1, text.data(), text.size());
    writer.WriteMessage(b, 1000u * i, 1000u * i, text.data(), 4);
  }
  writer.AddMetadata("last", {{"y", "2"}, {"z", ""}});
  EXPECT_FALSE(fs::exists(path));  // until Commit, only the partial file
  EXPECT_TRUE(fs::exists(path + ".partial"));
  writer.Commit();
  EXPECT_FALSE(fs::exists(path + ".partial"));
  return path;
}

void ExpectSample(const McapContents& m, int n) {
  EXPECT_EQ(m.profile, "ros2");
  EXPECT_EQ(m.library, "teleop test");
  ASSERT_EQ(m.schema_names.size(), 1u);
  EXPECT_EQ(m.schema_names.at(1), "std_msgs/msg/String");
  EXPECT_EQ(m.schema_data.at(1), "string data\n");
  EXPECT_EQ(m.channel_topics.at(0), "/a");
  EXPECT_EQ(m.channel_topics.at(1), "/b");
  EXPECT_EQ(m.channel_metadata.at(0).at("k"), "v");
  ASSERT_EQ(m.messages.size(), 2u * n);
  for (int i = 0; i < n; ++i) {
    const test::McapMessage& x = m.messages[2 * i];
    const test::McapMessage& y = m.messages[2 * i + 1];
    const std::string text = "message " + std::to_string(i) + std::string(i % 50, '.');
    EXPECT_EQ(x.channel, 0);
    EXPECT_EQ(x.sequence, static_cast<std::uint32_t>(i));
    EXPECT_EQ(x.log_time, 1000u * i);
    EXPECT_EQ(x.publish_time, 1000u * i + 1);
    EXPECT_EQ(std::string(x.data.begin(), x.data.end()), text);
    EXPECT_EQ(y.channel, 1);
    EXPECT_EQ(std::string(y.data.begin(), y.data.end()), text.substr(0, 4));
  }
  EXPECT_EQ(m.metadata.at("first").at("x"), "1");
  EXPECT_EQ(m.metadata.at("last").at("y"), "2");
  EXPECT_EQ(m.metadata.at("last").at("z"), "");
  EXPECT_EQ(m.stats_channel_counts.at(0), static_cast<std::uint64_t>(n));
  // Schema, Channel, Statistics, ChunkIndex, MetadataIndex
  EXPECT_EQ(m.summary_offsets, 5u);
}

TEST(McapWriter, RecordsReadBackInTheSpecificationsLayout) {
  const McapContents m =
      ReadMcapFile(WriteSample(Dir("layout"), McapCompression::kNone, 10, 1 << 20, false));
  ExpectSample(m, 10);
  // a chunk with the schema and channels only (the first metadata closes it: no message index),
  // the metadata, a chunk with the messages and its two message indexes, the metadata, DataEnd,
  // the summary (Schema, Channels, Statistics, ChunkIndexes, MetadataIndexes), SummaryOffsets,
  // Footer: the file's opcodes in order
  std::vector<int> opcodes;
  for (const test::McapRecord& r : m.top) opcodes.push_back(r.opcode);
  const std::vector<int> want = {0x01, 0x06, 0x0C, 0x06, 0x07, 0x07, 0x0C, 0x0F, 0x03, 0x04, 0x04,
                                 0x0B, 0x08, 0x08, 0x0D, 0x0D, 0x0E, 0x0E, 0x0E, 0x0E, 0x0E, 0x02};
  EXPECT_EQ(opcodes, want);
  EXPECT_EQ(m.chunk_compressions, (std::vector<std::string>{"", ""}));
}

TEST(McapWriter, ChunksCloseAtTheirSizeAndEachIsIndexed) {
  const McapContents m =
      ReadMcapFile(WriteSample(Dir("chunks"), McapCompression::kZstd, 2000, 4096, false));
  ExpectSample(m, 2000);
  // ~170 kB of records in 4 kB chunks
  EXPECT_GT(m.chunk_compressions.size(), 40u);
  EXPECT_LT(m.chunk_compressions.size(), 60u);
}

TEST(McapWriter, ZstdAndLz4RoundTripThroughTheirLibraries) {
  for (McapCompression c : {McapCompression::kZstd, McapCompression::kLz4}) {
    const std::string name = McapCompressionName(c);
    const McapContents m = ReadMcapFile(WriteSample(Dir(name), c, 3000, 64 * 1024, false));
    ExpectSample(m, 3000);
    ASSERT_FALSE(m.chunk_compressions.empty());
    for (const std::string& compression : m.chunk_compressions) EXPECT_EQ(compression, name);
  }
}

TEST(McapWriter, InTheBackgroundTheContentsAreTheSame) {
  // (the chunk boundaries may differ: a handover the writer thread's lock defers grows a chunk)
  ExpectSample(
      ReadMcapFile(WriteSample(Dir("background"), McapCompression::kZstd, 20000, 8192, true)),
      20000);
}

TEST(McapWriter, EveryTruncationIsRejected) {
  const std::vector<std::uint8_t> file =
      test::ReadFileBytes(WriteSample(Dir("truncate"), McapCompression::kLz4, 300, 4096, false));
  for (std::size_t cut = 0; cut < file.size(); cut += 1 + cut / 50) {
    const std::vector<std::uint8_t> part(file.begin(), file.begin() + cut);
    EXPECT_THROW(ReadMcap(part), std::runtime_error) << "cut at " << cut;
  }
  // and a flipped byte inside a chunk fails its CRC
  std::vector<std::uint8_t> flipped = file;
  flipped[file.size() / 3] ^= 0x01;
  EXPECT_THROW(ReadMcap(flipped), std::runtime_error);
}

TEST(McapWriter, AnUnwritablePathIsAnOutputErrorNamingIt) {
  const std::string dir = Dir("unwritable");
  const std::string not_a_dir = dir + "/file";
  std::fclose(std::fopen(not_a_dir.c_str(), "w"));
  const std::string path = not_a_dir + "/run.mcap";
  try {
    McapWriter writer(path, McapWriterOptions{});
    FAIL() << "no error";
  } catch (const OutputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(McapWriter, WithoutCommitNothingIsLeft) {
  const std::string dir = Dir("abandoned");
  {
    McapWriter writer(dir + "/run.mcap", McapWriterOptions{});
    writer.WriteInBackground();
    const std::uint16_t c = writer.AddChannel(0, "/x", "cdr", {});
    for (int i = 0; i < 10000; ++i) writer.WriteMessage(c, i, i, "abcdefgh", 8);
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

TEST(McapWriter, OptionsAreValidated) {
  McapWriterOptions options;
  options.chunk_bytes = 10;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
  options = McapWriterOptions{};
  options.zstd_level = 0;
  EXPECT_THROW(options.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace teleop::app
