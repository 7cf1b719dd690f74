#pragma once
/// What a haptic master can render: its force and stiffness limits, workspace and servo rate.
///
/// The defaults are the Geomagic Touch (formerly Phantom Omni) data-sheet values (3D Systems,
/// Geomagic Touch specifications). They are recalled, not measured: a real device backend should
/// fill this struct from hdGetDoublev(HD_NOMINAL_MAX_FORCE, HD_NOMINAL_MAX_CONTINUOUS_FORCE,
/// HD_NOMINAL_MAX_STIFFNESS, HD_USABLE_WORKSPACE_DIMENSIONS) at configure time.
/// Workspace axes are those of the device frame D (+X right, +Y up, +Z toward the user).

#include <Eigen/Core>
#include <string>

namespace teleop {

struct HapticDeviceSpec {
  /// Peak force with the arms orthogonal, 3.3 N = 0.75 lbf (data sheet; drivers clamp at 3.3 N).
  double max_force_n{3.3};
  /// Force the motors sustain for 24 h, 0.88 N = 0.2 lbf (data sheet).
  double max_continuous_force_n{0.88};
  /// Stiffness the device renders stably: the weakest axis, Z > 1.02 N/mm (data sheet;
  /// X > 1.26, Y > 2.31 N/mm), rounded down to 1000 N/m.
  double max_stiffness_n_per_m{1000.0};
  /// Force-feedback workspace along X, Y, Z of D: > 160 W × 120 H × 70 D mm (data sheet).
  Eigen::Vector3d workspace_m{0.160, 0.120, 0.070};
  /// Servo loop rate of the OpenHaptics scheduler, 1 kHz (its default; the device reports it as
  /// HD_UPDATE_RATE).
  double servo_rate_hz{1000.0};

  /// Empty if valid, otherwise the field that is wrong and the expected range.
  std::string Validate() const;
};

}  // namespace teleop
