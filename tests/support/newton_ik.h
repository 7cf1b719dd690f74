#pragma once
/// A plain Newton–Raphson IK for tests that need a joint configuration for a pose (the
/// Interbotix SDK's IKinSpace idea: pseudo-inverse steps on the geometric Jacobian). Not the
/// product's IK; a fixture to put the arm somewhere.

#include <Eigen/SVD>

#include "core/kinematics/serial_chain.h"

namespace teleop::testing {

/// Solves X_BE(q) = X_target from q_seed; returns false if it does not converge to 1e-10.
inline bool NewtonIk(const SerialChain& chain, const Eigen::Isometry3d& X_target,
                     JointVector q_seed, JointVector* q_out) {
  JointVector q = q_seed;
  for (int iteration = 0; iteration < 100; ++iteration) {
    Eigen::Isometry3d X;
    Jacobian6d J;
    chain.ForwardAndJacobian(q, &X, &J);
    Vector6d e;
    e.head<3>() = X_target.translation() - X.translation();
    const Eigen::AngleAxisd error(X_target.linear() * X.linear().transpose());
    e.tail<3>() = error.angle() * error.axis();
    if (e.norm() < 1e-10) {
      *q_out = q;
      return chain.WithinLimits(q);
    }
    q += J.jacobiSvd(Eigen::ComputeFullU | Eigen::ComputeFullV).solve(e);
  }
  return false;
}

/// The gripper pointing straight down (+X of ee_gripper_link along −Z of B) at p_BE.
inline Eigen::Isometry3d ToolDownAt(const Eigen::Vector3d& p_BE) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X.translation() = p_BE;
  return X;
}

}  // namespace teleop::testing
