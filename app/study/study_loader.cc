#include "app/study/study_loader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>

#include "app/run/figure_catalog.h"
#include "app/scenario/scenario_loader.h"
#include "app/scenario/yaml_fields.h"
#include "app/study/slurm_launcher.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

// ---- positions and messages ----

// "file:line:col: " of `node` ("file: " if it has no position)
std::string At(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return file + ": ";
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1) + ": ";
}

[[noreturn]] void Fail(const std::string& file, const YAML::Node& node, const std::string& key,
                       const std::string& message) {
  throw StudyError(At(file, node) + key + ": " + message);
}

// the YAML text of a value as an override takes it: a scalar as written, else flow style
std::string ValueText(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

std::string Trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

// a dotted scenario key as the study names it: non-empty parts, no spaces or '='
bool IsDottedKey(const std::string& key) {
  if (key.empty() || key.front() == '.' || key.back() == '.') return false;
  if (key.find("..") != std::string::npos) return false;
  return key.find_first_of(" \t=,") == std::string::npos;
}

std::string CatalogList() {
  std::string list;
  for (const std::string& f : FigureCatalog()) list += (list.empty() ? "" : ", ") + f;
  return list;
}

bool InCatalog(const std::string& figure) {
  const auto& catalog = FigureCatalog();
  return std::find(catalog.begin(), catalog.end(), figure) != catalog.end();
}

// ---- numbers ----

// the decimals written in a number's text ("0.050" → 3, "1e-3" → 3, "5" → 0)
int Decimals(const std::string& text) {
  const std::size_t e = text.find_first_of("eE");
  const std::string mantissa = text.substr(0, e);
  const std::size_t dot = mantissa.find('.');
  int decimals = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  if (e != std::string::npos) {
    // strtol saturates where atoi overflowed ("1e-2147483648" made 0 - INT_MIN: undefined
    // behaviour); no double has an exponent beyond ±400 anyway
    const long exponent = std::strtol(text.c_str() + e + 1, nullptr, 10);
    decimals -= static_cast<int>(std::clamp(exponent, -1000L, 1000L));
  }
  return std::max(decimals, 0);
}

bool ParseDouble(const std::string& text, double* value) {
  const std::string t = Trim(text);
  char* end = nullptr;
  *value = std::strtod(t.c_str(), &end);
  return !t.empty() && end == t.c_str() + t.size() && std::isfinite(*value);
}

bool IsIntegerText(const std::string& text) {
  return std::regex_match(Trim(text), std::regex("[+-]?[0-9]+"));
}

// ---- values of one key ----

// "a,b,[c, d]" → {"a", "b", "[c, d]"}: commas inside brackets, braces and quotes stay
std::vector<std::string> SplitValues(const std::string& text) {
  std::vector<std::string> parts;
  std::string current;
  int depth = 0;
  char quote = 0;
  for (const char c : text) {
    if (quote != 0) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      parts.push_back(Trim(current));
      current.clear();
      continue;
    }
    current += c;
  }
  parts.push_back(Trim(current));
  return parts;
}

bool IsRange(const std::string& text) { return Trim(text).rfind("range(", 0) == 0; }

// ---- the blocks of a study file ----

void ReadScenarios(const YAML::Node& node, const std::string& file, Study* study) {
  const fs::path dir = fs::absolute(fs::path(file)).parent_path();
  std::vector<YAML::Node> items;
  if (node.IsScalar()) {
    items.push_back(node);
  } else if (node.IsSequence() && node.size() > 0) {
    for (const auto& item : node) items.push_back(item);
  } else {
    Fail(file, node, "scenarios", "expected a scenario file or a non-empty list of them");
  }
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string key = "scenarios[" + std::to_string(i) + "]";
    if (!items[i].IsScalar() || items[i].Scalar().empty()) {
      Fail(file, items[i], key, "expected the path of a scenario file");
    }
    const fs::path path = (dir / items[i].Scalar()).lexically_normal();
    // the error_code overload: a name too long for the file system is a bad path, not a throw
    // (found by tests/fuzz/study_loader_fuzz.cc: std::filesystem_error escaped the loader)
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) {
      const bool missing = !ec || ec == std::errc::no_such_file_or_directory;
      Fail(file, items[i], key,
           "expected a scenario file (relative to the study file), '" + path.string() + "' " +
               (!missing ? "cannot be checked (" + ec.message() + ")" : "does not exist"));
    }
    study->scenarios.push_back(path.string());
    study->scenario_prefixes.push_back(At(file, items[i]));
  }
}

std::vector<StudyValue> ListValues(const YAML::Node& node, const std::string& file,
                                   const std::string& key) {
  std::vector<StudyValue> values;
  if (node.IsScalar() && IsRange(node.Scalar())) {
    for (const std::string& v : RangeValues(node.Scalar(), At(file, node) + key + ": ")) {
      values.push_back({v, At(file, node)});
    }
    return values;
  }
  if (!node.IsSequence()) Fail(file, node, key, "expected a list of values or range(...)");
  if (node.size() == 0) Fail(file, node, key, "expected at least one value, got an empty list");
  for (const auto& item : node) values.push_back({ValueText(item), At(file, item)});
  return values;
}

void ReadGrid(const YAML::Node& node, const std::string& file, Study* study) {
  if (!node.IsMap() || node.size() == 0) {
    Fail(file, node, "grid", "expected a map of key: [values] with at least one key");
  }
  for (const auto& item : node) {
    const std::string key = item.first.Scalar();
    if (!IsDottedKey(key)) Fail(file, item.first, "grid", "expected a dotted scenario key");
    study->grid.push_back({key, ListValues(item.second, file, "grid." + key)});
  }
}

void ReadSet(const YAML::Node& node, const std::string& file, Study* study) {
  if (!node.IsMap() || node.size() == 0) {
    Fail(file, node, "set", "expected a map of key: value with at least one key");
  }
  for (const auto& item : node) {
    const std::string key = item.first.Scalar();
    if (!IsDottedKey(key)) Fail(file, item.first, "set", "expected a dotted scenario key");
    study->set.push_back({key + "=" + ValueText(item.second), At(file, item.second)});
  }
}

void ReadList(const YAML::Node& node, const std::string& file, Study* study) {
  if (!node.IsSequence() || node.size() == 0) {
    Fail(file, node, "list", "expected a non-empty list of maps key: value");
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string name = "list[" + std::to_string(i) + "]";
    const YAML::Node entry = node[i];
    if (!entry.IsMap() || entry.size() == 0) {
      Fail(file, entry, name, "expected a non-empty map key: value");
    }
    ListEntry e;
    for (const auto& item : entry) {
      const std::string key = item.first.Scalar();
      if (!IsDottedKey(key)) Fail(file, item.first, name, "expected a dotted scenario key");
      e.values.push_back({key, {ValueText(item.second), At(file, item.second)}});
    }
    study->list.push_back(e);
  }
}

void ReadInterval(const YAML::Node& node, const std::string& file, const std::string& key,
                  RandomAxis* axis) {
  if (!node.IsSequence() || node.size() != 2 || !node[0].IsScalar() || !node[1].IsScalar() ||
      !ParseDouble(node[0].Scalar(), &axis->lo) || !ParseDouble(node[1].Scalar(), &axis->hi)) {
    Fail(file, node, key, "expected [low, high], two numbers");
  }
  if (!(axis->lo < axis->hi)) Fail(file, node, key, "expected low < high");
  if (axis->kind == RandomKind::kLogUniform && !(axis->lo > 0)) {
    Fail(file, node, key, "expected 0 < low (a log-uniform draw)");
  }
}

void ReadRandom(const YAML::Node& node, const std::string& file, Study* study) {
  if (!node.IsMap()) Fail(file, node, "random", "expected a map with n, seed and keys");
  YamlReader reader(node, file, "random");
  reader.Integer("n", &study->random.n, 1, 1000000);
  unsigned seed = 0;
  reader.Unsigned("seed", &seed);
  study->random.seed = seed;
  if (!reader.Has("n")) Fail(file, node, "random.n", "expected the number of samples");
  for (const auto& item : node) {
    const std::string key = item.first.Scalar();
    if (key == "n" || key == "seed") continue;
    reader.Skip(key.c_str());
    const std::string dotted = "random." + key;
    if (!IsDottedKey(key)) Fail(file, item.first, "random", "expected a dotted scenario key");
    const YAML::Node spec = item.second;
    if (!spec.IsMap() || spec.size() != 1) {
      Fail(file, spec, dotted,
           "expected one of {uniform: [a, b]}, {log_uniform: [a, b]}, "
           "{choice: [...]}");
    }
    RandomAxis axis;
    axis.key = key;
    axis.prefix = At(file, item.first);
    const std::string kind = spec.begin()->first.Scalar();
    const YAML::Node value = spec.begin()->second;
    if (kind == "uniform" || kind == "log_uniform") {
      axis.kind = kind == "uniform" ? RandomKind::kUniform : RandomKind::kLogUniform;
      ReadInterval(value, file, dotted + "." + kind, &axis);
    } else if (kind == "choice") {
      axis.kind = RandomKind::kChoice;
      axis.choices = ListValues(value, file, dotted + ".choice");
    } else {
      Fail(file, spec.begin()->first, dotted,
           "unknown distribution '" + kind + "' (expected uniform, log_uniform or choice)");
    }
    study->random.axes.push_back(axis);
  }
  if (study->random.axes.empty()) Fail(file, node, "random", "expected at least one key to draw");
}

std::vector<unsigned> SeedsOf(const std::string& text, const std::string& prefix,
                              bool allow_count) {
  const std::vector<std::string> parts = SplitValues(text);
  std::vector<unsigned> seeds;
  for (const std::string& p : parts) {
    if (!IsIntegerText(p) || p[0] == '-' || std::strtoull(p.c_str(), nullptr, 10) > 0xFFFFFFFFull) {
      throw StudyError(prefix +
                       "expected a count N or a list of seeds (integers 0 to 4294967295), "
                       "got '" +
                       p + "'");
    }
    seeds.push_back(static_cast<unsigned>(std::strtoull(p.c_str(), nullptr, 10)));
  }
  if (allow_count && parts.size() == 1) {
    const unsigned n = seeds[0];
    if (n < 1 || n > 1000000)
      throw StudyError(prefix + "expected a count of seeds in [1, 1000000]");
    seeds.clear();
    for (unsigned s = 0; s < n; ++s) seeds.push_back(s);
    return seeds;  // distinct by construction (a set of a million took seconds to check)
  }
  std::set<unsigned> distinct(seeds.begin(), seeds.end());
  if (distinct.size() != seeds.size()) throw StudyError(prefix + "expected each seed once");
  return seeds;
}

void ReadSeeds(const YAML::Node& node, const std::string& file, Study* study) {
  study->seeds_prefix = At(file, node);
  const std::string prefix = At(file, node) + "seeds: ";
  if (node.IsScalar()) {
    study->seeds = SeedsOf(node.Scalar(), prefix, true);
  } else if (node.IsSequence() && node.size() > 0) {
    std::string text;
    for (const auto& item : node) {
      if (!item.IsScalar()) Fail(file, item, "seeds", "expected an integer seed");
      text += (text.empty() ? "" : ",") + item.Scalar();
    }
    study->seeds = SeedsOf(text, prefix, false);
  } else {
    Fail(file, node, "seeds", "expected a count N or a non-empty list of seeds");
  }
}

void ReadFigures(const YAML::Node& node, const std::string& file, Study* study) {
  if (!node.IsSequence() || node.size() == 0) {
    Fail(file, node, "figures", "expected a non-empty list of summary figures");
  }
  for (const auto& item : node) {
    const std::string figure = item.IsScalar() ? item.Scalar() : "";
    if (!InCatalog(figure)) {
      Fail(file, item, "figures",
           "unknown summary figure '" + figure + "' (expected one of: " + CatalogList() + ")");
    }
    if (std::find(study->figures.begin(), study->figures.end(), figure) != study->figures.end()) {
      Fail(file, item, "figures", "'" + figure + "' is listed twice");
    }
    study->figures.push_back(figure);
  }
  study->all_figures = false;
}

// expect: {figure: {min, max}} with dotted names or nested groups, as in a scenario
void ReadExpect(const YAML::Node& node, const std::string& file, const std::string& group,
                Study* study) {
  const std::string where = group.empty() ? "expect" : "expect." + group;
  if (!node.IsMap()) Fail(file, node, where, "expected a map of figure: {min, max}");
  for (const auto& item : node) {
    const std::string key = item.first.Scalar();
    const std::string figure = group.empty() ? key : group + "." + key;
    const YAML::Node bounds = item.second;
    const bool leaf = bounds.IsMap() && (InCatalog(figure) || bounds["min"] || bounds["max"]);
    if (!leaf && bounds.IsMap()) {
      ReadExpect(bounds, file, figure, study);
      continue;
    }
    if (!InCatalog(figure)) {
      Fail(file, item.first, "expect." + figure,
           "unknown summary figure (expected one of: " + CatalogList() + ")");
    }
    Expectation e;
    e.metric = figure;
    YamlReader reader(bounds, file, "expect." + figure);
    reader.Number("min", &e.min);
    reader.Number("max", &e.max);
    reader.RejectUnknownKeys();
    if (e.min > e.max) Fail(file, item.first, "expect." + figure, "min is above max");
    study->expect.push_back(e);
  }
}

void ReadPlots(const YAML::Node& node, const std::string& file, Study* study) {
  if (!node.IsSequence() || node.size() == 0) {
    Fail(file, node, "plot", "expected a non-empty list of {figure, x, y, by}");
  }
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string name = "plot[" + std::to_string(i) + "]";
    YamlReader reader(node[i], file, name);
    StudyPlot plot;
    plot.prefix = At(file, node[i]);
    reader.String("figure", &plot.figure);
    reader.String("x", &plot.x);
    reader.String("y", &plot.y);
    reader.String("by", &plot.by);
    reader.RejectUnknownKeys();
    if (!reader.Has("figure")) Fail(file, node[i], name + ".figure", "expected a summary figure");
    if (!reader.Has("x")) Fail(file, node[i], name + ".x", "expected a varied key");
    if (!InCatalog(plot.figure)) {
      reader.Fail("figure", "unknown summary figure '" + plot.figure +
                                "' (expected one of: " + CatalogList() + ")");
    }
    if (reader.Has("y") && plot.y.empty()) reader.Fail("y", "expected a varied key");
    if (reader.Has("by") && plot.by.empty()) reader.Fail("by", "expected a varied key");
    if (plot.x == plot.y) reader.Fail("y", "expected a key other than x");
    if (!plot.y.empty() && !plot.by.empty()) {
      reader.Fail("by", "a heatmap (y) has no lines; expected either y or by");
    }
    if (!plot.by.empty() && plot.by == plot.x) reader.Fail("by", "expected a key other than x");
    study->plots.push_back(plot);
  }
}

void ReadSlurm(const YAML::Node& node, const std::string& file, Study* study) {
  if (!node.IsMap()) Fail(file, node, "slurm", "expected a map of batch settings");
  SlurmSpec& s = study->slurm;
  YamlReader reader(node, file, "slurm");
  reader.String("partition", &s.partition);
  reader.String("time", &s.time);
  reader.Integer("cpus_per_task", &s.cpus_per_task, 1, 4096);
  reader.String("mem", &s.mem);
  reader.Integer("max_parallel", &s.max_parallel, 0, 1000000);
  reader.Integer("runs_per_task", &s.runs_per_task, 1, 1000000);
  reader.Skip("extra_sbatch");
  reader.RejectUnknownKeys();
  if (reader.Has("partition")) {
    if (const std::string error = SlurmPartitionError(s.partition); !error.empty()) {
      reader.Fail("partition", error);
    }
  }
  if (reader.Has("time")) {
    if (const std::string error = SlurmTimeError(s.time); !error.empty()) {
      reader.Fail("time", error);
    }
  }
  if (reader.Has("mem")) {
    if (const std::string error = SlurmMemError(s.mem); !error.empty()) reader.Fail("mem", error);
  }
  if (const YAML::Node extra = node["extra_sbatch"]) {
    if (!extra.IsSequence()) Fail(file, extra, "slurm.extra_sbatch", "expected a list of strings");
    for (const auto& item : extra) {
      const std::string error =
          item.IsScalar() ? SbatchOptionError(item.Scalar()) : SbatchOptionError("");
      if (!error.empty()) Fail(file, item, "slurm.extra_sbatch", error);
      s.extra_sbatch.push_back(item.Scalar());
    }
  }
}

YAML::Node ReadRoot(const std::string& path) { return ParseYaml(ReadScenarioFile(path), path); }

}  // namespace

std::string ShortestDouble(double x) {
  int precision = 1;
  char text[40];
  for (; precision < 17; ++precision) {
    std::snprintf(text, sizeof(text), "%.*g", precision, x);
    if (std::strtod(text, nullptr) == x) break;
  }
  // every integer digit, so 100 prints as 100 (not 1e+02) up to 17 digits
  if (std::isfinite(x) && std::fabs(x) >= 1) {
    const int digits = static_cast<int>(std::floor(std::log10(std::fabs(x)))) + 1;
    if (digits <= 17) precision = std::max(precision, digits);
  }
  std::snprintf(text, sizeof(text), "%.*g", precision, x);
  return text;
}

std::vector<std::string> RangeValues(const std::string& text, const std::string& prefix) {
  static const std::regex kRange(R"(\s*range\(([^()]*)\)\s*)");
  std::smatch match;
  const std::string expected =
      "expected range(start, stop, step), range(start, stop) or range(stop), got '" + text + "'";
  if (!std::regex_match(text, match, kRange)) throw StudyError(prefix + expected);
  std::vector<std::string> args = SplitValues(match[1].str());
  std::vector<double> numbers;
  for (const std::string& a : args) {
    double v = 0;
    if (!ParseDouble(a, &v)) throw StudyError(prefix + expected + " ('" + a + "' is not a number)");
    numbers.push_back(v);
  }
  if (numbers.empty() || numbers.size() > 3) throw StudyError(prefix + expected);
  if (numbers.size() == 1) {
    numbers.insert(numbers.begin(), 0.0);
    args.insert(args.begin(), "0");
  }
  if (numbers.size() == 2) {
    numbers.push_back(1.0);
    args.push_back("1");
  }
  const double start = numbers[0], stop = numbers[1], step = numbers[2];
  if (step == 0) throw StudyError(prefix + "range: the step must not be 0");
  // the number of values, before making any (range(0, 1e300, 1e294) would make a million first)
  const double count = std::ceil((stop - start) / step);
  if (count > kMaxRangeValues) {
    throw StudyError(prefix + "range: " + ShortestDouble(count) + " values; expected at most " +
                     std::to_string(kMaxRangeValues));
  }
  const bool integers = IsIntegerText(args[0]) && IsIntegerText(args[1]) && IsIntegerText(args[2]);
  const int decimals = std::max(Decimals(args[0]), Decimals(args[2]));
  const double scale = std::pow(10.0, decimals);
  std::vector<std::string> values;
  for (long long i = 0;; ++i) {
    double v = start + static_cast<double>(i) * step;
    if (decimals <= 15) v = std::round(v * scale) / scale;
    if ((step > 0 && !(v < stop)) || (step < 0 && !(v > stop))) break;
    if (values.size() >= kMaxRangeValues) {
      throw StudyError(prefix + "range: more than " + std::to_string(kMaxRangeValues) + " values");
    }
    values.push_back(integers ? std::to_string(static_cast<long long>(v)) : ShortestDouble(v));
  }
  if (values.empty()) {
    throw StudyError(prefix + "range: no values (stop is excluded; with start " + args[0] +
                     " and stop " + args[1] + " the step must be " +
                     (stop > start ? "positive" : "negative") + ")");
  }
  return values;
}

bool IsStudyFile(const std::string& path) {
  const YAML::Node root = ReadRoot(path);
  return root.IsMap() && root["scenarios"];
}

Study LoadStudy(const std::string& path) {
  const YAML::Node root = ReadRoot(path);
  if (!root.IsMap()) {
    throw StudyError(path +
                     ": expected a study: a map with scenarios and grid, list, random or "
                     "seeds");
  }
  Study study;
  study.source_path = fs::absolute(path).lexically_normal().string();
  YamlReader top(root, path, "");
  top.String("name", &study.name);
  if (study.name.empty()) study.name = fs::path(path).stem().string();
  if (study.name.find_first_of("/\\ ") != std::string::npos || study.name == "." ||
      study.name == "..") {
    top.Fail("name", "expected a plain name (no spaces or slashes), got '" + study.name + "'");
  }
  const std::vector<std::pair<const char*, void (*)(const YAML::Node&, const std::string&, Study*)>>
      blocks = {{"scenarios", ReadScenarios}, {"grid", ReadGrid},   {"list", ReadList},
                {"random", ReadRandom},       {"seeds", ReadSeeds}, {"figures", ReadFigures},
                {"plot", ReadPlots},          {"slurm", ReadSlurm}, {"set", ReadSet}};
  for (const auto& block : blocks) top.Skip(block.first);
  top.Skip("expect");
  top.Bool("scenario_expect", &study.scenario_expect);
  top.RejectUnknownKeys();  // a misspelt block first: its absence would mislead
  for (const auto& [key, read] : blocks) {
    if (const YAML::Node node = root[key]) read(node, path, &study);
  }
  if (const YAML::Node node = root["expect"]) ReadExpect(node, path, "", &study);
  if (study.scenarios.empty()) {
    throw StudyError(path + ": scenarios: expected the scenario files the study varies");
  }
  // a plot's figures (figure, and x when it names a figure) must be among the results' columns
  for (const StudyPlot& plot : study.plots) {
    for (const std::string* figure : {&plot.figure, &plot.x}) {
      if (figure == &plot.x && !InCatalog(plot.x)) continue;  // x names a varied key
      if (!study.figures.empty() &&
          std::find(study.figures.begin(), study.figures.end(), *figure) == study.figures.end()) {
        throw StudyError(plot.prefix + "plot: " + *figure +
                         " is not among the study's figures (add it to figures:)");
      }
    }
  }
  if (study.figures.empty()) study.figures = FigureCatalog();
  return study;
}

Study SuiteStudy(const std::vector<std::string>& scenario_paths) {
  Study study;
  for (const std::string& p : scenario_paths) {
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) throw StudyError(p + ": cannot open the scenario file");
    study.scenarios.push_back(fs::absolute(p).lexically_normal().string());
    study.scenario_prefixes.push_back(p + ": ");
  }
  if (study.scenarios.empty()) throw StudyError("expected a study file or scenario files");
  study.name = scenario_paths.size() == 1 ? fs::path(scenario_paths[0]).stem().string() : "suite";
  study.figures = FigureCatalog();
  return study;
}

void AddGridOption(const std::string& option, Study* study) {
  const std::string prefix = "--grid ";
  const std::size_t eq = option.find('=');
  const std::string key = eq == std::string::npos ? "" : Trim(option.substr(0, eq));
  if (!IsDottedKey(key)) {
    throw StudyError(prefix + option +
                     ": expected KEY=V1,V2,... or KEY=range(start, stop, step), e.g. "
                     "faults.latency_s=0,0.05,0.1");
  }
  const std::string text = option.substr(eq + 1);
  GridAxis axis{key, {}};
  if (IsRange(text)) {
    for (const std::string& v : RangeValues(text, prefix + option + ": ")) {
      axis.values.push_back({v, prefix});
    }
  } else {
    for (const std::string& v : SplitValues(text)) {
      if (v.empty()) throw StudyError(prefix + option + ": an empty value (expected V1,V2,...)");
      axis.values.push_back({v, prefix});
    }
  }
  study->grid.push_back(axis);
}

void SetSeedsOption(const std::string& option, Study* study) {
  study->seeds = SeedsOf(option, "--seeds " + option + ": ", true);
  study->seeds_prefix = "--seeds ";
}

void AddSetOption(const std::string& option, Study* study) {
  const std::size_t eq = option.find('=');
  if (eq == std::string::npos || !IsDottedKey(Trim(option.substr(0, eq)))) {
    throw StudyError("--set " + option + ": expected key=value (e.g. haptics.deadband_m=0.003)");
  }
  study->set.push_back({option, "--set "});
}

}  // namespace teleop::app
