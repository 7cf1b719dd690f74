#include "app/report/mcap_writer.h"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace teleop::app {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "the MCAP and CDR encoders copy integers in host order, little-endian");

using Bytes = std::vector<std::uint8_t>;

// https://mcap.dev/spec: "Magic", "Opcodes"
constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
constexpr std::size_t kRecordPrefix = 9;  // opcode + u64 length

void PutBytes(Bytes* b, const void* data, std::size_t size) {
  const std::size_t at = b->size();
  b->resize(at + size);
  if (size > 0) std::memcpy(b->data() + at, data, size);
}
template <typename T>
void Put(Bytes* b, T value) {
  PutBytes(b, &value, sizeof(T));
}
void PutString(Bytes* b, const std::string& s) {
  Put<std::uint32_t>(b, static_cast<std::uint32_t>(s.size()));
  PutBytes(b, s.data(), s.size());
}
void PutMap(Bytes* b, const McapMetadata& map) {
  std::size_t length = 0;
  for (const auto& [k, v] : map) length += 8 + k.size() + v.size();
  Put<std::uint32_t>(b, static_cast<std::uint32_t>(length));
  for (const auto& [k, v] : map) {
    PutString(b, k);
    PutString(b, v);
  }
}
std::size_t BeginRecord(Bytes* b, std::uint8_t opcode) {
  const std::size_t at = b->size();
  Put<std::uint8_t>(b, opcode);
  Put<std::uint64_t>(b, 0);
  return at;
}
void EndRecord(Bytes* b, std::size_t at) {
  const std::uint64_t length = b->size() - at - kRecordPrefix;
  std::memcpy(b->data() + at + 1, &length, sizeof(length));
}

}  // namespace

std::uint32_t Crc32Update(std::uint32_t crc, const void* data, std::size_t size) {
  // zlib's crc32 is the specification's CRC-32 and three times as fast as a slicing-by-8 table
  // here (9 ms against 3 ms for a box_press run's 17 MB); it takes at most a uInt per call
  const auto* p = static_cast<const Bytef*>(data);
  uLong c = crc;
  while (size > 0) {
    const uInt n = size > (1u << 30) ? (1u << 30) : static_cast<uInt>(size);
    c = crc32(c, p, n);
    p += n;
    size -= n;
  }
  return static_cast<std::uint32_t>(c);
}

const char* McapCompressionName(McapCompression compression) {
  switch (compression) {
    case McapCompression::kZstd:
      return "zstd";
    case McapCompression::kLz4:
      return "lz4";
    case McapCompression::kNone:
      break;
  }
  return "";
}

void McapWriterOptions::Validate() const {
  if (chunk_bytes < 1024) throw std::invalid_argument("chunk_bytes: expected at least 1024");
  if (zstd_level == 0 || zstd_level < ZSTD_minCLevel() || zstd_level > ZSTD_maxCLevel()) {
    throw std::invalid_argument("zstd_level: expected " + std::to_string(ZSTD_minCLevel()) +
                                " to " + std::to_string(ZSTD_maxCLevel()) + ", not 0");
  }
}

void McapWriter::Block::Clear() {
  raw = false;
  metadata_name.clear();
  records.clear();
  for (std::vector<IndexEntry>& entries : index) entries.clear();
  start_ns = end_ns = 0;
  has_messages = false;
}

McapWriter::McapWriter(std::string path, McapWriterOptions options)
    : file_(std::move(path)), options_(std::move(options)) {
  options_.Validate();
  if (options_.compression == McapCompression::kZstd) {
    zstd_ctx_ = ZSTD_createCCtx();
    if (zstd_ctx_ == nullptr) throw OutputError(file_.path() + ": cannot create a zstd context");
  }
  current_.records.reserve(options_.chunk_bytes + options_.chunk_bytes / 4);
  Bytes start;
  PutBytes(&start, kMagic, sizeof(kMagic));
  const std::size_t at = BeginRecord(&start, kHeader);
  PutString(&start, options_.profile);
  PutString(&start, options_.library);
  EndRecord(&start, at);
  Write(start.data(), start.size());
  if (failed_) throw OutputError(error_);
}

McapWriter::~McapWriter() {
  StopThread();
  if (zstd_ctx_ != nullptr) ZSTD_freeCCtx(static_cast<ZSTD_CCtx*>(zstd_ctx_));
}

std::uint16_t McapWriter::AddSchema(const std::string& name, const std::string& encoding,
                                    const std::string& data) {
  // ids count the schemas: 1, 2, ... (0 means "no schema")
  if (schema_count_ == 0xFFFF) throw std::length_error("McapWriter: too many schemas");
  const std::uint16_t schema_id = ++schema_count_;
  Bytes record;
  const std::size_t at = BeginRecord(&record, kSchema);
  Put<std::uint16_t>(&record, schema_id);
  PutString(&record, name);
  PutString(&record, encoding);
  PutString(&record, data);
  EndRecord(&record, at);
  PutBytes(&schema_records_, record.data(), record.size());
  PutBytes(&current_.records, record.data(), record.size());
  return schema_id;
}

std::uint16_t McapWriter::AddChannel(std::uint16_t schema_id, const std::string& topic,
                                     const std::string& message_encoding,
                                     const McapMetadata& metadata) {
  if (channel_counts_.size() >= 0xFFFF) throw std::length_error("McapWriter: too many channels");
  const auto id = static_cast<std::uint16_t>(channel_counts_.size());
  Bytes record;
  const std::size_t at = BeginRecord(&record, kChannel);
  Put<std::uint16_t>(&record, id);
  Put<std::uint16_t>(&record, schema_id);
  PutString(&record, topic);
  PutString(&record, message_encoding);
  PutMap(&record, metadata);
  EndRecord(&record, at);
  PutBytes(&channel_records_, record.data(), record.size());
  PutBytes(&current_.records, record.data(), record.size());
  channel_counts_.push_back(0);
  return id;
}

std::vector<std::uint8_t>* McapWriter::BeginMessage(std::uint16_t channel_id,
                                                    std::uint64_t log_time_ns,
                                                    std::uint64_t publish_time_ns) {
  if (channel_id >= channel_counts_.size()) {
    throw std::invalid_argument("McapWriter: channel " + std::to_string(channel_id) +
                                " was never added");
  }
  Bytes* b = &current_.records;
  message_start_ = b->size();
  message_channel_ = channel_id;
  // opcode, length (patched by EndMessage), channel_id, sequence, log_time, publish_time
  std::uint8_t head[kRecordPrefix + 2 + 4 + 8 + 8] = {kMessage};
  const auto sequence = static_cast<std::uint32_t>(channel_counts_[channel_id]);
  std::memcpy(head + 9, &channel_id, 2);
  std::memcpy(head + 11, &sequence, 4);
  std::memcpy(head + 15, &log_time_ns, 8);
  std::memcpy(head + 23, &publish_time_ns, 8);
  PutBytes(b, head, sizeof(head));
  if (current_.index.size() < channel_counts_.size()) current_.index.resize(channel_counts_.size());
  current_.index[channel_id].push_back({log_time_ns, message_start_});
  if (!current_.has_messages || log_time_ns < current_.start_ns) current_.start_ns = log_time_ns;
  if (!current_.has_messages || log_time_ns > current_.end_ns) current_.end_ns = log_time_ns;
  if (message_count_ == 0 || log_time_ns < start_ns_) start_ns_ = log_time_ns;
  if (message_count_ == 0 || log_time_ns > end_ns_) end_ns_ = log_time_ns;
  current_.has_messages = true;
  ++channel_counts_[channel_id];
  ++message_count_;
  return b;
}

void McapWriter::EndMessage() {
  EndRecord(&current_.records, message_start_);
  if (current_.records.size() >= options_.chunk_bytes) {
    CloseChunk(current_.records.size() >= kMaxChunkGrowth * options_.chunk_bytes);
  }
}

void McapWriter::WriteMessage(std::uint16_t channel_id, std::uint64_t log_time_ns,
                              std::uint64_t publish_time_ns, const void* data, std::size_t size) {
  PutBytes(BeginMessage(channel_id, log_time_ns, publish_time_ns), data, size);
  EndMessage();
}

void McapWriter::AddMetadata(const std::string& name, const McapMetadata& metadata) {
  if (!current_.records.empty()) CloseChunk(true);
  Block block = TakeSpare();
  block.raw = true;
  block.metadata_name = name;
  const std::size_t at = BeginRecord(&block.records, kMetadata);
  PutString(&block.records, name);
  PutMap(&block.records, metadata);
  EndRecord(&block.records, at);
  ++metadata_count_;
  if (!thread_.joinable()) {
    Process(&block);
    return;
  }
  std::unique_lock<std::mutex> lock(mutex_);
  drained_.wait(lock, [this] { return full_.size() < kMaxQueuedChunks; });
  full_.push_back(std::move(block));
  lock.unlock();
  queued_.notify_one();
}

McapWriter::Block McapWriter::TakeSpare() {
  Block block;
  if (thread_.joinable()) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!spare_.empty()) {
      block = std::move(spare_.back());
      spare_.pop_back();
    }
  }
  block.Clear();
  return block;
}

void McapWriter::CloseChunk(bool insist) {
  if (!thread_.joinable()) {
    Process(&current_);
    current_.Clear();
    return;
  }
  // a real-time producer must not wait for a writer thread the scheduler has put aside: it
  // tries the lock and else goes on filling a longer chunk; only a chunk grown far past its
  // size insists (as app/report/background_writer.h does)
  std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
  if (insist) {
    lock.lock();
  } else if (!lock.try_lock()) {
    return;
  }
  drained_.wait(lock, [this] { return full_.size() < kMaxQueuedChunks; });
  full_.push_back(std::move(current_));
  Block next;
  if (!spare_.empty()) {
    next = std::move(spare_.back());
    spare_.pop_back();
  }
  lock.unlock();
  queued_.notify_one();
  next.Clear();
  if (next.records.capacity() < options_.chunk_bytes) {
    next.records.reserve(options_.chunk_bytes + options_.chunk_bytes / 4);
  }
  current_ = std::move(next);
}

void McapWriter::WriteInBackground() {
  if (thread_.joinable() || committed_) return;
  thread_ = std::thread([this] { WriteQueued(); });
}

void McapWriter::WriteQueued() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    queued_.wait(lock, [this] { return !full_.empty() || finishing_; });
    if (full_.empty()) return;
    Block block = std::move(full_.front());
    full_.pop_front();
    lock.unlock();
    // compression and the disk outside the lock: the producer can hand over meanwhile
    Process(&block);
    lock.lock();
    spare_.push_back(std::move(block));
    drained_.notify_one();
  }
}

void McapWriter::StopThread() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    finishing_ = true;
  }
  queued_.notify_one();
  thread_.join();
}

void McapWriter::Process(Block* block) {
  if (failed_) return;  // the rest is dropped once a write fails
  if (block->raw) {
    metadata_indexes_.push_back({offset_, block->records.size(), block->metadata_name});
    Write(block->records.data(), block->records.size());
    return;
  }
  if (!block->records.empty()) WriteChunk(block);
}

void McapWriter::WriteChunk(Block* block) {
  const Bytes& records = block->records;
  const std::uint32_t crc = Crc32Update(0, records.data(), records.size());
  const std::uint8_t* payload = records.data();
  std::size_t payload_size = records.size();
  switch (options_.compression) {
    case McapCompression::kNone:
      break;
    case McapCompression::kZstd: {
      // grown, never shrunk: a resize per chunk would zero-fill the whole buffer again
      if (compressed_.size() < ZSTD_compressBound(records.size())) {
        compressed_.resize(ZSTD_compressBound(records.size()));
      }
      const std::size_t n = ZSTD_compressCCtx(static_cast<ZSTD_CCtx*>(zstd_ctx_),
                                              compressed_.data(), compressed_.size(),
                                              records.data(), records.size(), options_.zstd_level);
      if (ZSTD_isError(n)) {
        failed_ = true;
        error_ = file_.path() + ": zstd compression failed (" + ZSTD_getErrorName(n) + ")";
        return;
      }
      payload = compressed_.data();
      payload_size = n;
      break;
    }
    case McapCompression::kLz4: {
      // the LZ4 frame format (https://mcap.dev/spec, "Chunk": lz4 is an LZ4 frame)
      LZ4F_preferences_t preferences;
      std::memset(&preferences, 0, sizeof(preferences));
      preferences.frameInfo.contentSize = records.size();
      const std::size_t bound = LZ4F_compressFrameBound(records.size(), &preferences);
      if (compressed_.size() < bound) compressed_.resize(bound);
      const std::size_t n = LZ4F_compressFrame(compressed_.data(), compressed_.size(),
                                               records.data(), records.size(), &preferences);
      if (LZ4F_isError(n)) {
        failed_ = true;
        error_ = file_.path() + ": lz4 compression failed (" + LZ4F_getErrorName(n) + ")";
        return;
      }
      payload = compressed_.data();
      payload_size = n;
      break;
    }
  }
  ChunkIndex index;
  index.start_ns = block->start_ns;
  index.end_ns = block->end_ns;
  index.offset = offset_;
  index.compressed = payload_size;
  index.uncompressed = records.size();
  scratch_.clear();
  const std::string compression = McapCompressionName(options_.compression);
  Put<std::uint8_t>(&scratch_, kChunk);
  Put<std::uint64_t>(&scratch_, 8 + 8 + 8 + 4 + 4 + compression.size() + 8 + payload_size);
  Put<std::uint64_t>(&scratch_, block->start_ns);
  Put<std::uint64_t>(&scratch_, block->end_ns);
  Put<std::uint64_t>(&scratch_, records.size());
  Put<std::uint32_t>(&scratch_, crc);
  PutString(&scratch_, compression);
  Put<std::uint64_t>(&scratch_, payload_size);
  index.length = scratch_.size() + payload_size;
  Write(scratch_.data(), scratch_.size());
  Write(payload, payload_size);

  // one MessageIndex per channel with messages in the chunk, in channel order
  scratch_.clear();
  for (std::size_t c = 0; c < block->index.size(); ++c) {
    const std::vector<IndexEntry>& entries = block->index[c];
    if (entries.empty()) continue;
    index.index_offsets.emplace_back(static_cast<std::uint16_t>(c), offset_ + scratch_.size());
    const std::size_t at = BeginRecord(&scratch_, kMessageIndex);
    Put<std::uint16_t>(&scratch_, static_cast<std::uint16_t>(c));
    Put<std::uint32_t>(&scratch_, static_cast<std::uint32_t>(entries.size() * 16));
    PutBytes(&scratch_, entries.data(), entries.size() * sizeof(IndexEntry));
    EndRecord(&scratch_, at);
  }
  static_assert(sizeof(IndexEntry) == 16);
  index.index_length = scratch_.size();
  Write(scratch_.data(), scratch_.size());
  chunk_indexes_.push_back(std::move(index));
}

void McapWriter::Write(const void* data, std::size_t size) {
  if (failed_) return;
  data_crc_ = Crc32Update(data_crc_, data, size);
  offset_ += size;
  if (std::fwrite(data, 1, size, file_.stream()) != size) {
    failed_ = true;
    error_ = file_.path() + ": write failed (" + std::strerror(errno) + ")";
  }
}

void McapWriter::Commit() {
  if (committed_) return;
  committed_ = true;
  if (!current_.records.empty()) CloseChunk(true);
  StopThread();
  if (!current_.records.empty()) Process(&current_);  // a handover the try-lock skipped
  if (failed_) throw OutputError(error_);

  Bytes end;
  std::size_t at = BeginRecord(&end, kDataEnd);
  Put<std::uint32_t>(&end, data_crc_);
  EndRecord(&end, at);
  Write(end.data(), end.size());

  // the summary: its groups, each remembered for a SummaryOffset
  const std::uint64_t summary_start = offset_;
  Bytes summary;
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  auto group = [&](std::uint8_t opcode, const auto& write) {
    const std::size_t from = summary.size();
    write();
    if (summary.size() > from)
      groups.push_back({opcode, summary_start + from, summary.size() - from});
  };
  group(kSchema, [&] { PutBytes(&summary, schema_records_.data(), schema_records_.size()); });
  group(kChannel, [&] { PutBytes(&summary, channel_records_.data(), channel_records_.size()); });
  group(kStatistics, [&] {
    at = BeginRecord(&summary, kStatistics);
    Put<std::uint64_t>(&summary, message_count_);
    Put<std::uint16_t>(&summary, schema_count_);
    Put<std::uint32_t>(&summary, static_cast<std::uint32_t>(channel_counts_.size()));
    Put<std::uint32_t>(&summary, 0);  // attachments
    Put<std::uint32_t>(&summary, metadata_count_);
    Put<std::uint32_t>(&summary, static_cast<std::uint32_t>(chunk_indexes_.size()));
    Put<std::uint64_t>(&summary, start_ns_);
    Put<std::uint64_t>(&summary, end_ns_);
    Put<std::uint32_t>(&summary, static_cast<std::uint32_t>(channel_counts_.size() * 10));
    for (std::size_t c = 0; c < channel_counts_.size(); ++c) {
      Put<std::uint16_t>(&summary, static_cast<std::uint16_t>(c));
      Put<std::uint64_t>(&summary, channel_counts_[c]);
    }
    EndRecord(&summary, at);
  });
  group(kChunkIndex, [&] {
    for (const ChunkIndex& c : chunk_indexes_) {
      at = BeginRecord(&summary, kChunkIndex);
      Put<std::uint64_t>(&summary, c.start_ns);
      Put<std::uint64_t>(&summary, c.end_ns);
      Put<std::uint64_t>(&summary, c.offset);
      Put<std::uint64_t>(&summary, c.length);
      Put<std::uint32_t>(&summary, static_cast<std::uint32_t>(c.index_offsets.size() * 10));
      for (const auto& [channel, offset] : c.index_offsets) {
        Put<std::uint16_t>(&summary, channel);
        Put<std::uint64_t>(&summary, offset);
      }
      Put<std::uint64_t>(&summary, c.index_length);
      PutString(&summary, McapCompressionName(options_.compression));
      Put<std::uint64_t>(&summary, c.compressed);
      Put<std::uint64_t>(&summary, c.uncompressed);
      EndRecord(&summary, at);
    }
  });
  group(kMetadataIndex, [&] {
    for (const MetadataIndex& m : metadata_indexes_) {
      at = BeginRecord(&summary, kMetadataIndex);
      Put<std::uint64_t>(&summary, m.offset);
      Put<std::uint64_t>(&summary, m.length);
      PutString(&summary, m.name);
      EndRecord(&summary, at);
    }
  });
  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const Group& g : groups) {
    at = BeginRecord(&summary, kSummaryOffset);
    Put<std::uint8_t>(&summary, g.opcode);
    Put<std::uint64_t>(&summary, g.start);
    Put<std::uint64_t>(&summary, g.length);
    EndRecord(&summary, at);
  }
  at = BeginRecord(&summary, kFooter);
  Put<std::uint64_t>(&summary, summary_start);
  Put<std::uint64_t>(&summary, summary_offset_start);
  EndRecord(&summary, at);  // its length counts the CRC appended next
  std::uint64_t footer_length = 8 + 8 + 4;
  std::memcpy(summary.data() + at + 1, &footer_length, 8);
  Put<std::uint32_t>(&summary, Crc32Update(0, summary.data(), summary.size()));
  PutBytes(&summary, kMagic, sizeof(kMagic));
  Write(summary.data(), summary.size());
  if (failed_) throw OutputError(error_);
  file_.Commit();
}

}  // namespace teleop::app
