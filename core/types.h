#pragma once
/// Fixed-size types shared by every core module.
///
/// Frame notation (used in every name in this project):
///   X_AB  pose of frame B measured in frame A (Eigen::Isometry3d)
///   p_AB  position of B's origin in A;  R_AB  orientation of B in A
///   a trailing _D, _B, ... names the frame a vector is expressed in.
/// Frames: B robot base (base_link), E end effector (ee_gripper_link), D haptic device base,
/// S stylus tip. Units are SI throughout (m, rad, N, N·m, s).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace teleop {

/// The six arm joints in the order waist, shoulder, elbow, forearm_roll, wrist_angle,
/// wrist_rotate [rad, rad/s, or N·m depending on use].
inline constexpr int kNumArmJoints = 6;
using JointVector = Eigen::Matrix<double, kNumArmJoints, 1>;
using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
/// A geometric Jacobian: rows [v; ω], columns one per arm joint.
using Jacobian6d = Eigen::Matrix<double, 6, kNumArmJoints>;

}  // namespace teleop
