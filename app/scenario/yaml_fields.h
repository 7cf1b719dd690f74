#pragma once
/// Reading and writing config structs as YAML, with every field listed once.
///
/// A config struct describes its fields to a visitor (Drake's Serialize idea):
///
///   template <class V> void VisitFields(V& v, OneEuroParams* p) {
///     v.Number("min_cutoff_hz", &p->min_cutoff_hz, Range::Positive());
///     v.Number("beta", &p->beta, Range::AtLeast(0));
///   }
///
/// YamlReader walks a YAML map with it: each known key is parsed and range-checked where it
/// stands, absent keys keep the struct's default, and a key nobody asked for is an error. Every
/// error names the file, line and column, the dotted key and what was expected; the first one
/// throws ScenarioError. YamlWriter walks the same fields to emit the resolved values.
///
/// A key may appear once per map: ParseYaml rejects a second one anywhere in the file (yaml-cpp
/// keeps both and lookups find the first).

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "app/scenario/key_origin.h"
#include "app/teleop_error.h"

namespace teleop::app {

/// The YAML names of an enum's values (a choice key such as ik.solver): each value once, in the
/// order messages list them.
template <class E>
using EnumNames = std::vector<std::pair<E, const char*>>;

/// The YAML name of `value` in `names` ("" if it has none).
template <class E>
const char* EnumName(E value, const EnumNames<E>& names) {
  for (const auto& [e, name] : names) {
    if (e == value) return name;
  }
  return "";
}

/// Bad scenario input. what() is the complete message ("file:line:col: key: expected ...").
class ScenarioError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

/// An allowed interval for a number; open or closed at either end.
struct Range {
  double lo{-std::numeric_limits<double>::infinity()};
  double hi{std::numeric_limits<double>::infinity()};
  bool lo_open{false};
  bool hi_open{false};

  static Range Any() { return {}; }
  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range AtLeast(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  static Range Closed(double lo, double hi) { return {lo, hi}; }
  bool Contains(double x) const;
  std::string Describe() const;  ///< "a number > 0", "a number in [0, 1]", ...
};

/// A value set outside the file's own text (ApplyOverride): the dotted key it set, and what
/// messages about it (and about any key below it) start with instead of a position in the file.
struct Override {
  std::string key;
  std::string prefix;  ///< "--set " or "f.yaml:9:12: variant 'slow': "
};

class YamlReader {
 public:
  /// `file` names the source in messages; `prefix` is the dotted path of `node` ("" at the top);
  /// `overridden` lists the values set from outside the file (errors there name their source).
  /// With `origins`, every key read records where it came from (nested sections too).
  YamlReader(const YAML::Node& node, std::string file, std::string prefix,
             std::vector<Override> overridden = {}, KeyOrigins* origins = nullptr);

  void Number(const char* key, double* value, Range range = Range::Any());
  /// A number in `range`, or YAML's infinity (.inf, .Inf, .INF, optionally with +): "no end",
  /// read as +infinity (duration_s: .inf runs until stopped).
  void NumberOrInfinity(const char* key, double* value, Range range);
  void Integer(const char* key, int* value, int lo, int hi);
  void Unsigned(const char* key, unsigned* value);
  void Bool(const char* key, bool* value);
  void String(const char* key, std::string* value);
  /// A path to an existing file, relative to the directory of the file being read; stored
  /// absolute and normalised (so a resolved scenario runs from any directory). A missing file
  /// fails at the key's position.
  void File(const char* key, std::string* value);
  /// A string that must be one of `choices`.
  void Choice(const char* key, std::string* value, const std::vector<std::string>& choices);
  /// One of an enum's YAML names, parsed into the enum (the only place a choice is a string).
  template <class E>
  void Enum(const char* key, E* value, const EnumNames<E>& names) {
    std::string name = EnumName(*value, names);
    std::vector<std::string> choices;
    for (const auto& entry : names) choices.emplace_back(entry.second);
    Choice(key, &name, choices);
    for (const auto& [e, n] : names) {
      if (name == n) *value = e;
    }
  }
  void Vector3(const char* key, Eigen::Vector3d* value, Range range = Range::Any());
  void Vector6(const char* key, Eigen::Matrix<double, 6, 1>* value, Range range = Range::Any());
  /// A 3×3 matrix as three rows of three numbers.
  void Matrix3(const char* key, Eigen::Matrix3d* value);
  /// A nested map; `visit` reads its fields. Absent: nothing is read, defaults stay.
  void Section(const char* key, const std::function<void(YamlReader&)>& visit);
  /// Marks `key` as known without reading it (a caller reads it another way).
  void Skip(const char* key) { used_.emplace_back(key); }
  /// True if `key` is present (for fields whose meaning depends on another field).
  bool Has(const char* key) const;

  /// Rejects every key that no visit asked for. Called by Section and by ReadYaml at the end.
  void RejectUnknownKeys() const;

  /// Throws ScenarioError for `key` at its position: "<where>: <dotted key>: <message>".
  [[noreturn]] void Fail(const char* key, const std::string& message) const;
  /// Where `key`'s value came from (its line in the file, or its override).
  KeyOrigin Origin(const char* key) const;

 private:
  YAML::Node Find(const char* key);
  /// What a message about `dotted` at `node` starts with: "file:line:col: ", "--set ", ...
  KeyOrigin OriginOf(const YAML::Node& node, const std::string& dotted) const;
  std::string Dotted(const char* key) const;
  void ReadVector(const char* key, double* out, int n, Range range);
  double ParseNumber(const char* key, const YAML::Node& node, Range range) const;

  YAML::Node node_;
  std::string file_;
  std::string prefix_;
  std::vector<std::string> used_;
  std::vector<Override> overridden_;
  KeyOrigins* origins_;
};

class YamlWriter {
 public:
  explicit YamlWriter(YAML::Emitter* out) : out_(out) {}

  void Number(const char* key, double* value, Range = Range::Any());
  /// Writes +infinity as YAML's .inf, which NumberOrInfinity reads back.
  void NumberOrInfinity(const char* key, double* value, Range);
  void Integer(const char* key, int* value, int, int);
  void Unsigned(const char* key, unsigned* value);
  void Bool(const char* key, bool* value);
  void String(const char* key, std::string* value);
  void File(const char* key, std::string* value) { String(key, value); }
  void Choice(const char* key, std::string* value, const std::vector<std::string>&);
  template <class E>
  void Enum(const char* key, E* value, const EnumNames<E>& names) {
    std::string name = EnumName(*value, names);
    Choice(key, &name, {});
  }
  void Vector3(const char* key, Eigen::Vector3d* value, Range = Range::Any());
  void Vector6(const char* key, Eigen::Matrix<double, 6, 1>* value, Range = Range::Any());
  void Matrix3(const char* key, Eigen::Matrix3d* value);
  void Section(const char* key, const std::function<void(YamlWriter&)>& visit);
  bool Has(const char*) const { return true; }

 private:
  void Numbers(const char* key, const double* values, int n);
  YAML::Emitter* out_;
};

/// The deepest nesting of flow lists and maps ParseYaml and ApplyOverride accept.
constexpr int kMaxYamlNesting = 100;
/// The most values (scalars, lists and maps, aliases counted at every use) a document may hold.
constexpr std::size_t kMaxYamlValues = 20000;

/// Parses `text` (the contents of `file`) into a YAML node. Throws ScenarioError with the parser's
/// position, or at the second of two equal keys in one map (anywhere in the tree): "file:5:3:
/// haptics.deadband_m: set twice (lines 3 and 5); expected each key once". Also rejected, each at
/// its line and column: a key holding a control character, flow lists and maps nested deeper
/// than kMaxYamlNesting (yaml-cpp would recurse until the stack overflows), and a document of
/// more than kMaxYamlValues values once its aliases are expanded (a few lines of aliases of
/// aliases can stand for billions).
YAML::Node ParseYaml(const std::string& text, const std::string& file);

/// Applies one override "dotted.key=value" to `root` (the value is parsed as YAML, so
/// "[0.3, 0, 0.2]" is a list). `prefix` names its source in messages: "--set " for the command
/// line, "f.yaml:9:12: variant 'slow': " for a variant's entry. Throws ScenarioError naming the
/// override if it is malformed or walks through something that is not a map.
/// Returns the dotted key it set, with `prefix`.
Override ApplyOverride(const std::string& assignment, YAML::Node* root,
                       const std::string& prefix = "--set ");

}  // namespace teleop::app
