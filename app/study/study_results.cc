#include "app/study/study_results.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "app/report/atomic_file.h"
#include "app/report/json_writer.h"
#include "app/scenario/scenario_loader.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kResultFile = "result.json";

bool ReadText(const std::string& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream buffer;
  buffer << in.rdbuf();
  *text = buffer.str();
  return true;
}

std::optional<RunStatus> ParseStatus(const std::string& text) {
  for (RunStatus s : {RunStatus::kOk, RunStatus::kFailed, RunStatus::kError}) {
    if (text == RunStatusName(s)) return s;
  }
  return std::nullopt;
}

/// The result columns: the varied keys besides seed and scenario.
std::vector<std::string> VariedColumns(const Study& study) {
  std::vector<std::string> keys;
  for (const std::string& key : VariedKeys(study)) {
    if (key != "seed" && key != "scenario") keys.push_back(key);
  }
  return keys;
}

RunRecord ErrorRecord(RunRecord record, const std::string& message) {
  record.status = RunStatus::kError;
  record.message = message;
  record.figures.clear();
  return record;
}

}  // namespace

std::string RunDir(const std::string& root, const std::string& id) { return root + "/runs/" + id; }

std::string RunOutcomeJson(const RunOutcome& outcome) {
  JsonWriter json(2);
  json.BeginObject();
  json.Key("id").String(outcome.id);
  json.Key("status").String(RunStatusName(outcome.status));
  json.Key("message").String(outcome.message);
  json.Key("exit_code").Number(outcome.exit_code);
  json.Key("wall_s").Number(outcome.wall_s);
  json.EndObject();
  return json.str() + "\n";
}

void WriteRunOutcome(const std::string& run_dir, const RunOutcome& outcome) {
  CreateDirectories(run_dir);
  WriteFileAtomically(run_dir + "/" + kResultFile, RunOutcomeJson(outcome));
}

std::optional<RunOutcome> ReadRunOutcome(const std::string& run_dir) {
  std::string text;
  if (!ReadText(run_dir + "/" + kResultFile, &text)) return std::nullopt;
  try {
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) return std::nullopt;
    RunOutcome outcome;
    outcome.id = root["id"].as<std::string>();
    const std::optional<RunStatus> status = ParseStatus(root["status"].as<std::string>());
    if (!status) return std::nullopt;
    outcome.status = *status;
    outcome.message = root["message"].as<std::string>();
    outcome.exit_code = root["exit_code"].as<int>();
    outcome.wall_s = root["wall_s"].IsNull() ? 0.0 : root["wall_s"].as<double>();
    return outcome;
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

void ForgetRunOutcome(const std::string& run_dir) {
  std::error_code error;
  fs::remove(run_dir + "/" + kResultFile, error);
}

bool RunIsComplete(const std::string& run_dir, const std::string& resolved_yaml) {
  const std::optional<RunOutcome> outcome = ReadRunOutcome(run_dir);
  if (!outcome || outcome->status == RunStatus::kError) return false;
  std::error_code error;
  if (!fs::is_regular_file(run_dir + "/summary.json", error)) return false;
  std::string resolved;
  return ReadText(run_dir + "/scenario.resolved.yaml", &resolved) && resolved == resolved_yaml;
}

Scenario StudyRunScenario(const StudyScenarios& scenarios, const Study& study,
                          const StudyRun& run) {
  Scenario scenario = scenarios.Load(run);
  if (!study.scenario_expect) scenario.expect.clear();
  scenario.expect.insert(scenario.expect.end(), study.expect.begin(), study.expect.end());
  return scenario;
}

RunRecord CollectRun(const Study& study, const StudyScenarios& scenarios, const StudyRun& run,
                     const CheckedRun& checked, const std::string& root, bool verify) {
  const std::string dir = RunDir(root, run.id);
  RunRecord record;
  record.id = run.id;
  record.scenario = checked.scenario_name;
  record.seed = std::to_string(checked.seed);
  for (const std::string& key : VariedColumns(study)) {
    const auto it = std::find_if(run.varied.begin(), run.varied.end(),
                                 [&](const auto& kv) { return kv.first == key; });
    record.varied.push_back(it == run.varied.end() ? std::string() : it->second);
  }
  record.line = static_cast<int>(run.index) + 2;
  const std::optional<RunOutcome> outcome = ReadRunOutcome(dir);
  if (!outcome) return ErrorRecord(record, "left no result (the run did not finish)");
  record.wall_s = outcome->wall_s;
  record.status = outcome->status;
  record.message = outcome->message;
  if (outcome->status == RunStatus::kError) return record;
  std::error_code error;
  if (verify ? !RunIsComplete(dir, ResolvedYaml(StudyRunScenario(scenarios, study, run)))
             : !fs::is_regular_file(dir + "/summary.json", error)) {
    return ErrorRecord(record, "left no result of this study (" + dir +
                                   " holds another scenario.resolved.yaml, or no summary.json)");
  }
  try {
    record.figures = ReadSummaryJson(dir + "/summary.json").runs.at(0).figures;
  } catch (const ResultsError& e) {
    return ErrorRecord(record, e.what());
  }
  return record;
}

ResultsTable AssembleResults(const Study& study, std::vector<RunRecord> records,
                             const std::string& root) {
  ResultsTable table;
  table.path = root + "/results.csv";
  table.name = study.name;
  table.varied_keys = VariedColumns(study);
  for (const std::string& figure : study.figures) {
    if (figure != "wall_s") table.figure_names.push_back(figure);
  }
  if (study.all_figures) {
    std::set<std::string> known(table.figure_names.begin(), table.figure_names.end());
    known.insert("wall_s");
    for (const RunRecord& record : records) {
      for (const NamedFigure& f : record.figures) {
        if (known.insert(f.name).second) table.figure_names.push_back(f.name);
      }
    }
  }
  table.runs = std::move(records);
  return table;
}

ResultsTable CollectResults(const Study& study, const StudyScenarios& scenarios,
                            const std::vector<StudyRun>& runs,
                            const std::vector<CheckedRun>& checked, const std::string& root) {
  std::vector<RunRecord> records;
  records.reserve(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    records.push_back(CollectRun(study, scenarios, runs[i], checked.at(i), root));
  }
  return AssembleResults(study, std::move(records), root);
}

std::string ResultsJsonText(const ResultsTable& table) {
  JsonWriter json(2);
  json.BeginObject();
  json.Key("study").String(table.name);
  json.Key("runs").BeginArray();
  for (const RunRecord& run : table.runs) {
    json.BeginObject();
    json.Key("id").String(run.id);
    json.Key("scenario").String(run.scenario);
    if (run.seed.empty()) {
      json.Key("seed").Null();
    } else {
      json.Key("seed").Number(std::stod(run.seed));
    }
    json.Key("varied").BeginObject();
    for (std::size_t k = 0; k < table.varied_keys.size(); ++k) {
      json.Key(table.varied_keys[k]).String(run.varied.at(k));
    }
    json.EndObject();
    json.Key("status").String(RunStatusName(run.status));
    json.Key("message").String(run.message);
    json.Key("figures").BeginObject();
    for (const std::string& name : table.figure_names) {
      const NamedFigure* f = run.Find(name);
      json.Key(name);
      if (f != nullptr && f->value) {
        json.Number(*f->value);
      } else {
        json.Null();
      }
    }
    json.EndObject();
    json.Key("wall_s");
    if (run.wall_s) {
      json.Number(*run.wall_s);
    } else {
      json.Null();
    }
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  return json.str() + "\n";
}

void WriteResults(const ResultsTable& table, const std::string& root) {
  CreateDirectories(root);
  WriteFileAtomically(root + "/results.csv", ResultsCsvText(table));
  WriteFileAtomically(root + "/results.json", ResultsJsonText(table));
}

int ResultsExitCode(const ResultsTable& table) {
  int code = kExitOk;
  for (const RunRecord& run : table.runs) {
    if (run.status == RunStatus::kFailed) code = std::max<int>(code, kExitExpectationFailed);
    if (run.status == RunStatus::kError) code = std::max<int>(code, kExitDeviceError);
  }
  return code;
}

}  // namespace teleop::app
