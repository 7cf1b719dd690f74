#pragma once
/// Loading, checking and writing scenarios (the only code besides yaml_fields that sees YAML).
///
/// Every key of the file is known, typed and range-checked where it stands; unknown keys, wrong
/// types, values out of range, missing files and inconsistent settings are rejected with
/// "file:line:column: key: what was expected" before anything runs or is written. Relative file
/// paths in a scenario are relative to the scenario file's directory.

#include <string>
#include <vector>

#include "app/scenario/scenario.h"
#include "app/scenario/yaml_fields.h"

namespace teleop::app {

/// Loads `path` and applies `overrides` ("dotted.key=value", the command line's --set) on top.
/// Throws ScenarioError. Rejected besides bad values: an empty file (or only comments), a key
/// twice in one map ("set twice (lines 3 and 5)"), and a variant whose entries fail the full
/// check, set name, expect or variants, or change robot.backend or master.source (a simulated
/// scenario never re-runs itself on the real arm). Each variant comes back loaded
/// (Variant::scenario). Paths come back absolute. What the files themselves contain (MJCF,
/// URDF, trace) is checked by CheckScenarioInputs (app/run/scenario_inputs_check.h).
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// The text of the scenario file `path`. Throws ScenarioError if it cannot be read.
std::string ReadScenarioFile(const std::string& path);

/// An override with its source: what messages about the key it sets start with ("--set ",
/// "study.yaml:4:9: ").
struct SourcedOverride {
  std::string assignment;  ///< "dotted.key=value"
  std::string prefix;
};

/// LoadScenario of `text`, already read from `path` (a study loads each file once for many runs),
/// each override's errors naming its own source. LoadScenario(path, overrides) is exactly
/// LoadScenarioText(path, ReadScenarioFile(path), {{o, "--set "}...}); Scenario::overrides holds
/// the assignments either way.
Scenario LoadScenarioText(const std::string& path, const std::string& text,
                          const std::vector<SourcedOverride>& overrides);

/// The error for `key` of a loaded scenario: "<where it was set>: <key>: <message>", where is
/// the key's line and column in the file, "--set" or a variant's entry (or, for a key left at its
/// default, the position of its section or the file).
ScenarioError KeyError(const Scenario& scenario, const std::string& key,
                       const std::string& message);

/// The scenario with every value actually used, as YAML (scenario.resolved.yaml): self-contained,
/// every file path absolute, so it re-runs to the same log from any directory. Loading it again
/// gives the same Scenario.
std::string ResolvedYaml(const Scenario& scenario);

/// The summary figures an `expect:` block may name.
const std::vector<std::string>& KnownMetrics();

}  // namespace teleop::app
