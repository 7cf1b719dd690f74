#pragma once
/// McapWriter: an MCAP file (https://mcap.dev/spec, version 0 of the format) written from
/// scratch, chunked and indexed so that readers can seek, with every CRC filled in.
///
/// The layout it writes, with the records' fields as the specification defines them (all
/// integers little-endian; `str` = u32 byte length + UTF-8; `bytes` = u32 length + bytes;
/// `map` = u32 byte length + key/value pairs; times u64 nanoseconds):
///
///   magic          89 4D 43 41 50 30 0D 0A ("\x89MCAP0\r\n")
///   every record   u8 opcode, u64 content length, content
///   0x01 Header    profile str, library str
///   -- data section --
///   0x06 Chunk     message_start_time u64, message_end_time u64, uncompressed_size u64,
///                  uncompressed_crc u32 (CRC-32 of the uncompressed records), compression str
///                  ("" | "zstd" | "lz4": the LZ4 *frame* format), records: u64 length + bytes.
///                  The records inside: 0x03 Schema (id u16, name str, encoding str, data bytes),
///                  0x04 Channel (id u16, schema_id u16, topic str, message_encoding str,
///                  metadata map<str,str>), 0x05 Message (channel_id u16, sequence u32, log_time
///                  u64, publish_time u64, data: the rest of the record)
///   0x07 MessageIndex  after each chunk, one per channel with messages in it: channel_id u16,
///                  records: u32 byte length + (log_time u64, offset u64)* where offset counts
///                  from the start of the chunk's uncompressed records
///   0x0C Metadata  name str, metadata map<str,str> (never inside a chunk)
///   0x0F DataEnd   data_section_crc u32: CRC-32 of every byte from the file's first magic to the
///                  end of the last data record
///   -- summary section --
///   0x03 Schema, 0x04 Channel      again, every one
///   0x0B Statistics message_count u64, schema_count u16, channel_count u32, attachment_count
///                  u32, metadata_count u32, chunk_count u32, message_start_time u64,
///                  message_end_time u64, channel_message_counts map<u16,u64>
///   0x08 ChunkIndex message_start_time u64, message_end_time u64, chunk_start_offset u64,
///                  chunk_length u64, message_index_offsets map<u16,u64>, message_index_length
///                  u64, compression str, compressed_size u64, uncompressed_size u64
///   0x0D MetadataIndex offset u64, length u64, name str
///   -- summary offset section --
///   0x0E SummaryOffset group_opcode u8, group_start u64, group_length u64 (one per group above)
///   0x02 Footer    summary_start u64, summary_offset_start u64, summary_crc u32: CRC-32 of every
///                  byte from summary_start through the Footer's summary_offset_start field
///   magic
///
/// CRC-32 is the standard one (reflected polynomial 0xEDB88320): zlib's crc32.
///
/// Contract
/// - The file is "<path>.partial" until Commit() renames it (AtomicFile): a writer destroyed
///   without Commit(), or a Commit() that fails, leaves nothing under `path`. Every failure is
///   an OutputError that names the file.
/// - Schemas and channels may be added at any time; they go into the open chunk before the
///   first message that uses them, and all of them into the summary.
/// - Messages go into the open chunk; a chunk is closed when its records reach chunk_bytes.
///   BeginMessage/EndMessage let the caller serialise straight into the chunk: after the first
///   chunks nothing is allocated per message (the buffers are recycled).
/// - WriteInBackground(): from then on closed chunks are compressed and written by a thread of
///   the writer's own; the producer hands a chunk over only if the lock is free at once
///   (try_lock), else it keeps filling a longer chunk, and it waits only when a chunk has grown
///   to kMaxChunkGrowth times chunk_bytes or kMaxQueuedChunks wait (a disk slower than the
///   producer). Without it, closing a chunk compresses and writes it on the caller's thread.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "app/report/atomic_file.h"

namespace teleop::app {

/// CRC-32 (IEEE 802.3, as zlib's): Crc32Update(0, data, n) of "123456789" is 0xCBF43926; chains:
/// Crc32Update(Crc32Update(0, a), b) is the CRC of a then b.
std::uint32_t Crc32Update(std::uint32_t crc, const void* data, std::size_t size);

enum class McapCompression { kNone, kZstd, kLz4 };
/// "", "zstd", "lz4": the Chunk record's compression field.
const char* McapCompressionName(McapCompression compression);

struct McapWriterOptions {
  std::string profile{"ros2"};
  std::string library;  ///< the Header's library field, e.g. "teleop 0.9.0"
  McapCompression compression{McapCompression::kZstd};
  /// a chunk closes when its uncompressed records reach this size
  std::size_t chunk_bytes{1 << 20};
  /// zstd's level (ZSTD_minCLevel() to ZSTD_maxCLevel(), not 0, which zstd reads as its
  /// default): -1, zstd's first fast level (`zstd --fast=1`), chosen on box_press's run.mcap:
  /// twice level 1's speed for a 2 % larger file (level 3 is 1 % smaller than level 1 and slower;
  /// the levels up to 15 are no smaller)
  int zstd_level{-1};
  /// Throws std::invalid_argument naming the field.
  void Validate() const;
};

using McapMetadata = std::vector<std::pair<std::string, std::string>>;

class McapWriter {
 public:
  /// Opens "<path>.partial" and writes the magic and the Header. Throws OutputError.
  McapWriter(std::string path, McapWriterOptions options);
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Returns the schema id (1, 2, ...).
  std::uint16_t AddSchema(const std::string& name, const std::string& encoding,
                          const std::string& data);
  /// Returns the channel id (0, 1, ...). `schema_id`: one AddSchema returned, or 0 (none).
  std::uint16_t AddChannel(std::uint16_t schema_id, const std::string& topic,
                           const std::string& message_encoding, const McapMetadata& metadata);

  /// Starts a Message record in the open chunk and returns the buffer to append its data to
  /// (valid until EndMessage). The sequence number is the channel's count of messages so far.
  std::vector<std::uint8_t>* BeginMessage(std::uint16_t channel_id, std::uint64_t log_time_ns,
                                          std::uint64_t publish_time_ns);
  /// Completes the record; closes the chunk if it is full.
  void EndMessage();
  /// BeginMessage, the bytes, EndMessage.
  void WriteMessage(std::uint16_t channel_id, std::uint64_t log_time_ns,
                    std::uint64_t publish_time_ns, const void* data, std::size_t size);

  /// A Metadata record (closes the open chunk first, as a metadata record sits between chunks).
  void AddMetadata(const std::string& name, const McapMetadata& metadata);

  /// See the file comment. Call once, from the producer's thread.
  void WriteInBackground();

  /// Writes the last chunk, DataEnd, the summary, the footer and the magic, and renames the
  /// file into place. Throws OutputError (the partial file is removed).
  void Commit();

  const std::string& path() const { return file_.path(); }
  std::uint64_t message_count() const { return message_count_; }

 private:
  static constexpr std::size_t kMaxQueuedChunks = 16;
  static constexpr std::size_t kMaxChunkGrowth = 8;

  struct IndexEntry {
    std::uint64_t log_time_ns, offset;
  };
  // a chunk being filled, or closed and waiting to be written; or (raw) a record to write as is
  struct Block {
    bool raw{false};
    std::string metadata_name;  // raw: the Metadata record's name, for its index
    std::vector<std::uint8_t> records;
    std::vector<std::vector<IndexEntry>> index;  // by channel id
    std::uint64_t start_ns{0}, end_ns{0};
    bool has_messages{false};
    void Clear();
  };
  struct ChunkIndex {
    std::uint64_t start_ns, end_ns, offset, length, index_length, compressed, uncompressed;
    std::vector<std::pair<std::uint16_t, std::uint64_t>> index_offsets;
  };
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };

  void CloseChunk(bool insist);  // hands the open chunk over (or writes it)
  void Process(Block* block);    // compresses and writes; on the writer thread in background
  void WriteChunk(Block* block);
  void Write(const void* data, std::size_t size);  // to the file, with the offset and data CRC
  void WriteQueued();                              // the writer thread
  void StopThread();
  Block TakeSpare();

  AtomicFile file_;
  McapWriterOptions options_;
  std::vector<std::uint8_t> schema_records_, channel_records_;  // for the summary
  std::vector<std::uint64_t> channel_counts_;                   // by channel id
  std::uint64_t message_count_{0}, start_ns_{0}, end_ns_{0};
  std::size_t message_start_{0};  // the open message's record start in current_.records
  std::uint16_t message_channel_{0};
  std::uint32_t metadata_count_{0};
  std::uint16_t schema_count_{0};
  Block current_;

  // the writer's side (the thread's while it runs)
  std::uint64_t offset_{0};
  std::uint32_t data_crc_{0};
  bool failed_{false};
  std::string error_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<MetadataIndex> metadata_indexes_;
  std::vector<std::uint8_t> compressed_, scratch_;
  void* zstd_ctx_{nullptr};

  // the handover
  std::mutex mutex_;
  std::condition_variable queued_, drained_;
  std::deque<Block> full_;    // guarded by mutex_
  std::vector<Block> spare_;  // guarded by mutex_
  bool finishing_{false};     // guarded by mutex_
  std::thread thread_;
  bool committed_{false};
};

}  // namespace teleop::app
