// libFuzzer driver for the --set override parser (ApplyOverride in app/scenario/yaml_fields.h,
// applied by LoadScenarioText in app/scenario/scenario_loader.h). An input is a shipped scenario's
// index (the first byte, modulo their number) and up to 8 assignments "dotted.key=value", one a
// line, applied as `teleop run <scenario> --set a --set b ...` applies them. The scenario loads,
// or fails with a ScenarioError that names its source: "--set <the assignment's key>...", or a
// position in the scenario file "file:line:column: " (a key of the file that no longer fits), or
// "file: key: " (a key left at its default). Anything else escaping aborts the fuzzer, as does a
// crash, a sanitizer report or a hang (-timeout). A scenario that loads is written as
// ResolvedYaml, which must load again (without overrides) to the same text.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/scenario/scenario_loader.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using teleop::app::ScenarioError;
using teleop::app::SourcedOverride;
namespace fuzz = teleop::app::fuzz;

struct Shipped {
  std::string path, text;
};

// scenarios/*.yaml: read once, in name order
const std::vector<Shipped>& ShippedScenarios() {
  static const std::vector<Shipped> scenarios = [] {
    std::vector<std::string> paths;
    for (const auto& entry : std::filesystem::directory_iterator(TELEOP_SOURCE_DIR "/scenarios")) {
      if (entry.path().extension() == ".yaml") paths.push_back(entry.path().string());
    }
    std::sort(paths.begin(), paths.end());
    std::vector<Shipped> out;
    for (const std::string& p : paths) out.push_back({p, teleop::app::ReadScenarioFile(p)});
    if (out.empty()) fuzz::Finding("no scenarios in " TELEOP_SOURCE_DIR "/scenarios");
    return out;
  }();
  return scenarios;
}

void CheckError(const std::string& message, const Shipped& scenario,
                const std::vector<SourcedOverride>& overrides) {
  if (message.rfind("--set ", 0) == 0) {
    for (const SourcedOverride& o : overrides) {
      // as messages print it: a control character as \xNN (app/scenario/yaml_fields.cc)
      std::string key;
      for (const char c : o.assignment.substr(0, o.assignment.find('='))) {
        const auto u = static_cast<unsigned char>(c);
        char hex[8];
        std::snprintf(hex, sizeof(hex), "\\x%02X", u);
        key += u < 0x20 || u == 0x7F ? std::string(hex) : std::string(1, c);
      }
      if (message.compare(6, key.size(), key) == 0) return;
      // or a section on the key's path ("--set a.b: unknown key" for a.b.c=1)
      for (std::size_t dot = key.find('.'); dot != std::string::npos;
           dot = key.find('.', dot + 1)) {
        if (message.compare(6, dot, key, 0, dot) == 0 && message.compare(6 + dot, 2, ": ") == 0) {
          return;
        }
      }
    }
    fuzz::Finding("a --set error that names none of the overrides", message);
  }
  if (fuzz::CheckPosition(message, scenario.path, scenario.text, /*column=*/true)) return;
  if (fuzz::StartsWithDottedKey(message, scenario.path.size() + 2)) return;
  fuzz::Finding("an error without a line that names no key", message);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::vector<Shipped>& shipped = ShippedScenarios();
  const Shipped& scenario = shipped[data[0] % shipped.size()];
  std::vector<SourcedOverride> overrides;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  for (std::size_t start = 0; start < text.size() && overrides.size() < 8;) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    overrides.push_back({text.substr(start, end - start), "--set "});
    start = end + 1;
  }
  std::string resolved;
  try {
    resolved = teleop::app::ResolvedYaml(
        teleop::app::LoadScenarioText(scenario.path, scenario.text, overrides));
  } catch (const ScenarioError& e) {
    CheckError(e.what(), scenario, overrides);
    return 0;
  }
  std::string again;
  try {
    again = teleop::app::ResolvedYaml(teleop::app::LoadScenarioText(scenario.path, resolved, {}));
  } catch (const ScenarioError& e) {
    fuzz::Finding("the resolved scenario does not load again:\n" + resolved, e.what());
  }
  if (again != resolved) {
    fuzz::Finding("the resolved scenario loads to another one:\n" + resolved + "\n---\n" + again);
  }
  return 0;
}
