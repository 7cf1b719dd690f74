// libFuzzer driver for the MCAP writer's round trip (app/report/mcap_writer.h): the input is read
// as the options (compression, chunk size, background writing) and a sequence of calls (schemas,
// channels, messages whole or appended in pieces, metadata records); the committed file is read
// back by the tests' own reader (tests/app/mcap_test_reader.h, which checks every record, CRC,
// message index, chunk index and the statistics), and must hold exactly what was written: every
// message byte-equal and in order with its channel, sequence number and times, every schema,
// channel and metadata record (and each schema and channel again in the summary). A mismatch, an
// exception, a crash, a sanitizer report or a hang (-timeout) aborts the fuzzer.
#include <fuzzer/FuzzedDataProvider.h>

#include <cstddef>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/report/mcap_writer.h"
#include "tests/app/mcap_test_reader.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using teleop::app::McapMetadata;
namespace fuzz = teleop::app::fuzz;
namespace test = teleop::app::test;

McapMetadata ConsumeMap(FuzzedDataProvider* in) {
  McapMetadata map;
  for (int n = in->ConsumeIntegralInRange(0, 3); n > 0; --n) {
    std::string key = in->ConsumeRandomLengthString(16);
    map.emplace_back(std::move(key), in->ConsumeRandomLengthString(32));
  }
  return map;
}

// what the reader returns for a map: the last value of a key wins
std::map<std::string, std::string> AsRead(const McapMetadata& map) {
  std::map<std::string, std::string> out;
  for (const auto& [k, v] : map) out[k] = v;
  return out;
}

struct Expected {
  std::map<std::uint16_t, std::string> schema_names, schema_data, channel_topics;
  std::map<std::uint16_t, std::map<std::string, std::string>> channel_metadata;
  std::vector<test::McapMessage> messages;
  std::vector<std::uint32_t> sequences;  // by channel
  std::map<std::string, std::map<std::string, std::string>> metadata;
  std::size_t schemas{0}, channels{0};
};

std::uint16_t AddChannel(teleop::app::McapWriter* writer, FuzzedDataProvider* in, Expected* e) {
  const auto schema =
      in->ConsumeIntegralInRange<std::uint16_t>(0, static_cast<std::uint16_t>(e->schemas));
  const std::string topic = in->ConsumeRandomLengthString(32);
  const McapMetadata metadata = ConsumeMap(in);
  const std::uint16_t id = writer->AddChannel(schema, topic, "cdr", metadata);
  if (id != e->channels) fuzz::Finding("channel ids are not 0, 1, ...");
  e->channel_topics[id] = topic;
  e->channel_metadata[id] = AsRead(metadata);
  e->sequences.push_back(0);
  ++e->channels;
  return id;
}

void Compare(const test::McapContents& m, const Expected& e, const std::string& library) {
  if (m.profile != "ros2" || m.library != library) fuzz::Finding("the header reads back wrong");
  if (m.schema_names != e.schema_names || m.schema_data != e.schema_data) {
    fuzz::Finding("the schemas read back wrong");
  }
  if (m.channel_topics != e.channel_topics || m.channel_metadata != e.channel_metadata) {
    fuzz::Finding("the channels read back wrong");
  }
  if (m.metadata != e.metadata) fuzz::Finding("the metadata records read back wrong");
  if (m.messages.size() != e.messages.size()) {
    fuzz::Finding("wrote " + std::to_string(e.messages.size()) + " messages, read " +
                  std::to_string(m.messages.size()));
  }
  for (std::size_t i = 0; i < e.messages.size(); ++i) {
    const test::McapMessage &a = m.messages[i], &b = e.messages[i];
    if (a.channel != b.channel || a.sequence != b.sequence || a.log_time != b.log_time ||
        a.publish_time != b.publish_time || a.data != b.data) {
      fuzz::Finding("message " + std::to_string(i) + " reads back different");
    }
  }
  // the summary repeats every schema and channel (the data section has them inside chunks)
  std::size_t schemas = 0, channels = 0;
  for (const test::McapRecord& r : m.top) {
    schemas += r.opcode == 0x03;
    channels += r.opcode == 0x04;
  }
  if (schemas != e.schemas || channels != e.channels) {
    fuzz::Finding("the summary does not list every schema and channel once");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  teleop::app::McapWriterOptions options;
  options.compression =
      in.PickValueInArray({teleop::app::McapCompression::kNone, teleop::app::McapCompression::kZstd,
                           teleop::app::McapCompression::kLz4});
  options.chunk_bytes = in.ConsumeIntegralInRange<std::size_t>(1024, 16384);
  options.library = in.ConsumeRandomLengthString(32);
  const bool background = in.ConsumeBool();
  const std::string path = (fuzz::ScratchDir() / "fuzz.mcap").string();
  Expected e;
  try {
    teleop::app::McapWriter writer(path, options);
    if (background) writer.WriteInBackground();
    for (int calls = 0; calls < 1000 && in.remaining_bytes() > 0; ++calls) {
      switch (in.ConsumeIntegralInRange(0, 9)) {
        case 0: {
          const std::string name = in.ConsumeRandomLengthString(32);
          const std::string schema = in.ConsumeRandomLengthString(256);
          const std::uint16_t id = writer.AddSchema(name, "ros2msg", schema);
          if (id != ++e.schemas) fuzz::Finding("schema ids are not 1, 2, ...");
          e.schema_names[id] = name;
          e.schema_data[id] = schema;
          break;
        }
        case 1:
          AddChannel(&writer, &in, &e);
          break;
        case 2: {
          const std::string name = in.ConsumeRandomLengthString(32);
          const McapMetadata map = ConsumeMap(&in);
          writer.AddMetadata(name, map);
          e.metadata[name] = AsRead(map);
          break;
        }
        default: {  // a message (most calls): whole, or appended in pieces
          const std::uint16_t channel = e.channels == 0
                                            ? AddChannel(&writer, &in, &e)
                                            : in.ConsumeIntegralInRange<std::uint16_t>(
                                                  0, static_cast<std::uint16_t>(e.channels - 1));
          test::McapMessage m;
          m.channel = channel;
          m.sequence = e.sequences[channel]++;
          m.log_time = in.ConsumeIntegral<std::uint64_t>();
          m.publish_time = in.ConsumeBool() ? m.log_time : in.ConsumeIntegral<std::uint64_t>();
          if (in.ConsumeBool()) {
            const std::string bytes = in.ConsumeRandomLengthString(4096);
            m.data.assign(bytes.begin(), bytes.end());
            writer.WriteMessage(channel, m.log_time, m.publish_time, m.data.data(), m.data.size());
          } else {
            std::vector<std::uint8_t>* out =
                writer.BeginMessage(channel, m.log_time, m.publish_time);
            for (int pieces = in.ConsumeIntegralInRange(0, 4); pieces > 0; --pieces) {
              const std::string bytes = in.ConsumeRandomLengthString(512);
              out->insert(out->end(), bytes.begin(), bytes.end());
              m.data.insert(m.data.end(), bytes.begin(), bytes.end());
            }
            writer.EndMessage();
          }
          e.messages.push_back(std::move(m));
          break;
        }
      }
    }
    if (writer.message_count() != e.messages.size()) fuzz::Finding("message_count() is wrong");
    writer.Commit();
  } catch (const std::exception& error) {
    fuzz::Finding("the writer failed", error.what());
  }
  try {
    Compare(test::ReadMcapFile(path), e, options.library);
  } catch (const std::runtime_error& error) {
    fuzz::Finding("the file does not read back", error.what());
  }
  return 0;
}
