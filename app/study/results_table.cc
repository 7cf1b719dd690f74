#include "app/study/results_table.h"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "app/report/csv_log_writer.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::error_code error;
  if (!fs::is_regular_file(path, error)) {
    throw ResultsError(path + ": cannot read the file (missing, or not a regular file)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ResultsError(path + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

[[noreturn]] void Fail(const std::string& path, int line, const std::string& what) {
  throw ResultsError(path + ":" + std::to_string(line) + ": " + what);
}

// strict: the whole text is one finite number
std::optional<double> ParseNumber(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || !std::isfinite(value) || errno == ERANGE) {
    return std::nullopt;
  }
  return value;
}

// ---- CSV ----------------------------------------------------------------------------------

struct CsvRecord {
  int line;
  std::vector<std::string> fields;
};

// RFC 4180 records with the line each starts on; a quoted field may span lines.
std::vector<CsvRecord> SplitCsv(const std::string& path, const std::string& text) {
  std::vector<CsvRecord> records;
  std::size_t i = 0;
  int line = 1;
  while (i < text.size()) {
    CsvRecord record{line, {}};
    std::string field;
    bool record_done = false;
    while (!record_done) {
      field.clear();
      if (i < text.size() && text[i] == '"') {
        const int quote_line = line;
        ++i;
        while (true) {
          if (i >= text.size()) Fail(path, quote_line, "a quoted field is not closed");
          if (text[i] == '"') {
            if (i + 1 < text.size() && text[i + 1] == '"') {
              field += '"';
              i += 2;
              continue;
            }
            ++i;
            break;
          }
          if (text[i] == '\n') ++line;
          field += text[i++];
        }
        if (i < text.size() && text[i] != ',' && text[i] != '\n' && text[i] != '\r') {
          Fail(path, line, "text after a closing quote (expected ',' or the end of the line)");
        }
      } else {
        while (i < text.size() && text[i] != ',' && text[i] != '\n' && text[i] != '\r') {
          if (text[i] == '"') Fail(path, line, "a quote inside an unquoted field");
          field += text[i++];
        }
      }
      record.fields.push_back(field);
      if (i >= text.size()) {
        record_done = true;
      } else if (text[i] == ',') {
        ++i;
      } else {
        if (text[i] == '\r') ++i;
        if (i < text.size() && text[i] == '\n') ++i;
        ++line;
        record_done = true;
      }
    }
    const bool blank = record.fields.size() == 1 && record.fields[0].empty();
    if (!blank) records.push_back(std::move(record));
  }
  return records;
}

bool NeedsQuotes(const std::string& field) {
  return field.find_first_of(",\"\r\n") != std::string::npos;
}

void AppendField(const std::string& field, std::string* out) {
  if (!NeedsQuotes(field)) {
    *out += field;
    return;
  }
  *out += '"';
  for (char c : field) {
    if (c == '"') *out += '"';
    *out += c;
  }
  *out += '"';
}

std::string NumberText(const std::optional<double>& value) {
  std::string text;
  if (value) AppendNumber(*value, &text);
  return text;
}

// ---- summary.json ---------------------------------------------------------------------------

int LineOf(const YAML::Node& node) { return node.Mark().line + 1; }

std::optional<double> JsonNumber(const std::string& path, const YAML::Node& node,
                                 const std::string& key) {
  if (node.IsNull()) return std::nullopt;
  if (node.IsScalar()) {
    const std::string text = node.Scalar();
    if (node.Tag() != "!") {  // a quoted string is not a number
      if (const std::optional<double> value = ParseNumber(text)) return value;
    }
  }
  Fail(path, LineOf(node), key + ": expected a number or null");
}

void Flatten(const std::string& path, const YAML::Node& node, const std::string& prefix,
             std::vector<NamedFigure>* figures) {
  for (const auto& entry : node) {
    const std::string key = prefix + entry.first.Scalar();
    if (entry.second.IsMap()) {
      Flatten(path, entry.second, key + ".", figures);
    } else {
      figures->push_back({key, JsonNumber(path, entry.second, key)});
    }
  }
}

bool IsMetadata(const std::string& key) {
  static const std::set<std::string> kMetadata = {
      "scenario", "version", "commit", "duration_s", "interrupted", "warnings", "expectations"};
  return kMetadata.count(key) > 0;
}

std::string DescribeExpectation(const ExpectationOutcome& e) {
  std::string text = e.name + " = " + (e.value ? NumberText(e.value) : std::string("null"));
  text += ": " + (e.reason.empty() ? std::string("failed") : e.reason);
  text += " (min " + (e.min ? NumberText(e.min) : std::string("null"));
  text += ", max " + (e.max ? NumberText(e.max) : std::string("null")) + ")";
  return text;
}

}  // namespace

const char* RunStatusName(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kError:
      return "error";
  }
  return "error";
}

const NamedFigure* RunRecord::Find(const std::string& name) const {
  for (const NamedFigure& figure : figures) {
    if (figure.name == name) return &figure;
  }
  return nullptr;
}

ResultsTable ReadResultsCsv(const std::string& path) {
  const std::string text = Slurp(path);
  const std::vector<CsvRecord> records = SplitCsv(path, text);
  if (records.empty())
    Fail(path, 1, "empty file; expected the header id,scenario,seed,...,status,message,...,wall_s");
  const std::vector<std::string>& header = records.front().fields;
  const auto column = [&](const std::string& name) -> int {
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (header[c] == name) return static_cast<int>(c);
    }
    return -1;
  };
  {
    std::set<std::string> seen;
    for (const std::string& name : header) {
      if (name.empty()) Fail(path, 1, "an empty column name");
      if (!seen.insert(name).second) Fail(path, 1, "column '" + name + "' appears twice");
    }
  }
  const int status_column = column("status");
  const bool fixed_ok = header.size() >= 6 && header[0] == "id" && header[1] == "scenario" &&
                        header[2] == "seed" && status_column >= 3 &&
                        status_column + 1 < static_cast<int>(header.size()) &&
                        header[status_column + 1] == "message" && header.back() == "wall_s";
  if (!fixed_ok) {
    Fail(path, 1,
         "expected the header id,scenario,seed,<varied keys>,status,message,<figures>,wall_s "
         "(app/study/results_table.h)");
  }
  const int figures_begin = status_column + 2;
  const int figures_end = static_cast<int>(header.size()) - 1;

  ResultsTable table;
  table.path = path;
  table.name = fs::path(path).parent_path().filename().string();
  if (table.name.empty()) table.name = fs::path(path).stem().string();
  table.varied_keys.assign(header.begin() + 3, header.begin() + status_column);
  table.figure_names.assign(header.begin() + figures_begin, header.begin() + figures_end);

  std::set<std::string> ids;
  for (std::size_t r = 1; r < records.size(); ++r) {
    const CsvRecord& record = records[r];
    const std::vector<std::string>& f = record.fields;
    if (f.size() != header.size()) {
      Fail(path, record.line,
           std::to_string(f.size()) + " fields; expected " + std::to_string(header.size()) +
               ", one per column of the header");
    }
    RunRecord run;
    run.line = record.line;
    run.id = f[0];
    if (run.id.empty()) Fail(path, record.line, "id: empty; expected the run's id");
    if (!ids.insert(run.id).second) Fail(path, record.line, "id: '" + run.id + "' appears twice");
    run.scenario = f[1];
    run.seed = f[2];
    if (!run.seed.empty() && run.seed.find_first_not_of("0123456789") != std::string::npos) {
      Fail(path, record.line, "seed: '" + run.seed + "'; expected a decimal integer or empty");
    }
    run.varied.assign(f.begin() + 3, f.begin() + status_column);
    const std::string& status = f[status_column];
    if (status == "ok") {
      run.status = RunStatus::kOk;
    } else if (status == "failed") {
      run.status = RunStatus::kFailed;
    } else if (status == "error") {
      run.status = RunStatus::kError;
    } else {
      Fail(path, record.line, "status: '" + status + "'; expected ok, failed or error");
    }
    run.message = f[status_column + 1];
    for (int c = figures_begin; c < figures_end; ++c) {
      const std::optional<double> value = ParseNumber(f[c]);
      if (!f[c].empty() && !value) {
        Fail(path, record.line,
             header[c] + ": '" + f[c] + "'; expected a finite number or empty (null)");
      }
      run.figures.push_back({header[c], value});
    }
    const std::string& wall = f.back();
    run.wall_s = ParseNumber(wall);
    if (!wall.empty() && !run.wall_s) {
      Fail(path, record.line, "wall_s: '" + wall + "'; expected a number of seconds or empty");
    }
    table.runs.push_back(std::move(run));
  }
  return table;
}

ResultsTable ReadSummaryJson(const std::string& path) {
  const std::string text = Slurp(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    Fail(path, e.mark.line + 1, "not valid JSON: " + e.msg);
  }
  if (!root.IsMap()) Fail(path, 1, "expected a JSON object (a run's summary.json)");
  const YAML::Node scenario = root["scenario"];
  if (!scenario || !scenario.IsScalar() || scenario.Scalar().empty()) {
    Fail(path, 1, "scenario: missing; expected the scenario's name (a summary.json of teleop run)");
  }
  RunRecord run;
  run.id = scenario.Scalar();
  run.scenario = run.id;
  run.line = 1;
  for (const auto& entry : root) {
    const std::string key = entry.first.Scalar();
    if (IsMetadata(key)) continue;
    if (entry.second.IsMap()) {
      Flatten(path, entry.second, key + ".", &run.figures);
    } else {
      run.figures.push_back({key, JsonNumber(path, entry.second, key)});
    }
  }
  if (const YAML::Node wall = root["wall_s"]; wall && wall.IsScalar()) {
    run.wall_s = ParseNumber(wall.Scalar());
  }
  bool interrupted = false;
  if (const YAML::Node node = root["interrupted"]) {
    if (!node.IsScalar() || (node.Scalar() != "true" && node.Scalar() != "false")) {
      Fail(path, LineOf(node), "interrupted: expected true or false");
    }
    interrupted = node.Scalar() == "true";
  }
  std::vector<std::string> failures;
  if (const YAML::Node list = root["expectations"]) {
    if (!list.IsSequence()) Fail(path, LineOf(list), "expectations: expected an array");
    for (const YAML::Node& item : list) {
      if (!item.IsMap() || !item["name"] || !item["ok"]) {
        Fail(path, LineOf(item), "expectations: expected objects with \"name\" and \"ok\"");
      }
      ExpectationOutcome e;
      e.name = item["name"].Scalar();
      const std::string ok = item["ok"].Scalar();
      if (ok != "true" && ok != "false")
        Fail(path, LineOf(item["ok"]), "ok: expected true or false");
      e.ok = ok == "true";
      if (item["value"]) e.value = JsonNumber(path, item["value"], e.name + ".value");
      if (item["min"]) e.min = JsonNumber(path, item["min"], e.name + ".min");
      if (item["max"]) e.max = JsonNumber(path, item["max"], e.name + ".max");
      if (item["reason"]) e.reason = item["reason"].Scalar();
      if (!e.ok) failures.push_back(DescribeExpectation(e));
      run.expectations.push_back(std::move(e));
    }
  }
  if (interrupted) {
    run.status = RunStatus::kError;
    run.message = "interrupted before the end of the run";
  } else if (!failures.empty()) {
    run.status = RunStatus::kFailed;
    for (const std::string& f : failures) run.message += (run.message.empty() ? "" : "; ") + f;
  }
  ResultsTable table;
  table.path = path;
  table.name = run.id;
  for (const NamedFigure& figure : run.figures) table.figure_names.push_back(figure.name);
  table.runs.push_back(std::move(run));
  return table;
}

ResultsTable ReadResults(const std::string& path) {
  const std::string extension = fs::path(path).extension().string();
  if (extension == ".csv") return ReadResultsCsv(path);
  if (extension == ".json") return ReadSummaryJson(path);
  throw ResultsError(path +
                     ": expected a study's results.csv or a run's summary.json (by its "
                     "extension, .csv or .json)");
}

std::string ResultsCsvText(const ResultsTable& table) {
  std::string out = "id,scenario,seed";
  for (const std::string& key : table.varied_keys) AppendField(key, &(out += ','));
  out += ",status,message";
  std::vector<std::string> figures;
  for (const std::string& name : table.figure_names) {
    if (name != "wall_s") figures.push_back(name);  // the last column has that name
  }
  for (const std::string& name : figures) AppendField(name, &(out += ','));
  out += ",wall_s\n";
  for (const RunRecord& run : table.runs) {
    AppendField(run.id, &out);
    AppendField(run.scenario, &(out += ','));
    AppendField(run.seed, &(out += ','));
    for (std::size_t k = 0; k < table.varied_keys.size(); ++k) {
      AppendField(k < run.varied.size() ? run.varied[k] : "", &(out += ','));
    }
    out += ',';
    out += RunStatusName(run.status);
    AppendField(run.message, &(out += ','));
    for (const std::string& name : figures) {
      const NamedFigure* figure = run.Find(name);
      out += ',';
      if (figure != nullptr) out += NumberText(figure->value);
    }
    out += ',' + NumberText(run.wall_s) + '\n';
  }
  return out;
}

bool IsTimingFigure(const std::string& name) {
  std::string rest = name;
  // a variant's figures are judged by their name within the variant
  while (rest.rfind("variants.", 0) == 0) {
    const std::size_t dot = rest.find('.', 9);
    if (dot == std::string::npos) break;
    rest = rest.substr(dot + 1);
  }
  return rest == "wall_s" || rest == "real_time_factor" || rest == "render.fps" ||
         rest.rfind("timing.", 0) == 0 || rest.rfind("pacer.", 0) == 0 ||
         rest.rfind("telemetry.", 0) == 0;
}

}  // namespace teleop::app
