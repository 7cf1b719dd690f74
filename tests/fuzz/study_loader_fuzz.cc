// libFuzzer driver for the study file loader (app/study/study_loader.h): every input is written as
// a study file in a scratch folder laid out like scenarios/ (the shipped scenarios linked one
// level up, so "../box_press.yaml" resolves as in the shipped studies) and loaded. It loads, or
// fails with a StudyError or ScenarioError whose message starts "file:line:column: " at a line of
// the input, or is one of the two errors about the whole file ("file: expected a study: ...",
// "file: scenarios: expected the scenario files ..."). Any other exception aborts the fuzzer, as
// does a crash, a sanitizer report or a hang (-timeout).
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "app/scenario/yaml_fields.h"
#include "app/study/study_loader.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

namespace fs = std::filesystem;
namespace fuzz = teleop::app::fuzz;

// <scratch>/studies/fuzz_study.yaml, with <scratch>/<scenario>.yaml linked to scenarios/
const std::string& StudyPath() {
  static const std::string path = [] {
    const fs::path dir = fuzz::ScratchDir();
    fs::create_directories(dir / "studies");
    for (const auto& entry : fs::directory_iterator(TELEOP_SOURCE_DIR "/scenarios")) {
      if (entry.path().extension() == ".yaml") {
        fs::create_symlink(entry.path(), dir / entry.path().filename());
      }
    }
    return (dir / "studies" / "fuzz_study.yaml").string();
  }();
  return path;
}

void CheckError(const std::string& message, const std::string& path, const std::string& text) {
  if (fuzz::CheckPosition(message, path, text, /*column=*/true)) return;
  const std::string rest = message.substr(path.size() + 2);
  if (rest.rfind("expected a study: ", 0) == 0) return;
  if (rest.rfind("scenarios: expected the scenario files", 0) == 0) return;
  fuzz::Finding("a study error without a line", message);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = StudyPath();
  fuzz::WriteBytes(path, data, size);
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const teleop::app::Study study = teleop::app::LoadStudy(path);
    if (study.scenarios.empty() || study.figures.empty()) {
      fuzz::Finding("a study without scenarios or figures loaded");
    }
    if (!teleop::app::IsStudyFile(path)) fuzz::Finding("a study loaded, IsStudyFile says no");
  } catch (const teleop::app::StudyError& e) {
    CheckError(e.what(), path, text);
  } catch (const teleop::app::ScenarioError& e) {
    CheckError(e.what(), path, text);
  }
  return 0;
}
