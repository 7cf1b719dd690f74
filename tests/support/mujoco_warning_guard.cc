#include "tests/support/mujoco_warning_guard.h"

namespace teleop::testing {
namespace {

// MuJoCo's hooks are plain function pointers, so the captured text needs static storage.
std::vector<std::string>& Captured() {
  static std::vector<std::string> messages;
  return messages;
}

void CaptureWarning(const char* message) { Captured().push_back(message); }
void ThrowError(const char* message) { throw MujocoError(message); }

}  // namespace

MujocoWarningGuard::MujocoWarningGuard()
    : previous_warning_(mju_user_warning), previous_error_(mju_user_error) {
  Captured().clear();
  mju_user_warning = CaptureWarning;
  mju_user_error = ThrowError;
}

MujocoWarningGuard::~MujocoWarningGuard() {
  mju_user_warning = previous_warning_;
  mju_user_error = previous_error_;
}

std::vector<std::string> MujocoWarningGuard::Warnings(const mjData* data) const {
  std::vector<std::string> all = Captured();
  if (data != nullptr) {
    for (int i = 0; i < mjNWARNING; ++i) {
      if (data->warning[i].number > 0) {
        all.push_back("mjData warning counter " + std::to_string(i) + " = " +
                      std::to_string(data->warning[i].number));
      }
    }
  }
  return all;
}

}  // namespace teleop::testing
