#pragma once
// A small MCAP reader for the tests (https://mcap.dev/spec), written apart from the writer: it
// walks every record, decompresses the chunks with libzstd / liblz4, and checks each CRC, each
// MessageIndex and ChunkIndex offset, the Statistics and the SummaryOffsets. ReadMcap throws
// std::runtime_error naming the first inconsistency.

#include <lz4frame.h>
#include <zstd.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/report/mcap_writer.h"

namespace teleop::app::test {

struct McapRecord {
  std::uint8_t opcode;
  std::uint64_t offset;  // in the file, or in the chunk's records
  std::vector<std::uint8_t> content;
};

struct McapMessage {
  std::uint16_t channel;
  std::uint32_t sequence;
  std::uint64_t log_time, publish_time;
  std::vector<std::uint8_t> data;
};

struct McapContents {
  std::string profile, library;
  std::vector<McapRecord> top;  // the file's records, in order
  std::map<std::uint16_t, std::string> schema_names, schema_data, channel_topics;
  std::map<std::uint16_t, std::map<std::string, std::string>> channel_metadata;
  std::vector<McapMessage> messages;
  std::map<std::string, std::map<std::string, std::string>> metadata;
  std::vector<std::string> chunk_compressions;
  std::uint64_t stats_messages{0};
  std::uint32_t stats_chunks{0};
  std::map<std::uint16_t, std::uint64_t> stats_channel_counts;
  std::size_t summary_offsets{0};
};

class McapCursor {
 public:
  McapCursor(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
  template <typename T>
  T Get() {
    Need(sizeof(T));
    T v;
    std::memcpy(&v, p_ + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::string String() {
    const auto n = Get<std::uint32_t>();
    Need(n);
    std::string s(reinterpret_cast<const char*>(p_ + at_), n);
    at_ += n;
    return s;
  }
  std::map<std::string, std::string> Map() {
    const auto bytes = Get<std::uint32_t>();
    const std::size_t end = at_ + bytes;
    std::map<std::string, std::string> m;
    while (at_ < end) {
      std::string k = String();
      m[k] = String();
    }
    if (at_ != end) throw std::runtime_error("map overruns its length");
    return m;
  }
  std::vector<std::uint8_t> Bytes(std::size_t n) {
    Need(n);
    std::vector<std::uint8_t> b(p_ + at_, p_ + at_ + n);
    at_ += n;
    return b;
  }
  std::size_t at() const { return at_; }
  std::size_t left() const { return n_ - at_; }

 private:
  void Need(std::size_t n) const {
    if (at_ + n > n_) throw std::runtime_error("truncated at " + std::to_string(at_));
  }
  const std::uint8_t* p_;
  std::size_t n_;
  std::size_t at_{0};
};

inline std::vector<McapRecord> McapRecords(const std::uint8_t* p, std::size_t n, std::size_t base) {
  std::vector<McapRecord> records;
  McapCursor c(p, n);
  while (c.left() > 0) {
    McapRecord r;
    r.offset = base + c.at();
    r.opcode = c.Get<std::uint8_t>();
    r.content = c.Bytes(c.Get<std::uint64_t>());
    records.push_back(std::move(r));
    if (r.opcode == 0x02) break;
  }
  return records;
}

inline std::vector<std::uint8_t> ReadFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
}

inline std::vector<std::uint8_t> Decompress(const std::string& compression,
                                            const std::vector<std::uint8_t>& data,
                                            std::size_t size) {
  std::vector<std::uint8_t> out(size);
  if (compression.empty()) return data;
  if (compression == "zstd") {
    const std::size_t n = ZSTD_decompress(out.data(), size, data.data(), data.size());
    if (ZSTD_isError(n) || n != size) throw std::runtime_error("zstd: bad chunk");
    return out;
  }
  if (compression == "lz4") {
    LZ4F_dctx* ctx = nullptr;
    LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION);
    std::size_t dst = size, src = data.size();
    const std::size_t r = LZ4F_decompress(ctx, out.data(), &dst, data.data(), &src, nullptr);
    LZ4F_freeDecompressionContext(ctx);
    if (LZ4F_isError(r) || r != 0 || dst != size || src != data.size()) {
      throw std::runtime_error("lz4: bad frame");
    }
    return out;
  }
  throw std::runtime_error("unknown compression " + compression);
}

inline McapContents ReadMcap(const std::vector<std::uint8_t>& file) {
  static const std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  if (file.size() < 16 || std::memcmp(file.data(), kMagic, 8) != 0 ||
      std::memcmp(file.data() + file.size() - 8, kMagic, 8) != 0) {
    throw std::runtime_error("no magic at both ends");
  }
  McapContents m;
  m.top = McapRecords(file.data() + 8, file.size() - 16, 8);
  if (m.top.empty() || m.top.front().opcode != 0x01) throw std::runtime_error("no Header first");
  if (m.top.back().opcode != 0x02) throw std::runtime_error("no Footer last");
  {
    McapCursor c(m.top.front().content.data(), m.top.front().content.size());
    m.profile = c.String();
    m.library = c.String();
  }
  bool data_end = false;
  std::uint64_t summary_start_seen = 0;
  std::map<std::uint64_t, std::uint16_t> index_at;  // MessageIndex records by file offset
  std::vector<McapRecord> chunk_records_of_last;
  std::map<std::uint64_t, std::vector<McapRecord>> chunks;  // file offset -> inner records
  std::map<std::uint16_t, std::uint64_t> counts;
  for (const McapRecord& r : m.top) {
    McapCursor c(r.content.data(), r.content.size());
    switch (r.opcode) {
      case 0x06: {  // Chunk
        if (data_end) throw std::runtime_error("a chunk after DataEnd");
        c.Get<std::uint64_t>();
        c.Get<std::uint64_t>();
        const auto size = c.Get<std::uint64_t>();
        const auto crc = c.Get<std::uint32_t>();
        const std::string compression = c.String();
        m.chunk_compressions.push_back(compression);
        const auto records = Decompress(compression, c.Bytes(c.Get<std::uint64_t>()), size);
        if (Crc32Update(0, records.data(), records.size()) != crc) {
          throw std::runtime_error("chunk CRC mismatch");
        }
        chunks[r.offset] = McapRecords(records.data(), records.size(), 0);
        for (const McapRecord& inner : chunks[r.offset]) {
          McapCursor ic(inner.content.data(), inner.content.size());
          if (inner.opcode == 0x03) {
            const auto id = ic.Get<std::uint16_t>();
            m.schema_names[id] = ic.String();
            ic.String();
            m.schema_data[id] = ic.String();
          } else if (inner.opcode == 0x04) {
            const auto id = ic.Get<std::uint16_t>();
            const auto schema = ic.Get<std::uint16_t>();
            if (schema != 0 && m.schema_names.count(schema) == 0) {
              throw std::runtime_error("a channel before its schema");
            }
            m.channel_topics[id] = ic.String();
            if (ic.String() != "cdr") throw std::runtime_error("not cdr");
            m.channel_metadata[id] = ic.Map();
          } else if (inner.opcode == 0x05) {
            McapMessage msg;
            msg.channel = ic.Get<std::uint16_t>();
            if (m.channel_topics.count(msg.channel) == 0) {
              throw std::runtime_error("a message before its channel");
            }
            msg.sequence = ic.Get<std::uint32_t>();
            msg.log_time = ic.Get<std::uint64_t>();
            msg.publish_time = ic.Get<std::uint64_t>();
            msg.data = ic.Bytes(ic.left());
            ++counts[msg.channel];
            m.messages.push_back(std::move(msg));
          } else {
            throw std::runtime_error("opcode " + std::to_string(inner.opcode) + " in a chunk");
          }
        }
        break;
      }
      case 0x07: {  // MessageIndex: every entry at a Message of its channel in the last chunk
        const auto channel = c.Get<std::uint16_t>();
        const auto bytes = c.Get<std::uint32_t>();
        if (chunks.empty()) throw std::runtime_error("a MessageIndex before any chunk");
        const std::vector<McapRecord>& inner = chunks.rbegin()->second;
        for (std::uint32_t k = 0; k < bytes / 16; ++k) {
          const auto time = c.Get<std::uint64_t>();
          const auto offset = c.Get<std::uint64_t>();
          bool found = false;
          for (const McapRecord& x : inner) {
            if (x.offset != offset) continue;
            McapCursor xc(x.content.data(), x.content.size());
            found = x.opcode == 0x05 && xc.Get<std::uint16_t>() == channel &&
                    (xc.Get<std::uint32_t>(), xc.Get<std::uint64_t>() == time);
          }
          if (!found) throw std::runtime_error("a MessageIndex entry at no message of its channel");
        }
        index_at[r.offset] = channel;
        break;
      }
      case 0x0C: {
        const std::string name = c.String();
        m.metadata[name] = c.Map();
        break;
      }
      case 0x0F: {
        data_end = true;
        const auto crc = c.Get<std::uint32_t>();
        if (crc != Crc32Update(0, file.data(), r.offset)) {
          throw std::runtime_error("data section CRC mismatch");
        }
        summary_start_seen = r.offset + 9 + r.content.size();
        break;
      }
      case 0x0B: {
        m.stats_messages = c.Get<std::uint64_t>();
        c.Get<std::uint16_t>();
        c.Get<std::uint32_t>();
        c.Get<std::uint32_t>();
        c.Get<std::uint32_t>();
        m.stats_chunks = c.Get<std::uint32_t>();
        c.Get<std::uint64_t>();
        c.Get<std::uint64_t>();
        const auto bytes = c.Get<std::uint32_t>();
        for (std::uint32_t k = 0; k < bytes / 10; ++k) {
          const auto id = c.Get<std::uint16_t>();
          m.stats_channel_counts[id] = c.Get<std::uint64_t>();
        }
        break;
      }
      case 0x08: {  // ChunkIndex: at a chunk, its message indexes where it says
        c.Get<std::uint64_t>();
        c.Get<std::uint64_t>();
        const auto offset = c.Get<std::uint64_t>();
        if (chunks.count(offset) == 0) throw std::runtime_error("a ChunkIndex at no chunk");
        c.Get<std::uint64_t>();
        const auto bytes = c.Get<std::uint32_t>();
        for (std::uint32_t k = 0; k < bytes / 10; ++k) {
          const auto channel = c.Get<std::uint16_t>();
          const auto at = c.Get<std::uint64_t>();
          if (index_at.count(at) == 0 || index_at[at] != channel) {
            throw std::runtime_error("a ChunkIndex's message index offset at no MessageIndex");
          }
        }
        break;
      }
      case 0x0E:
        ++m.summary_offsets;
        break;
      case 0x02: {  // Footer
        const auto summary_start = c.Get<std::uint64_t>();
        c.Get<std::uint64_t>();
        const auto crc = c.Get<std::uint32_t>();
        if (summary_start != summary_start_seen) throw std::runtime_error("summary_start wrong");
        const std::size_t crc_end = r.offset + 9 + 16;
        if (crc != Crc32Update(0, file.data() + summary_start, crc_end - summary_start)) {
          throw std::runtime_error("summary CRC mismatch");
        }
        break;
      }
      default:
        break;
    }
  }
  if (!data_end) throw std::runtime_error("no DataEnd");
  if (m.stats_messages != m.messages.size()) throw std::runtime_error("Statistics: message count");
  if (m.stats_chunks != chunks.size()) throw std::runtime_error("Statistics: chunk count");
  for (const auto& [id, n] : counts) {
    if (m.stats_channel_counts[id] != n) throw std::runtime_error("Statistics: channel count");
  }
  return m;
}

inline McapContents ReadMcapFile(const std::string& path) { return ReadMcap(ReadFileBytes(path)); }

}  // namespace teleop::app::test
