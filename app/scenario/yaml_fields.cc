#include "app/scenario/yaml_fields.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "app/report/csv_log_writer.h"

namespace teleop::app {
namespace {

std::string FormatNumber(double x) {
  std::string s;
  AppendNumber(x, &s);
  return s;
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
  return out;
}

// Strict number parsing: the whole scalar must be a finite decimal number.
bool ParseFinite(const std::string& text, double* out) {
  if (text.empty()) return false;
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(x)) return false;
  *out = x;
  return true;
}

}  // namespace

bool Range::Contains(double x) const {
  const bool above = lo_open ? x > lo : x >= lo;
  const bool below = hi_open ? x < hi : x <= hi;
  return above && below;
}

std::string Range::Describe() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return "a finite number";
  if (has_lo && !has_hi)
    return std::string("a number ") + (lo_open ? "> " : ">= ") + FormatNumber(lo);
  if (!has_lo) return std::string("a number ") + (hi_open ? "< " : "<= ") + FormatNumber(hi);
  return std::string("a number in ") + (lo_open ? "(" : "[") + FormatNumber(lo) + ", " +
         FormatNumber(hi) + (hi_open ? ")" : "]");
}

YamlReader::YamlReader(const YAML::Node& node, std::string file, std::string prefix,
                       std::vector<Override> overridden, KeyOrigins* origins)
    : node_(node),
      file_(std::move(file)),
      prefix_(std::move(prefix)),
      overridden_(std::move(overridden)),
      origins_(origins) {
  if (node_ && !node_.IsNull() && !node_.IsMap()) {
    throw ScenarioError(OriginOf(node_, prefix_).prefix + (prefix_.empty() ? "the file" : prefix_) +
                        ": expected a map of keys");
  }
}

KeyOrigin YamlReader::OriginOf(const YAML::Node& node, const std::string& dotted) const {
  // a value set from outside the file has no position in it; the last override of a key wins
  for (auto o = overridden_.rbegin(); o != overridden_.rend(); ++o) {
    if (dotted == o->key || dotted.rfind(o->key + ".", 0) == 0) return {o->prefix, true};
  }
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) {
    // no position: a section an override made on the way to its key (--set a.b.c=1 makes a.b)
    for (auto o = overridden_.rbegin(); o != overridden_.rend(); ++o) {
      if (o->key.rfind(dotted + ".", 0) == 0) return {o->prefix, true};
    }
    return {file_ + ": ", false};
  }
  return {
      file_ + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) + ": ",
      false};
}

KeyOrigin YamlReader::Origin(const char* key) const {
  const YAML::Node& map = node_;
  return OriginOf(Has(key) ? map[key] : node_, Dotted(key));
}

std::string YamlReader::Dotted(const char* key) const {
  return prefix_.empty() ? key : prefix_ + "." + key;
}

void YamlReader::Fail(const char* key, const std::string& message) const {
  throw ScenarioError(Origin(key).prefix + Dotted(key) + ": " + message);
}

YAML::Node YamlReader::Find(const char* key) {
  used_.emplace_back(key);
  if (!Has(key)) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node& map = node_;  // const lookup never inserts
  const YAML::Node found = map[key];
  if (origins_ != nullptr) (*origins_)[Dotted(key)] = OriginOf(found, Dotted(key));
  return found;
}

bool YamlReader::Has(const char* key) const {
  const YAML::Node& map = node_;
  return map && map.IsMap() && map[key];
}

double YamlReader::ParseNumber(const char* key, const YAML::Node& node, Range range) const {
  double x = 0.0;
  if (!node.IsScalar() || !ParseFinite(node.Scalar(), &x)) {
    throw ScenarioError(OriginOf(node, Dotted(key)).prefix + Dotted(key) + ": expected " +
                        range.Describe() + ", got '" +
                        (node.IsScalar() ? node.Scalar() : "a list or map") + "'");
  }
  if (!range.Contains(x)) {
    throw ScenarioError(OriginOf(node, Dotted(key)).prefix + Dotted(key) + ": expected " +
                        range.Describe() + ", got " + node.Scalar());
  }
  return x;
}

void YamlReader::Number(const char* key, double* value, Range range) {
  if (const YAML::Node n = Find(key)) *value = ParseNumber(key, n, range);
}

namespace {

// YAML 1.2's spellings of positive infinity (the core schema's float tag)
bool IsYamlInfinity(const YAML::Node& node) {
  if (!node.IsScalar()) return false;
  const std::string& text = node.Scalar();
  const std::string unsigned_text = !text.empty() && text[0] == '+' ? text.substr(1) : text;
  return unsigned_text == ".inf" || unsigned_text == ".Inf" || unsigned_text == ".INF";
}

}  // namespace

void YamlReader::NumberOrInfinity(const char* key, double* value, Range range) {
  const YAML::Node n = Find(key);
  if (!n) return;
  if (IsYamlInfinity(n)) {
    *value = std::numeric_limits<double>::infinity();
    return;
  }
  if (n.IsScalar() && ParseFinite(n.Scalar(), value) && range.Contains(*value)) return;
  throw ScenarioError(OriginOf(n, Dotted(key)).prefix + Dotted(key) + ": expected " +
                      range.Describe() + " or .inf, got '" +
                      (n.IsScalar() ? n.Scalar() : "a list or map") + "'");
}

void YamlReader::Integer(const char* key, int* value, int lo, int hi) {
  const YAML::Node n = Find(key);
  if (!n) return;
  const std::string expected =
      "expected a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  double x = 0.0;
  if (!n.IsScalar() || !ParseFinite(n.Scalar(), &x)) {
    Fail(key, expected + ", got '" + (n.IsScalar() ? n.Scalar() : "a list or map") + "'");
  }
  if (x != std::floor(x)) Fail(key, expected);
  if (x < lo || x > hi) Fail(key, expected + ", got " + n.Scalar());
  *value = static_cast<int>(x);
}

void YamlReader::Unsigned(const char* key, unsigned* value) {
  const YAML::Node n = Find(key);
  if (!n) return;
  const double x = ParseNumber(key, n, Range::Closed(0, 4294967295.0));
  if (x != std::floor(x)) Fail(key, "expected a whole number >= 0");
  *value = static_cast<unsigned>(x);
}

void YamlReader::Bool(const char* key, bool* value) {
  const YAML::Node n = Find(key);
  if (!n) return;
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  if (s == "true") {
    *value = true;
  } else if (s == "false") {
    *value = false;
  } else {
    Fail(key, "expected true or false, got '" + s + "'");
  }
}

void YamlReader::String(const char* key, std::string* value) {
  const YAML::Node n = Find(key);
  if (!n) return;
  if (!n.IsScalar()) Fail(key, "expected a string");
  *value = n.Scalar();
}

void YamlReader::File(const char* key, std::string* value) {
  std::string path;
  String(key, &path);
  if (path.empty()) return;
  std::filesystem::path resolved(path);
  if (resolved.is_relative()) resolved = std::filesystem::path(file_).parent_path() / resolved;
  // absolute: the resolved scenario (and every message) must not depend on the working directory
  resolved = std::filesystem::absolute(resolved).lexically_normal();
  std::error_code ec;  // a name too long for the file system is a bad path, not a throw
  if (!std::filesystem::is_regular_file(resolved, ec)) {
    // "no such file" sets ec too; anything else (ENAMETOOLONG, EACCES) is said as it is
    const bool missing = !ec || ec == std::errc::no_such_file_or_directory;
    Fail(key, !missing ? "expected an existing file, '" + resolved.string() +
                             "' cannot be checked (" + ec.message() + ")"
                       : "expected an existing file, no such file '" + resolved.string() + "'");
  }
  *value = resolved.string();
}

void YamlReader::Choice(const char* key, std::string* value,
                        const std::vector<std::string>& choices) {
  const YAML::Node n = Find(key);
  if (!n) return;
  const std::string s = n.IsScalar() ? n.Scalar() : "";
  if (std::find(choices.begin(), choices.end(), s) == choices.end()) {
    Fail(key, "expected one of " + Join(choices) + ", got '" + s + "'");
  }
  *value = s;
}

void YamlReader::ReadVector(const char* key, double* out, int n, Range range) {
  const YAML::Node node = Find(key);
  if (!node) return;
  if (!node.IsSequence() || static_cast<int>(node.size()) != n) {
    Fail(key, "expected a list of " + std::to_string(n) + " numbers");
  }
  for (int i = 0; i < n; ++i) out[i] = ParseNumber(key, node[i], range);
}

void YamlReader::Vector3(const char* key, Eigen::Vector3d* value, Range range) {
  Eigen::Vector3d v = *value;
  ReadVector(key, v.data(), 3, range);
  *value = v;
}

void YamlReader::Vector6(const char* key, Eigen::Matrix<double, 6, 1>* value, Range range) {
  Eigen::Matrix<double, 6, 1> v = *value;
  ReadVector(key, v.data(), 6, range);
  *value = v;
}

void YamlReader::Matrix3(const char* key, Eigen::Matrix3d* value) {
  const YAML::Node node = Find(key);
  if (!node) return;
  if (!node.IsSequence() || node.size() != 3) Fail(key, "expected three rows of three numbers");
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    const YAML::Node row = node[r];
    if (!row.IsSequence() || row.size() != 3) Fail(key, "expected three rows of three numbers");
    for (int c = 0; c < 3; ++c) m(r, c) = ParseNumber(key, row[c], Range::Any());
  }
  *value = m;
}

void YamlReader::Section(const char* key, const std::function<void(YamlReader&)>& visit) {
  const YAML::Node n = Find(key);
  if (!n) return;
  YamlReader child(n, file_, Dotted(key), overridden_, origins_);
  visit(child);
  child.RejectUnknownKeys();
}

void YamlReader::RejectUnknownKeys() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& item : node_) {
    const std::string key = item.first.as<std::string>();
    if (std::find(used_.begin(), used_.end(), key) == used_.end()) {
      throw ScenarioError(OriginOf(item.first, Dotted(key.c_str())).prefix + Dotted(key.c_str()) +
                          ": unknown key (expected one of: " + Join(used_) + ")");
    }
  }
}

void YamlWriter::Numbers(const char* key, const double* values, int n) {
  *out_ << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int i = 0; i < n; ++i) *out_ << FormatNumber(values[i]);
  *out_ << YAML::EndSeq;
}

void YamlWriter::NumberOrInfinity(const char* key, double* value, Range range) {
  if (std::isinf(*value) && *value > 0) {
    *out_ << YAML::Key << key << YAML::Value << ".inf";
  } else {
    Number(key, value, range);
  }
}

void YamlWriter::Number(const char* key, double* value, Range) {
  *out_ << YAML::Key << key << YAML::Value << FormatNumber(*value);
}
void YamlWriter::Integer(const char* key, int* value, int, int) {
  *out_ << YAML::Key << key << YAML::Value << *value;
}
void YamlWriter::Unsigned(const char* key, unsigned* value) {
  *out_ << YAML::Key << key << YAML::Value << *value;
}
void YamlWriter::Bool(const char* key, bool* value) {
  *out_ << YAML::Key << key << YAML::Value << (*value ? "true" : "false");
}
void YamlWriter::String(const char* key, std::string* value) {
  *out_ << YAML::Key << key << YAML::Value << YAML::DoubleQuoted << *value;
}
void YamlWriter::Choice(const char* key, std::string* value, const std::vector<std::string>&) {
  *out_ << YAML::Key << key << YAML::Value << *value;
}
void YamlWriter::Vector3(const char* key, Eigen::Vector3d* value, Range) {
  Numbers(key, value->data(), 3);
}
void YamlWriter::Vector6(const char* key, Eigen::Matrix<double, 6, 1>* value, Range) {
  Numbers(key, value->data(), 6);
}
void YamlWriter::Matrix3(const char* key, Eigen::Matrix3d* value) {
  *out_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
  for (int r = 0; r < 3; ++r) {
    *out_ << YAML::Flow << YAML::BeginSeq;
    for (int c = 0; c < 3; ++c) *out_ << FormatNumber((*value)(r, c));
    *out_ << YAML::EndSeq;
  }
  *out_ << YAML::EndSeq;
}
void YamlWriter::Section(const char* key, const std::function<void(YamlWriter&)>& visit) {
  *out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
  visit(*this);
  *out_ << YAML::EndMap;
}

namespace {

// The first control character (a byte below 0x20, or 0x7F) of `s`, or npos. A key may not hold
// one: the readers name keys as C strings (a NUL would cut the name) and messages print them.
std::size_t ControlCharacter(const std::string& s) {
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7F) return i;
  }
  return std::string::npos;
}

// `s` with every control character written as \xNN, for a message
std::string Printable(const std::string& s) {
  std::string out;
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7F) {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02X", u);
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

std::string ControlCharacterMessage(const std::string& key) {
  char hex[8];
  std::snprintf(hex, sizeof(hex), "0x%02X", static_cast<unsigned char>(key[ControlCharacter(key)]));
  return "the key '" + Printable(key) + "' holds the control character " + hex +
         "; expected a plain key";
}

// Rejects `text` if its flow collections nest deeper than kMaxYamlNesting, at the bracket that
// goes too deep: yaml-cpp 0.7 parses them recursively and overflows the stack a few ten thousand
// levels down, long after the parse has become slow. Every '[' and '{' not yet closed counts,
// brackets in strings and comments too (no file of ours comes near the limit either way).
// Returns "line:column" of that bracket, or "" if the nesting is within the limit.
std::string TooDeep(const std::string& text) {
  int depth = 0, line = 1, column = 0;
  for (const char c : text) {
    ++column;
    if (c == '\n') {
      ++line;
      column = 0;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxYamlNesting) return std::to_string(line) + ":" + std::to_string(column);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return "";
}

std::string TooDeepMessage() {
  return "lists and maps nested more than " + std::to_string(kMaxYamlNesting) +
         " deep (counting every unclosed '[' and '{'); expected at most " +
         std::to_string(kMaxYamlNesting) + " levels";
}

std::string Child(const std::string& dotted, const std::string& key) {
  return dotted.empty() ? key : dotted + "." + key;
}

// Every map in the tree has each key once, and every key is a plain scalar (yaml-cpp keeps a
// repeated key, and a lookup silently finds the first).
// `nodes` counts down the values visited: an alias (*a) visits its anchor's value again, so ten
// lines of ten aliases each make 10^10 values out of 400 bytes (the "billion laughs"), which every
// walk of the tree (this one, the readers', the emitter's) would take hours over.
void RejectDuplicateKeys(const YAML::Node& node, const std::string& file, const std::string& dotted,
                         std::size_t* nodes) {
  const auto at = [&file](const YAML::Mark& mark) {
    return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) +
           ": ";
  };
  if (*nodes == 0) {
    throw ScenarioError(at(node.Mark()) + (dotted.empty() ? "the file" : Printable(dotted)) +
                        ": the document holds more than " + std::to_string(kMaxYamlValues) +
                        " values once its aliases (*name) are expanded; expected fewer");
  }
  --*nodes;
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      RejectDuplicateKeys(node[i], file, dotted + "[" + std::to_string(i) + "]", nodes);
    }
    return;
  }
  if (!node.IsMap()) return;
  std::vector<std::pair<std::string, YAML::Mark>> seen;
  for (const auto& item : node) {
    if (!item.first.IsScalar()) {
      throw ScenarioError(at(item.first.Mark()) + (dotted.empty() ? "the file" : dotted) +
                          ": expected a plain key, found a list or map as a key");
    }
    const std::string key = item.first.Scalar();
    const YAML::Mark mark = item.first.Mark();
    if (ControlCharacter(key) != std::string::npos) {
      throw ScenarioError(at(mark) + (dotted.empty() ? "the file" : Printable(dotted)) + ": " +
                          ControlCharacterMessage(key));
    }
    for (const auto& [other, first] : seen) {
      if (other != key) continue;
      const std::string both =
          first.line != mark.line
              ? "lines " + std::to_string(first.line + 1) + " and " + std::to_string(mark.line + 1)
              : "line " + std::to_string(mark.line + 1) + ", columns " +
                    std::to_string(first.column + 1) + " and " + std::to_string(mark.column + 1);
      throw ScenarioError(at(mark) + Child(dotted, key) + ": set twice (" + both +
                          "); expected each key once");
    }
    seen.emplace_back(key, mark);
    RejectDuplicateKeys(item.second, file, Child(dotted, key), nodes);
  }
}

}  // namespace

YAML::Node ParseYaml(const std::string& text, const std::string& file) {
  if (const std::string where = TooDeep(text); !where.empty()) {
    throw ScenarioError(file + ":" + where + ": " + TooDeepMessage());
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(file + ":" + std::to_string(e.mark.line + 1) + ":" +
                        std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  }
  std::size_t nodes = kMaxYamlValues;
  RejectDuplicateKeys(root, file, "", &nodes);
  return root;
}

Override ApplyOverride(const std::string& assignment, YAML::Node* root, const std::string& prefix) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ScenarioError(prefix + Printable(assignment) +
                        ": expected key=value (e.g. haptics.deadband_m=0.003)");
  }
  const std::string path = assignment.substr(0, eq);
  if (ControlCharacter(path) != std::string::npos) {
    throw ScenarioError(prefix + Printable(assignment) + ": " + ControlCharacterMessage(path));
  }
  if (const std::string where = TooDeep(assignment.substr(eq + 1)); !where.empty()) {
    throw ScenarioError(prefix + Printable(assignment) + ": the value has " + TooDeepMessage());
  }
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(prefix + Printable(assignment) + ": the value is not valid YAML: " + e.msg);
  }
  try {
    std::size_t nodes = kMaxYamlValues;
    RejectDuplicateKeys(value, "", path, &nodes);
  } catch (const ScenarioError& e) {
    if (std::string(e.what()).find("aliases") != std::string::npos) {
      throw ScenarioError(prefix + Printable(assignment) + ": the value holds more than " +
                          std::to_string(kMaxYamlValues) +
                          " values once its aliases (*name) are expanded; expected fewer");
    }
    if (std::string(e.what()).find("control character") != std::string::npos) {
      throw ScenarioError(prefix + Printable(assignment) +
                          ": the value has a key with a control character; expected plain keys");
    }
    throw ScenarioError(prefix + Printable(assignment) +
                        ": the value repeats a key or has a list or map as a key; expected each "
                        "key once");
  }
  // walk the dotted path, creating maps where needed
  std::vector<std::string> keys;
  for (std::size_t start = 0; start <= path.size();) {
    const std::size_t dot = std::min(path.find('.', start), path.size());
    keys.push_back(path.substr(start, dot - start));
    if (keys.back().empty())
      throw ScenarioError(prefix + Printable(assignment) + ": empty key in the path");
    start = dot + 1;
  }
  if (!root->IsMap()) {
    if (root->IsDefined() && !root->IsNull()) {
      throw ScenarioError(prefix + Printable(assignment) + ": the scenario is not a map of keys");
    }
    *root = YAML::Node(YAML::NodeType::Map);
  }
  std::vector<YAML::Node> chain{*root};
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    YAML::Node next = chain.back()[keys[i]];
    if (next && !next.IsMap()) {
      throw ScenarioError(prefix + Printable(assignment) + ": '" + keys[i] + "' is not a section");
    }
    if (!next) next = YAML::Node(YAML::NodeType::Map);
    chain.back()[keys[i]] = next;
    chain.push_back(next);
  }
  chain.back()[keys.back()] = value;
  return {path, prefix};
}

}  // namespace teleop::app
