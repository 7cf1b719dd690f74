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
/// Throws ScenarioError.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// The scenario with every value actually used, as YAML (scenario.resolved.yaml). Loading it
/// again gives the same Scenario.
std::string ResolvedYaml(const Scenario& scenario);

/// The summary figures an `expect:` block may name.
const std::vector<std::string>& KnownMetrics();

}  // namespace teleop::app
