#pragma once
/// The CLI11 check of a path option: given as "" it would silently mean "the default".

#include <string>

namespace teleop::app {

/// "" for a path, else what was expected (CLI11 reports it as the option's error).
inline std::string NotEmptyPath(const std::string& value) {
  return value.empty() ? "expected a path, got an empty string" : "";
}

}  // namespace teleop::app
