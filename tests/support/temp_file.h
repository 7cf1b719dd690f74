#pragma once
/// Test input files: `text` written to `name` in a directory of the running test's own (ctest runs
/// tests in parallel processes, so two tests writing "bad.yaml" must not share one file).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace teleop::testing {

/// The running test's own directory, <gtest TempDir>/teleop/<suite>.<test>, created if missing.
inline std::string TestTempDir() {
  std::string dir = ::testing::TempDir() + "/teleop";
  if (const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info()) {
    dir += std::string("/") + test->test_suite_name() + "." + test->name();
  }
  for (char& c : dir) {
    if (c == '<' || c == '>' || c == ' ') c = '_';  // typed and parameterised test names
  }
  std::filesystem::create_directories(dir);
  return dir;
}

/// Returns the path of the written file: TestTempDir()/<name>.
inline std::string WriteTempFile(const std::string& name, const std::string& text) {
  const std::string path = TestTempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// The whole file at `path` ("" if it cannot be read).
inline std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace teleop::testing
