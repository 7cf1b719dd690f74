// The YAML field machinery: values, defaults, positions in error messages, overrides, round trip.
#include "app/scenario/yaml_fields.h"

#include <gtest/gtest.h>

namespace teleop::app {
namespace {

struct Inner {
  double gain{1.0};
  Eigen::Vector3d offset{0, 0, 0};
};
struct Outer {
  std::string name{"x"};
  int count{3};
  bool on{false};
  std::string mode{"a"};
  Inner inner;
};

template <class V>
void VisitFields(V& v, Inner* p) {
  v.Number("gain", &p->gain, Range::Positive());
  v.Vector3("offset", &p->offset);
}
template <class V>
void VisitFields(V& v, Outer* p) {
  v.String("name", &p->name);
  v.Integer("count", &p->count, 0, 10);
  v.Bool("on", &p->on);
  v.Choice("mode", &p->mode, {"a", "b"});
  v.Section("inner", [&](V& s) { VisitFields(s, &p->inner); });
}

Outer Read(const std::string& text, const std::vector<std::string>& overrides = {}) {
  YAML::Node root = ParseYaml(text, "t.yaml");
  std::vector<Override> set;
  for (const auto& o : overrides) set.push_back(ApplyOverride(o, &root));
  Outer out;
  YamlReader reader(root, "t.yaml", "", set);
  VisitFields(reader, &out);
  reader.RejectUnknownKeys();
  return out;
}

std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    Read(text, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(YamlFieldsTest, ReadsValuesAndKeepsDefaults) {
  const Outer o = Read("name: box\non: true\ninner: {offset: [0.1, 0, -2]}\n");
  EXPECT_EQ(o.name, "box");
  EXPECT_EQ(o.count, 3);
  EXPECT_TRUE(o.on);
  EXPECT_EQ(o.inner.gain, 1.0);
  EXPECT_EQ(o.inner.offset, Eigen::Vector3d(0.1, 0, -2));
}

TEST(YamlFieldsTest, ErrorsNameFileLineColumnKeyAndExpectation) {
  EXPECT_EQ(ErrorOf("name: a\ninner:\n  gain: -1\n"),
            "t.yaml:3:9: inner.gain: expected a number > 0, got -1");
  EXPECT_EQ(ErrorOf("count: 2.5\n"), "t.yaml:1:8: count: expected a whole number in [0, 10]");
  EXPECT_EQ(ErrorOf("count: 11\n"),
            "t.yaml:1:8: count: expected a whole number in [0, 10], got 11");
  EXPECT_EQ(ErrorOf("count: many\n"),
            "t.yaml:1:8: count: expected a whole number in [0, 10], got 'many'");
  EXPECT_EQ(ErrorOf("on: yes\n"), "t.yaml:1:5: on: expected true or false, got 'yes'");
  EXPECT_EQ(ErrorOf("mode: c\n"), "t.yaml:1:7: mode: expected one of a, b, got 'c'");
  EXPECT_EQ(ErrorOf("inner: {gain: abc}\n"),
            "t.yaml:1:15: inner.gain: expected a number > 0, got 'abc'");
  EXPECT_EQ(ErrorOf("inner: {offset: [1, 2]}\n"),
            "t.yaml:1:17: inner.offset: expected a list of 3 numbers");
  EXPECT_EQ(ErrorOf("inner: {gain: .nan}\n"),
            "t.yaml:1:15: inner.gain: expected a number > 0, got '.nan'");
}

TEST(YamlFieldsTest, UnknownKeysAreRejectedWithTheKnownOnes) {
  EXPECT_EQ(ErrorOf("nme: a\n"),
            "t.yaml:1:1: nme: unknown key (expected one of: name, count, on, mode, inner)");
  EXPECT_EQ(ErrorOf("inner: {gainn: 2}\n"),
            "t.yaml:1:9: inner.gainn: unknown key (expected one of: gain, offset)");
}

TEST(YamlFieldsTest, OverridesReplaceOrAddValues) {
  const Outer o = Read("inner: {gain: 2}\n", {"inner.gain=5", "inner.offset=[1, 2, 3]", "count=7"});
  EXPECT_EQ(o.inner.gain, 5.0);
  EXPECT_EQ(o.inner.offset, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(o.count, 7);
  EXPECT_EQ(ErrorOf("", {"inner.gain=0"}), "--set inner.gain: expected a number > 0, got 0");
  EXPECT_THROW(Read("", {"novalue"}), ScenarioError);
  EXPECT_THROW(Read("name: a\n", {"name.sub=1"}), ScenarioError);  // name is not a section
  EXPECT_EQ(ErrorOf("", {"inner.bogus=1"}),
            "--set inner.bogus: unknown key (expected one of: gain, offset)");
  EXPECT_EQ(ErrorOf("", {"novalue"}),
            "--set novalue: expected key=value (e.g. haptics.deadband_m=0.003)");
  EXPECT_EQ(ErrorOf("", {"inner={gain: 1, gain: 2}"}),
            "--set inner={gain: 1, gain: 2}: the value repeats a key or has a list or map as a "
            "key; expected each key once");
}

// found by tests/fuzz (scenario_loader): a key with a NUL byte, which the readers' C-string key
// names cut short, was reported as an unknown key with a part of its name and no position
TEST(YamlFieldsTest, KeysWithControlCharactersAreRejectedWhereTheyStand) {
  EXPECT_EQ(ErrorOf("name: a\n\"co\\0unt\": 2\n"),
            "t.yaml:2:1: the file: the key 'co\\x00unt' holds the control character 0x00; "
            "expected a plain key");
  EXPECT_EQ(ErrorOf("inner:\n  \"ga\\x01in\": 2\n"),
            "t.yaml:2:3: inner: the key 'ga\\x01in' holds the control character 0x01; expected "
            "a plain key");
  EXPECT_EQ(ErrorOf("", {std::string("inner.ga\0in=2", 13)}),
            "--set inner.ga\\x00in=2: the key 'inner.ga\\x00in' holds the control character "
            "0x00; expected a plain key");
  EXPECT_EQ(ErrorOf("", {"inner={\"a\\tb\": 1}"}),
            "--set inner={\"a\\tb\": 1}: the value has a key with a control character; expected "
            "plain keys");
  // the assignment is printed whole, its control characters escaped (a NUL would end what())
  EXPECT_EQ(ErrorOf("", {std::string("no\0value", 8)}),
            "--set no\\x00value: expected key=value (e.g. haptics.deadband_m=0.003)");
}

// found by tests/fuzz (scenario_loader): a section an override creates on its way to its key had
// no position in the file, and its errors began "t.yaml: " as if the file had set it
TEST(YamlFieldsTest, ASectionMadeByAnOverrideIsNamedAsTheOverride) {
  EXPECT_EQ(ErrorOf("", {"inner.bogus.deep=1"}),
            "--set inner.bogus: unknown key (expected one of: gain, offset)");
  EXPECT_EQ(ErrorOf("name: a\n", {"bogus.deep=1"}),
            "--set bogus: unknown key (expected one of: name, count, on, mode, inner)");
  EXPECT_EQ(ErrorOf("inner: {gain: 2}\n", {"inner.bogus.deep=1"}),
            "--set inner.bogus: unknown key (expected one of: gain, offset)");
}

// yaml-cpp 0.7 parses flow collections recursively: deep nesting is refused before it sees it
TEST(YamlFieldsTest, NestingDeeperThanTheLimitIsRejectedAtItsBracket) {
  const std::string deep(kMaxYamlNesting, '[');
  EXPECT_EQ(ErrorOf("name: a\ninner: {offset: " + deep + "]\n"),
            "t.yaml:2:" + std::to_string(16 + kMaxYamlNesting) +
                ": lists and maps nested more than 100 deep (counting every unclosed '[' and "
                "'{'); expected at most 100 levels");
  EXPECT_EQ(ErrorOf("", {"inner.offset=" + deep + "["}),
            "--set inner.offset=" + deep +
                "[: the value has lists and maps nested more than 100 "
                "deep (counting every unclosed '[' and '{'); expected at most 100 levels");
  // at the limit, and closed brackets on the way, are fine: the reader's own error comes through
  std::string closed = "[";
  for (int i = 0; i < 3 * kMaxYamlNesting; ++i) closed += "[], ";
  closed += "[]]";
  EXPECT_EQ(ErrorOf("count: " + closed + "\nname: " + std::string(kMaxYamlNesting, '[') +
                    std::string(kMaxYamlNesting, ']') + "\n"),
            "t.yaml:2:7: name: expected a string");
}

// found with tests/fuzz/scenario_loader_fuzz (a hand-made input: the fuzz target timed out after
// 1 s): 400 bytes of aliases of aliases (the "billion laughs") stand for 10^7 values
TEST(YamlFieldsTest, AliasesExpandingPastTheLimitAreRejected) {
  std::string text = "a0: &a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n";
  for (int i = 1; i < 7; ++i) {
    text += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", *a" : "*a") + std::to_string(i - 1);
    text += "]\n";
  }
  const std::string error = ErrorOf(text);
  EXPECT_EQ(error.rfind("t.yaml:", 0), 0u) << error;
  EXPECT_NE(error.find(": the document holds more than 20000 values once its aliases (*name) "
                       "are expanded; expected fewer"),
            std::string::npos)
      << error;
  // a few aliases are fine
  EXPECT_EQ(Read("inner: &i {gain: 4}\n").inner.gain, 4.0);
  EXPECT_EQ(ErrorOf("", {"inner={a: &x [1, 2], b: [*x, *x]}"}),
            "--set inner.a: unknown key (expected one of: gain, offset)");
}

TEST(YamlFieldsTest, OverridesCarryTheirSourceIntoMessages) {
  YAML::Node root = ParseYaml("inner: {gain: 2}\n", "t.yaml");
  const Override o = ApplyOverride("inner.gain=-1", &root, "t.yaml:9:5: variant 'v': ");
  EXPECT_EQ(o.key, "inner.gain");
  Outer out;
  KeyOrigins origins;
  YamlReader reader(root, "t.yaml", "", {o}, &origins);
  try {
    VisitFields(reader, &out);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_STREQ(e.what(), "t.yaml:9:5: variant 'v': inner.gain: expected a number > 0, got -1");
  }
  EXPECT_THROW(ApplyOverride("novalue", &root, "t.yaml:9:5: variant 'v': "), ScenarioError);
}

TEST(YamlFieldsTest, ReaderRecordsWhereEachKeyWasSet) {
  YAML::Node root = ParseYaml("name: box\ninner:\n  gain: 2\n", "t.yaml");
  const Override o = ApplyOverride("count=4", &root);
  Outer out;
  KeyOrigins origins;
  YamlReader reader(root, "t.yaml", "", {o}, &origins);
  VisitFields(reader, &out);
  EXPECT_EQ(origins["name"].prefix, "t.yaml:1:7: ");
  EXPECT_FALSE(origins["name"].overridden);
  EXPECT_EQ(origins["inner.gain"].prefix, "t.yaml:3:9: ");
  EXPECT_EQ(origins["count"].prefix, "--set ");
  EXPECT_TRUE(origins["count"].overridden);
  EXPECT_EQ(origins.count("on"), 0u);  // left at its default
}

TEST(YamlFieldsTest, AKeyTwiceInOneMapNamesBothLines) {
  EXPECT_EQ(ErrorOf("name: a\ncount: 1\nname: b\n"),
            "t.yaml:3:1: name: set twice (lines 1 and 3); expected each key once");
  EXPECT_EQ(ErrorOf("inner:\n  gain: 1\n  offset: [0, 0, 0]\n  gain: 2\n"),
            "t.yaml:4:3: inner.gain: set twice (lines 2 and 4); expected each key once");
  EXPECT_EQ(ErrorOf("inner: {gain: 1, gain: 2}\n"),
            "t.yaml:1:18: inner.gain: set twice (line 1, columns 9 and 18); expected each key "
            "once");
  // anywhere in the tree: inside a list of maps too
  EXPECT_EQ(ErrorOf("list:\n  - {a: 1}\n  - {b: 1,\n     b: 2}\n"),
            "t.yaml:4:6: list[1].b: set twice (lines 3 and 4); expected each key once");
  EXPECT_EQ(ErrorOf("? [a, b]\n: 1\n"),
            "t.yaml:1:3: the file: expected a plain key, found a list or map as a key");
}

TEST(YamlFieldsTest, MalformedYamlNamesThePosition) {
  const std::string e = ErrorOf("inner: {gain: 1\nname: [\n");
  EXPECT_EQ(e.rfind("t.yaml:", 0), 0u) << e;
  EXPECT_NE(e.find("not valid YAML"), std::string::npos) << e;
}

TEST(YamlFieldsTest, WriterRoundTrips) {
  Outer o = Read("name: box\ncount: 9\nmode: b\ninner: {gain: 0.1, offset: [1e-3, 0, 2]}\n");
  YAML::Emitter out;
  out << YAML::BeginMap;
  YamlWriter writer(&out);
  VisitFields(writer, &o);
  out << YAML::EndMap;
  const Outer back = Read(out.c_str());
  EXPECT_EQ(back.name, "box");
  EXPECT_EQ(back.count, 9);
  EXPECT_EQ(back.mode, "b");
  EXPECT_EQ(back.inner.gain, 0.1);
  EXPECT_EQ(back.inner.offset, Eigen::Vector3d(1e-3, 0, 2));
}

}  // namespace
}  // namespace teleop::app
