#include "core/haptics/haptic_device_spec.h"

namespace teleop {

std::string HapticDeviceSpec::Validate() const {
  if (!(max_force_n > 0.0 && max_force_n <= 100.0)) return "max_force_n must be in (0, 100] N";
  if (!(max_continuous_force_n > 0.0 && max_continuous_force_n <= max_force_n)) {
    return "max_continuous_force_n must be in (0, max_force_n] N";
  }
  if (!(max_stiffness_n_per_m > 0.0 && max_stiffness_n_per_m <= 1e5)) {
    return "max_stiffness_n_per_m must be in (0, 1e5] N/m";
  }
  for (int i = 0; i < 3; ++i) {
    if (!(workspace_m[i] > 0.0 && workspace_m[i] <= 10.0)) {
      return "workspace_m entries must be in (0, 10] m";
    }
  }
  if (!(servo_rate_hz > 0.0 && servo_rate_hz <= 1e5)) return "servo_rate_hz must be in (0, 1e5] Hz";
  return {};
}

}  // namespace teleop
