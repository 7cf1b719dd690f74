#pragma once
/// A stylus that also renders force (the ros2_control "actuator" kind next to StylusSource's
/// "sensor"): the Touch, a UDP peer, or the simulated stylus with its operator-hand model.

#include "core/haptics/haptic_device_spec.h"
#include "core/stylus_source.h"

namespace teleop {

class HapticDevice : public StylusSource {
 public:
  /// Renders f_D [N] (device frame D, the force on the operator's hand) from t_s on. Callers keep
  /// |f_D| ≤ spec().max_force_n; implementations clamp again and turn non-finite input into zero.
  /// RT-safe.
  virtual void WriteForce(double t_s, const Eigen::Vector3d& f_D) noexcept = 0;
  virtual HapticDeviceSpec spec() const = 0;
};

}  // namespace teleop
