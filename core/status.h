#pragma once
/// The outcome of one real-time call (a filter update, an IK step, a coupling force): a code and
/// a static description. Cheap to copy, never allocates; stages report it instead of throwing.

#include <cstdint>

namespace teleop {

enum class StatusCode : std::uint8_t {
  kOk = 0,
  kNonFiniteInput,  ///< the input held NaN or inf; it was rejected and the last good output kept
  kStaleInput,      ///< the input is too old; the stage fell back to its safe output
  kLimited,         ///< the output was clamped or saturated to stay within its limits
  kNearSingular,    ///< damping was active (IK near a singularity)
  kFailed,          ///< no output could be produced; the previous output is kept
};

struct Status {
  StatusCode code{StatusCode::kOk};
  const char* detail{""};  ///< a string literal; never owned

  bool ok() const { return code == StatusCode::kOk; }
  static Status Ok() { return {}; }
};

/// A short name for logs: "ok", "non_finite_input", ...
inline const char* ToString(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return "ok";
    case StatusCode::kNonFiniteInput:
      return "non_finite_input";
    case StatusCode::kStaleInput:
      return "stale_input";
    case StatusCode::kLimited:
      return "limited";
    case StatusCode::kNearSingular:
      return "near_singular";
    case StatusCode::kFailed:
      return "failed";
  }
  return "unknown";
}

}  // namespace teleop
