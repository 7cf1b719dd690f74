#pragma once
/// FrameMapping: from the stylus pose in the device frame D to the end-effector target in the robot
/// base frame B, and forces back.
///
///   p_BE_target = R_BD·(S·p_DS) + p_BD + Δ            (P_robot = R·(S·P_stylus) + T)
///
/// R_BD is the rotation from device to robot axes (a named preset or an explicit matrix), S the
/// motion scale (robot metres per stylus metre), p_BD the offset T, and Δ the clutch offset. While
/// the clutch is held the target stays where it was; when it is released Δ is re-computed so the
/// target continues from there without a jump (indexing). The target is then clamped into an
/// axis-aligned workspace box in B. Orientation is either fixed (the anchored target orientation)
/// or mapped relatively: stylus rotations since engagement, expressed in B, are applied to the
/// anchored orientation. Forces go back as f_D = R_BDᵀ·f_B / S_F.
///
/// Map() is noexcept, allocation-free and RT-safe; non-finite input holds the last target.

#include <string>

#include "core/status.h"
#include "core/types.h"

namespace teleop {

/// Named device-to-robot rotations (mapping.rotation in a scenario). kTouchToRobot: OpenHaptics
/// device axes (+X right, +Y up, +Z toward the user) into the robot's (+X forward, +Y left, +Z up)
/// for an operator standing behind the arm and looking the same way: robot X = −Z_D, Y = −X_D,
/// Z = +Y_D. kIdentity maps axes 1:1.
enum class RotationPresetKind { kTouchToRobot, kIdentity };
/// R_BD of a preset.
Eigen::Matrix3d RotationPreset(RotationPresetKind kind);

struct FrameMappingParams {
  double scale{2.0};  ///< S, robot m per stylus m
  Eigen::Matrix3d R_BD{RotationPreset(RotationPresetKind::kTouchToRobot)};
  Eigen::Vector3d p_BD_m{0.30, 0.0, 0.20};  ///< T: where the device origin maps to [m]
  double force_scale{1.0};                  ///< S_F, robot N per device N
  bool map_orientation{false};              ///< relative orientation mapping
  Eigen::Vector3d workspace_min_m{0.05, -0.55, 0.0};
  Eigen::Vector3d workspace_max_m{0.70, 0.55, 0.70};
  /// Empty if valid; otherwise names the field and what was expected.
  std::string Validate() const;
};

class FrameMapping {
 public:
  /// Throws std::invalid_argument if params.Validate() is not empty. Starts with Δ = 0 and the
  /// identity as anchored orientation.
  explicit FrameMapping(const FrameMappingParams& params);

  /// Re-anchors so that the stylus pose (p_DS, R_DS) maps exactly onto X_BE (Δ and the anchored
  /// orientation are set). Use at start so the first target is where the arm already is.
  void Anchor(const Eigen::Vector3d& p_DS, const Eigen::Matrix3d& R_DS,
              const Eigen::Isometry3d& X_BE) noexcept;

  /// One sample: the target pose X_BE_target. Status kLimited if the workspace clamp acted,
  /// kNonFiniteInput if the sample held NaN/inf (the last target is kept).
  Status Map(const Eigen::Vector3d& p_DS, const Eigen::Matrix3d& R_DS, bool clutch_held,
             Eigen::Isometry3d* X_BE_target) noexcept;

  /// f_D = R_BDᵀ·f_B / S_F: a force in the robot frame expressed for the device.
  Eigen::Vector3d ForceToDevice(const Eigen::Vector3d& f_B) const noexcept;
  /// R_BD·v_D·S: a stylus velocity as the target velocity it commands in B.
  Eigen::Vector3d VelocityToRobot(const Eigen::Vector3d& v_D) const noexcept;

  const FrameMappingParams& params() const { return params_; }
  const Eigen::Vector3d& clutch_offset_m() const { return delta_B_; }
  bool clutch_held() const { return clutched_; }

 private:
  Eigen::Vector3d Unclutched(const Eigen::Vector3d& p_DS) const noexcept;

  FrameMappingParams params_;
  Eigen::Vector3d delta_B_{Eigen::Vector3d::Zero()};
  // orientation anchor: stylus and target orientation at the last (re-)engagement
  Eigen::Matrix3d R_DS_anchor_{Eigen::Matrix3d::Identity()};
  Eigen::Matrix3d R_BE_anchor_{Eigen::Matrix3d::Identity()};
  Eigen::Isometry3d X_BE_last_{Eigen::Isometry3d::Identity()};  // last unclamped target
  Eigen::Isometry3d X_BE_out_{Eigen::Isometry3d::Identity()};   // last returned target
  bool clutched_{false};
  bool has_output_{false};
};

}  // namespace teleop
