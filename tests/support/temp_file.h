#pragma once
/// Test input files: `text` written to `name` in the test's temporary directory.

#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace teleop::testing {

/// Returns the path of the written file.
inline std::string WriteTempFile(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

}  // namespace teleop::testing
