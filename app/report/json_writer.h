#pragma once
/// A small streaming JSON writer for summaries and telemetry: objects, arrays, strings (escaped),
/// numbers (shortest round-trip; non-finite numbers become null, which JSON requires) and
/// booleans. Keys keep the order they are written in, so the output is deterministic.
///
///   JsonWriter json;
///   json.BeginObject().Key("scenario").String("box_press").Key("ticks").Number(8000).EndObject();
///   json.str()  // {"scenario":"box_press","ticks":8000}

#include <string>
#include <vector>

namespace teleop::app {

class JsonWriter {
 public:
  /// `indent` > 0 pretty-prints with that many spaces per level.
  explicit JsonWriter(int indent = 0) : indent_(indent) {}

  JsonWriter& BeginObject();
  JsonWriter& EndObject();
  JsonWriter& BeginArray();
  JsonWriter& EndArray();
  JsonWriter& Key(const std::string& key);
  JsonWriter& String(const std::string& value);
  JsonWriter& Number(double value);
  JsonWriter& Bool(bool value);
  JsonWriter& Null();

  const std::string& str() const { return out_; }
  void Clear();

 private:
  void BeforeValue();
  void NewLine();
  void AppendEscaped(const std::string& text);

  int indent_;
  std::string out_;
  // per open container: has it got an element yet
  std::vector<bool> has_element_;
  bool after_key_{false};
};

}  // namespace teleop::app
