#pragma once
/// Plain data passed between the pipeline stages and the backends. No behaviour, no allocation.

#include <Eigen/Geometry>

#include "core/types.h"

namespace teleop {

/// One servo command for the arm group: a Sync Write of the goal positions together with the
/// time-based profile (Profile Velocity = moving_time, Profile Acceleration = accel_time, in ms:
/// core/command/time_profile.h).
struct JointCommand {
  double t_s{0.0};                          ///< when the command was issued [s]
  JointVector q_goal{JointVector::Zero()};  ///< goal positions [rad], within the joint limits
  double moving_time_s{0.0};                ///< total move time t3 [s]; 0 = step
  double accel_time_s{0.0};                 ///< acceleration time t1 [s], ≤ moving_time_s/2
  bool issued{false};  ///< true only on the tick that issues it; otherwise this is the last one
};

/// One reading of the master device (stylus), in the device frame D.
struct StylusSample {
  double t_s{0.0};                                     ///< when it was measured [s]
  Eigen::Vector3d p_DS{Eigen::Vector3d::Zero()};       ///< stylus tip (gimbal centre) [m]
  Eigen::Matrix3d R_DS{Eigen::Matrix3d::Identity()};   ///< stylus orientation
  Eigen::Vector3d theta_rad{Eigen::Vector3d::Zero()};  ///< actuated joint angles, if known
  bool has_joint_angles{false};
  /// Stylus velocity [m/s] when the source knows it exactly (a synthetic trace); the pipeline then
  /// uses it instead of differentiating the position.
  Eigen::Vector3d v_DS{Eigen::Vector3d::Zero()};
  bool has_velocity{false};
  bool clutch{false};   ///< button 1 held: indexing clutch (the target stays put)
  bool button2{false};  ///< button 2, passed through
  bool valid{false};    ///< false when the source had no sample (device lost, trace ended)
};

/// The arm as measured, in the robot base frame B.
struct RobotState {
  double t_s{0.0};
  JointVector q{JointVector::Zero()};                     ///< joint positions [rad]
  JointVector qdot{JointVector::Zero()};                  ///< joint velocities [rad/s]
  JointVector effort{JointVector::Zero()};                ///< joint torques the servos apply [N·m]
  Eigen::Isometry3d X_BE{Eigen::Isometry3d::Identity()};  ///< measured end effector
  /// Force on the robot from the environment (the box), summed [N]; zero where not measured.
  Eigen::Vector3d f_contact_B{Eigen::Vector3d::Zero()};
  bool in_contact{false};
  bool valid{false};
};

}  // namespace teleop
