#pragma once
/// Captures every MuJoCo warning and error message raised while the guard lives, so that tests can
/// fail on any of them (MuJoCo 2.2.2 reports through the global mju_user_warning/mju_user_error
/// pointers; the guard restores the previous handlers when it goes out of scope). A MuJoCo error
/// is turned into a C++ exception so the test fails instead of the process exiting.

#include <mujoco/mujoco.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace teleop::testing {

struct MujocoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class MujocoWarningGuard {
 public:
  MujocoWarningGuard();
  ~MujocoWarningGuard();
  MujocoWarningGuard(const MujocoWarningGuard&) = delete;
  MujocoWarningGuard& operator=(const MujocoWarningGuard&) = delete;

  /// Messages received so far, plus one entry per warning counter set in `data` (if given).
  std::vector<std::string> Warnings(const mjData* data = nullptr) const;

 private:
  void (*previous_warning_)(const char*);
  void (*previous_error_)(const char*);
};

}  // namespace teleop::testing
