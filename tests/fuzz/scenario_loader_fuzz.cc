// libFuzzer driver for the scenario loader (app/scenario/scenario_loader.h): every input is the
// text of a scenario file. It loads to a Scenario, or fails with a ScenarioError whose message
// starts where the header says: "file:line:column: key: ..." at a line of the input, or, for the
// two errors that have no line, "file: the file is empty..." or "file: key: ..." (a key left at
// its default, in a section the file does not have). Any other exception escapes and aborts the
// fuzzer (a finding), as does a crash, a sanitizer report or a hang (-timeout).
// A scenario that loads is written as ResolvedYaml, which must load again to the same text (the
// header: "Loading it again gives the same Scenario").
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/scenario/scenario_loader.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using teleop::app::ScenarioError;
namespace fuzz = teleop::app::fuzz;

// a file in the shipped scenarios' folder, which is never written: relative paths in the input
// (traces/press_demo.csv) resolve as they do for the shipped scenarios
const std::string kPath = TELEOP_SOURCE_DIR "/scenarios/fuzz_input.yaml";

void CheckError(const std::string& message, const std::string& text) {
  if (fuzz::CheckPosition(message, kPath, text, /*column=*/true)) return;
  const std::size_t at = kPath.size() + 2;
  if (message.compare(at, 17, "the file is empty") == 0) return;
  if (fuzz::StartsWithDottedKey(message, at)) return;
  fuzz::Finding("a scenario error without a line that names no key", message);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string resolved;
  try {
    resolved = teleop::app::ResolvedYaml(teleop::app::LoadScenarioText(kPath, text, {}));
  } catch (const ScenarioError& e) {
    CheckError(e.what(), text);
    return 0;
  }
  std::string again;
  try {
    again = teleop::app::ResolvedYaml(teleop::app::LoadScenarioText(kPath, resolved, {}));
  } catch (const ScenarioError& e) {
    fuzz::Finding("the resolved scenario does not load again:\n" + resolved, e.what());
  }
  if (again != resolved) {
    fuzz::Finding("the resolved scenario loads to another one:\n" + resolved + "\n---\n" + again);
  }
  return 0;
}
