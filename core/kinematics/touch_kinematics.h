#pragma once
/// Position kinematics of the Geomagic Touch (Phantom Omni) stylus: the closed-form forward
/// kinematics of its three actuated joints, their 3×3 Jacobian, and the motor torques that
/// render a force at the tip ("Jacobian transpose" actuation).
///
/// Frame D is the OpenHaptics device frame (+X to the user's right, +Y up, +Z toward the user),
/// with its origin at the gimbal centre when all three joint angles are zero. Joint angles are the
/// HD joint angles: θ1 base (about +Y), θ2 shoulder, θ3 elbow measured against the horizontal.
///   x = −(l1·cos θ2 + l2·sin θ3)·sin θ1
///   y =   l1·sin θ2 − l2·cos θ3 + l2
///   z =  (l1·cos θ2 + l2·sin θ3)·cos θ1 − l1
/// All functions are pure, allocate nothing and are RT-safe.

#include <Eigen/Core>
#include <string>

namespace teleop {

struct TouchKinematicsParams {
  double upper_arm_m{0.134};   ///< shoulder → elbow (Touch URDF)
  double lower_arm_m{0.1325};  ///< elbow → gimbal centre (Touch URDF)
  /// Empty if valid, otherwise what is wrong.
  std::string Validate() const;
};

class TouchKinematics {
 public:
  /// Requires params.Validate() to be empty; throws std::invalid_argument otherwise.
  explicit TouchKinematics(const TouchKinematicsParams& params = {});

  /// p_DS(θ): stylus gimbal centre in D [m].
  Eigen::Vector3d Forward(const Eigen::Vector3d& theta_rad) const;
  /// ∂p_DS/∂θ [m/rad].
  Eigen::Matrix3d Jacobian(const Eigen::Vector3d& theta_rad) const;
  /// τ = Jᵀ·f_D: joint torques [N·m] that make the device push on the hand with force f_D [N].
  Eigen::Vector3d MotorTorques(const Eigen::Vector3d& theta_rad, const Eigen::Vector3d& f_D) const;

  const TouchKinematicsParams& params() const { return params_; }

 private:
  TouchKinematicsParams params_;
};

}  // namespace teleop
