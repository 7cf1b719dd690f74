#pragma once
/// SerialChain: the kinematic (and mass) description of an open chain of six revolute joints,
/// from the robot base frame B to a tip frame E, with forward kinematics and the geometric
/// Jacobian.
///
/// The chain is immutable after construction; FK and Jacobian are const, allocate nothing on the
/// heap, and are safe to call from the real-time path.
///
/// Convention of the Jacobian: J(q) is 6×6 with rows [v; ω] expressed in B, the reference point
/// of v being the tip origin p_BE, so that [v_BE; ω_BE] = J(q)·q̇ (the same as KDL's
/// ChainJntToJacSolver and MuJoCo's mj_jacSite on the tip site).

#include <array>
#include <string>

#include "core/types.h"

namespace teleop {

/// One revolute joint and the rigid body it moves, up to the next joint.
struct RevoluteJoint {
  std::string name;
  /// Pose of the joint frame J in the previous joint's frame (or in B for the first joint), at
  /// zero joint angle. Fixed (welded) links in between are already folded in.
  Eigen::Isometry3d X_PJ{Eigen::Isometry3d::Identity()};
  /// Unit rotation axis in J.
  Eigen::Vector3d axis_J{Eigen::Vector3d::UnitZ()};
  double lower_rad{0.0};
  double upper_rad{0.0};
  double velocity_limit_rad_per_s{0.0};
  double effort_limit_n_m{0.0};
  /// Mass of everything rigidly attached to this joint's body, up to the next joint [kg], and
  /// its centre of mass in J [m]. Used for gravity torques.
  double mass_kg{0.0};
  Eigen::Vector3d p_JC{Eigen::Vector3d::Zero()};
};

/// Forward kinematics of every joint frame, the by-product of one FK pass (world = B).
struct ChainFrames {
  std::array<Eigen::Isometry3d, kNumArmJoints> X_BJ;  ///< joint frames at q
  Eigen::Isometry3d X_BE;                             ///< tip frame at q
};

class SerialChain {
 public:
  /// `joints` from base to tip; `X_LE` is the pose of the tip frame E in the last joint's frame.
  /// Throws std::invalid_argument if an axis is not a unit vector or a limit pair is reversed.
  SerialChain(std::array<RevoluteJoint, kNumArmJoints> joints, const Eigen::Isometry3d& X_LE,
              std::string base_frame, std::string tip_frame);

  /// X_BE(q): the tip pose in the base frame.
  Eigen::Isometry3d Forward(const JointVector& q) const;

  /// The geometric Jacobian at q (see the file comment for the convention).
  Jacobian6d Jacobian(const JointVector& q) const;

  /// One pass that yields both the tip pose and the Jacobian (cheaper than the two calls).
  void ForwardAndJacobian(const JointVector& q, Eigen::Isometry3d* X_BE, Jacobian6d* J) const;

  /// All joint frames and the tip; the building block for gravity and contact derivatives.
  void ComputeFrames(const JointVector& q, ChainFrames* frames) const;
  /// The geometric Jacobian from frames already computed at q (no FK pass of its own).
  Jacobian6d Jacobian(const ChainFrames& frames) const;

  const std::array<RevoluteJoint, kNumArmJoints>& joints() const { return joints_; }
  const RevoluteJoint& joint(int i) const { return joints_[i]; }
  const Eigen::Isometry3d& X_LE() const { return X_LE_; }
  const std::string& base_frame() const { return base_frame_; }
  const std::string& tip_frame() const { return tip_frame_; }
  const JointVector& lower_limits() const { return lower_rad_; }
  const JointVector& upper_limits() const { return upper_rad_; }
  const JointVector& velocity_limits() const { return velocity_limit_rad_per_s_; }
  const JointVector& effort_limits() const { return effort_limit_n_m_; }
  /// True if every q_i is within [lower_i, upper_i].
  bool WithinLimits(const JointVector& q) const;

 private:
  enum class AxisKind { kX, kY, kZ, kGeneral };
  std::array<RevoluteJoint, kNumArmJoints> joints_;
  std::array<AxisKind, kNumArmJoints> axis_kind_;
  std::array<bool, kNumArmJoints> offset_rotation_is_identity_;
  Eigen::Isometry3d X_LE_;
  std::string base_frame_;
  std::string tip_frame_;
  JointVector lower_rad_, upper_rad_, velocity_limit_rad_per_s_, effort_limit_n_m_;
};

}  // namespace teleop
