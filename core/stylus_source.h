#pragma once
/// Where stylus samples come from: a recorded trace, a synthetic trace, the operator-hand model, a
/// UDP stream or the Touch itself. Read-only (the ros2_control "sensor" kind); a device that also
/// renders force is a HapticDevice (core/haptics/haptic_device.h).

#include "core/io_types.h"

namespace teleop {

class StylusSource {
 public:
  StylusSource(const StylusSource&) = delete;
  StylusSource& operator=(const StylusSource&) = delete;
  virtual ~StylusSource() = default;

  /// The sample for time t_s [s]. Returns false (and out->valid = false) if there is none, e.g.
  /// a trace that has ended or a device that stopped answering. RT-safe.
  virtual bool Read(double t_s, StylusSample* out) noexcept = 0;

 protected:
  StylusSource() = default;
};

}  // namespace teleop
