#include "app/study/check.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "app/report/csv_log_writer.h"

namespace teleop::app {
namespace {

int LineOf(const YAML::Node& node) { return node.Mark().line + 1; }

[[noreturn]] void Fail(const std::string& path, int line, const std::string& what) {
  throw BaselineError(path + ":" + std::to_string(line) + ": " + what);
}

std::optional<double> Number(const std::string& path, const YAML::Node& node,
                             const std::string& key, bool null_allowed) {
  if (null_allowed && node.IsNull()) return std::nullopt;
  if (node.IsScalar() && node.Tag() != "!") {
    const std::string& text = node.Scalar();
    char* end = nullptr;
    const double value = std::strtod(text.c_str(), &end);
    if (!text.empty() && end == text.c_str() + text.size() && std::isfinite(value)) return value;
  }
  Fail(path, LineOf(node),
       key + ": expected a finite number" + std::string(null_allowed ? " or null" : ""));
}

ToleranceRule ReadRule(const std::string& path, const std::string& pattern,
                       const YAML::Node& node) {
  const std::string key = "tolerances." + pattern;
  if (!node.IsMap()) Fail(path, LineOf(node), key + ": expected a map {rtol: R, atol: A}");
  ToleranceRule rule{pattern, std::nullopt, std::nullopt};
  for (const auto& entry : node) {
    const std::string name = entry.first.Scalar();
    std::optional<double> value = Number(path, entry.second, key + "." + name, false);
    if (*value < 0) Fail(path, LineOf(entry.second), key + "." + name + ": expected a number >= 0");
    if (name == "rtol") {
      rule.rtol = value;
    } else if (name == "atol") {
      rule.atol = value;
    } else {
      Fail(path, LineOf(entry.first), key + "." + name + ": unknown key; expected rtol or atol");
    }
  }
  return rule;
}

// the lines of `text` from `first` (1-based) up to but not including `end` (0: to the end),
// without trailing blank lines
std::string Lines(const std::string& text, int first, int end) {
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> kept;
  for (int n = 1; std::getline(in, line); ++n) {
    if (n >= first && (end == 0 || n < end)) kept.push_back(line);
  }
  while (!kept.empty() && kept.back().find_first_not_of(" \t\r") == std::string::npos) {
    kept.pop_back();
  }
  std::string out;
  for (const std::string& l : kept) out += l + "\n";
  return out;
}

std::string Text(const std::optional<double>& value) {
  if (!value) return "null";
  std::string text;
  AppendNumber(*value, &text);
  return text;
}

std::string Short(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", value);
  return text;
}

std::string YamlKey(const std::string& key) {
  // plain scalars are fine for dotted names and run ids of letters, digits, _ - . /
  const bool plain = !key.empty() && key.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJ"
                                         "KLMNOPQRSTUVWXYZ0123456789_-./") == std::string::npos;
  if (plain && key != "null" && key != "true" && key != "false") return key;
  std::string quoted = "\"";
  for (char c : key) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

}  // namespace

double Tolerance::Allowed(double baseline) const { return atol + rtol * std::fabs(baseline); }

bool ToleranceRule::Matches(const std::string& figure) const {
  if (pattern.size() >= 2 && pattern.compare(pattern.size() - 2, 2, ".*") == 0) {
    const std::string prefix = pattern.substr(0, pattern.size() - 1);  // keeps the dot
    return figure.rfind(prefix, 0) == 0;
  }
  return figure == pattern;
}

const BaselineRun* Baseline::Find(const std::string& id) const {
  for (const BaselineRun& run : runs) {
    if (run.id == id) return &run;
  }
  return nullptr;
}

Baseline ReadBaseline(const std::string& path) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw BaselineError(path +
                        ": cannot read the baseline (missing, or not a regular file); "
                        "--update-baseline writes one");
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    Fail(path, e.mark.line + 1, "not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) Fail(path, 1, "expected a map with runs: (and optionally tolerances:)");
  Baseline baseline;
  baseline.path = path;
  bool has_runs = false;
  std::set<std::string> top_keys;
  std::vector<std::pair<YAML::Node, YAML::Node>> top;
  for (const auto& entry : root) top.emplace_back(entry.first, entry.second);
  for (std::size_t t = 0; t < top.size(); ++t) {
    const YAML::Node& key_node = top[t].first;
    const YAML::Node& value = top[t].second;
    const std::string key = key_node.Scalar();
    if (!top_keys.insert(key).second) Fail(path, LineOf(key_node), key + ": appears twice");
    if (key == "tolerances") {
      if (!value.IsMap()) Fail(path, LineOf(value), "tolerances: expected a map");
      std::set<std::string> patterns;
      for (const auto& entry : value) {
        const std::string pattern = entry.first.Scalar();
        if (!patterns.insert(pattern).second) {
          Fail(path, LineOf(entry.first), "tolerances." + pattern + ": appears twice");
        }
        ToleranceRule rule = ReadRule(path, pattern, entry.second);
        if (pattern == "default") {
          baseline.default_rule = rule;
        } else {
          baseline.rules.push_back(rule);
        }
      }
      // kept verbatim: from its key's line to the next top-level key's (block style only)
      const int first = LineOf(key_node);
      const int end = t + 1 == top.size() ? 0 : LineOf(top[t + 1].first);
      if (end == 0 || end > first) {
        baseline.tolerances_text = Lines(text, first, end);
      } else {
        YAML::Emitter emitter;
        emitter << YAML::BeginMap << YAML::Key << "tolerances" << YAML::Value << value
                << YAML::EndMap;
        baseline.tolerances_text = std::string(emitter.c_str()) + "\n";
      }
    } else if (key == "runs") {
      has_runs = true;
      const YAML::Node& runs = value;
      if (runs.IsNull()) continue;  // no runs at all
      if (!runs.IsMap()) Fail(path, LineOf(runs), "runs: expected a map of run ids");
      std::set<std::string> ids;
      for (const auto& entry : runs) {
        BaselineRun run;
        run.id = entry.first.Scalar();
        run.line = LineOf(entry.first);
        if (!ids.insert(run.id).second) Fail(path, run.line, "runs." + run.id + ": appears twice");
        if (!entry.second.IsMap() && !entry.second.IsNull()) {
          Fail(path, LineOf(entry.second),
               "runs." + run.id + ": expected a map of figure names to numbers or null");
        }
        std::set<std::string> names;
        if (entry.second.IsMap()) {
          for (const auto& figure : entry.second) {
            const std::string name = figure.first.Scalar();
            const std::string key = "runs." + run.id + "." + name;
            if (!names.insert(name).second)
              Fail(path, LineOf(figure.first), key + ": appears twice");
            if (figure.second.IsMap() || figure.second.IsSequence()) {
              Fail(path, LineOf(figure.second),
                   key + ": expected a number or null (figures are dotted names, not nested)");
            }
            run.figures.push_back({name, Number(path, figure.second, key, true)});
          }
        }
        baseline.runs.push_back(std::move(run));
      }
    } else {
      Fail(path, LineOf(key_node), key + ": unknown key; expected runs or tolerances");
    }
  }
  if (!has_runs) Fail(path, 1, "runs: missing; expected a map of run ids to their figures");
  return baseline;
}

std::string BaselineYaml(const ResultsTable& results, const std::string& tolerances_text) {
  // the results' folder and name only: the same results give the same text wherever they are
  const std::filesystem::path from(results.path);
  std::string out = "# teleop check baseline (app/study/check.h), written by teleop check\n";
  out += "# --update-baseline from " +
         (from.parent_path().filename() / from.filename()).generic_string() + "\n";
  out += tolerances_text;
  out += results.runs.empty() ? "runs: {}\n" : "runs:\n";
  for (const RunRecord& run : results.runs) {
    std::vector<const NamedFigure*> figures;
    for (const NamedFigure& figure : run.figures) {
      if (!IsTimingFigure(figure.name)) figures.push_back(&figure);
    }
    out += "  " + YamlKey(run.id) + ":" + (figures.empty() ? " {}\n" : "\n");
    for (const NamedFigure* figure : figures) {
      out += "    " + YamlKey(figure->name) + ": " + Text(figure->value) + "\n";
    }
  }
  return out;
}

Tolerance ToleranceFor(const Baseline& baseline, const ToleranceOverride& override_,
                       const std::string& figure) {
  Tolerance tolerance;
  if (baseline.default_rule) {
    if (baseline.default_rule->rtol) tolerance.rtol = *baseline.default_rule->rtol;
    if (baseline.default_rule->atol) tolerance.atol = *baseline.default_rule->atol;
  }
  if (override_.rtol) tolerance.rtol = *override_.rtol;
  if (override_.atol) tolerance.atol = *override_.atol;
  // the most specific rule: an exact name, else the longest prefix
  const ToleranceRule* best = nullptr;
  int best_rank = -1;
  for (const ToleranceRule& rule : baseline.rules) {
    if (!rule.Matches(figure)) continue;
    const bool exact = rule.pattern == figure;
    const int rank = exact ? 1 << 20 : static_cast<int>(rule.pattern.size());
    if (rank > best_rank) {
      best = &rule;
      best_rank = rank;
    }
  }
  if (best != nullptr) {
    if (best->rtol) tolerance.rtol = *best->rtol;
    if (best->atol) tolerance.atol = *best->atol;
  }
  return tolerance;
}

std::string FigureChange::Describe() const {
  const std::string name = figure.empty() ? "run" : figure;
  switch (kind) {
    case ChangeKind::kOutsideTolerance:
      return name + ": " + Text(baseline) + " -> " + Text(now) + " (difference " +
             Short(*now - *baseline) + ", tolerance " + Short(tolerance.Allowed(*baseline)) + ")";
    case ChangeKind::kNullChanged:
      return name + ": " + Text(baseline) + " -> " + Text(now) + " (null means not measured)";
    case ChangeKind::kFigureAppeared:
      return name + ": new figure (" + Text(now) + "), not in the baseline";
    case ChangeKind::kFigureDisappeared:
      return name + ": in the baseline (" + Text(baseline) + "), missing from the results";
    case ChangeKind::kRunAppeared:
      return "the run is not in the baseline (a new run)";
    case ChangeKind::kRunDisappeared:
      return "the run is in the baseline but missing from the results";
  }
  return name;
}

bool RunComparison::Broken() const {
  return !changes.empty() || (run != nullptr && run->status != RunStatus::kOk);
}

CheckReport Compare(const ResultsTable& results, const Baseline& baseline,
                    const ToleranceOverride& override_) {
  CheckReport report;
  report.results = &results;
  report.baseline_path = baseline.path;
  for (const RunRecord& run : results.runs) {
    RunComparison check;
    check.id = run.id;
    check.run = &run;
    if (run.status == RunStatus::kFailed) ++report.failed_runs;
    if (run.status == RunStatus::kError) ++report.error_runs;
    const BaselineRun* base = baseline.Find(run.id);
    if (base == nullptr) {
      check.changes.push_back({ChangeKind::kRunAppeared, "", std::nullopt, std::nullopt, {}});
    } else if (run.status != RunStatus::kError) {
      // a run in error measured nothing: its error is the finding, not its figures
      for (const NamedFigure& figure : run.figures) {
        if (IsTimingFigure(figure.name)) continue;
        ++check.compared;
        const Tolerance tolerance = ToleranceFor(baseline, override_, figure.name);
        const NamedFigure* was = nullptr;
        for (const NamedFigure& b : base->figures) {
          if (b.name == figure.name) was = &b;
        }
        if (was == nullptr) {
          check.changes.push_back(
              {ChangeKind::kFigureAppeared, figure.name, std::nullopt, figure.value, tolerance});
        } else if (was->value.has_value() != figure.value.has_value()) {
          check.changes.push_back(
              {ChangeKind::kNullChanged, figure.name, was->value, figure.value, tolerance});
        } else if (figure.value &&
                   !(std::fabs(*figure.value - *was->value) <= tolerance.Allowed(*was->value))) {
          check.changes.push_back(
              {ChangeKind::kOutsideTolerance, figure.name, was->value, figure.value, tolerance});
        }
      }
      for (const NamedFigure& b : base->figures) {
        if (IsTimingFigure(b.name) || run.Find(b.name) != nullptr) continue;
        check.changes.push_back({ChangeKind::kFigureDisappeared, b.name, b.value, std::nullopt,
                                 ToleranceFor(baseline, override_, b.name)});
      }
    }
    report.figures_compared += check.compared;
    report.changes += static_cast<int>(check.changes.size());
    report.runs.push_back(std::move(check));
  }
  for (const BaselineRun& base : baseline.runs) {
    bool present = false;
    for (const RunRecord& run : results.runs) present = present || run.id == base.id;
    if (present) continue;
    RunComparison check;
    check.id = base.id;
    check.changes.push_back({ChangeKind::kRunDisappeared, "", std::nullopt, std::nullopt, {}});
    ++report.changes;
    report.runs.push_back(std::move(check));
  }
  return report;
}

std::string CheckReportText(const CheckReport& report) {
  using Row = std::vector<std::string>;
  std::vector<Row> rows = {{"run", "figure", "baseline", "now", "difference", "tolerance"}};
  for (const RunComparison& run : report.runs) {
    for (const FigureChange& c : run.changes) {
      switch (c.kind) {
        case ChangeKind::kOutsideTolerance:
          rows.push_back({run.id, c.figure, Text(c.baseline), Text(c.now),
                          Short(*c.now - *c.baseline), Short(c.tolerance.Allowed(*c.baseline))});
          break;
        case ChangeKind::kNullChanged:
          rows.push_back({run.id, c.figure, Text(c.baseline), Text(c.now), "-",
                          c.baseline ? Short(c.tolerance.Allowed(*c.baseline)) : "-"});
          break;
        case ChangeKind::kFigureAppeared:
          rows.push_back({run.id, c.figure, "(absent)", Text(c.now), "new figure", "-"});
          break;
        case ChangeKind::kFigureDisappeared:
          rows.push_back({run.id, c.figure, Text(c.baseline), "(absent)", "missing figure", "-"});
          break;
        case ChangeKind::kRunAppeared:
          rows.push_back({run.id, "(run)", "(absent)", "present", "new run", "-"});
          break;
        case ChangeKind::kRunDisappeared:
          rows.push_back({run.id, "(run)", "present", "(absent)", "missing run", "-"});
          break;
      }
    }
  }
  std::string out;
  if (rows.size() > 1) {
    std::vector<std::size_t> widths(rows.front().size(), 0);
    for (const Row& row : rows) {
      for (std::size_t c = 0; c < row.size(); ++c) widths[c] = std::max(widths[c], row[c].size());
    }
    for (const Row& row : rows) {
      std::string line;
      for (std::size_t c = 0; c < row.size(); ++c) {
        line += row[c];
        if (c + 1 < row.size()) line += std::string(widths[c] - row[c].size() + 2, ' ');
      }
      out += line + "\n";
    }
  }
  for (const RunComparison& run : report.runs) {
    if (run.run == nullptr || run.run->status == RunStatus::kOk) continue;
    out += run.id + ": " + RunStatusName(run.run->status) +
           (run.run->message.empty() ? "" : ": " + run.run->message) + "\n";
  }
  const std::size_t n_runs = report.results == nullptr ? 0 : report.results->runs.size();
  out += "teleop check: " + std::to_string(n_runs) + (n_runs == 1 ? " run, " : " runs, ") +
         std::to_string(report.figures_compared) +
         (report.figures_compared == 1 ? " figure" : " figures") + " compared with " +
         report.baseline_path + ": ";
  if (!report.Regressed()) return out + "no changes\n";
  out += std::to_string(report.changes) + (report.changes == 1 ? " change, " : " changes, ") +
         std::to_string(report.failed_runs) + " failed, " + std::to_string(report.error_runs) +
         " in error\n";
  return out;
}

JUnitTestSuite CheckJUnitSuite(const CheckReport& report, const std::string& timestamp) {
  JUnitTestSuite suite;
  suite.name = report.results == nullptr ? "teleop check" : report.results->name;
  suite.timestamp = timestamp;
  for (const RunComparison& run : report.runs) {
    JUnitTestCase c;
    c.name = run.id;
    c.classname = suite.name;
    if (run.run != nullptr) {
      c.time_s = run.run->wall_s.value_or(0.0);
      if (run.run->status == RunStatus::kError) {
        c.error = JUnitProblem{run.run->message, "run error", run.run->message};
      } else if (run.run->status == RunStatus::kFailed) {
        bool itemized = false;
        for (const ExpectationOutcome& e : run.run->expectations) {
          if (e.ok) continue;
          itemized = true;
          const std::string line = e.name + " = " + Text(e.value) + ": " +
                                   (e.reason.empty() ? "failed" : e.reason) + " (min " +
                                   Text(e.min) + ", max " + Text(e.max) + ")";
          c.failures.push_back({"expectation " + line, "expectation", line});
        }
        if (!itemized) c.failures.push_back({run.run->message, "expectation", run.run->message});
      }
    }
    for (const FigureChange& change : run.changes) {
      const std::string line = change.Describe();
      const bool whole_run =
          change.kind == ChangeKind::kRunAppeared || change.kind == ChangeKind::kRunDisappeared;
      c.failures.push_back({line, whole_run ? "changed run" : "changed figure",
                            line + "\nbaseline: " + report.baseline_path});
    }
    suite.cases.push_back(std::move(c));
  }
  return suite;
}

}  // namespace teleop::app
