#pragma once
/// Where each value of a loaded scenario came from, so that a check made after loading (a joint
/// limit of the URDF, a row of the recorded trace) still points at the line that set it.

#include <map>
#include <string>

namespace teleop::app {

/// The source of one key's value, as the start of a message about it.
struct KeyOrigin {
  /// Precedes the dotted key in a message: "f.yaml:3:5: " (a line of the file), "--set " (the
  /// command line) or "f.yaml:9:12: variant 'slow': " (an entry of a variant's set).
  std::string prefix;
  bool overridden{false};  ///< set by --set or a variant, not by the file's own text
};

/// Dotted key ("haptics.deadband_m") → where its value was set. Keys left at their default are
/// absent.
using KeyOrigins = std::map<std::string, KeyOrigin>;

}  // namespace teleop::app
