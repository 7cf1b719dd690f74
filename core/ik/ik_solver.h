#pragma once
/// IkSolver: one inverse-kinematics step of the teleoperation pipeline. Given the present joint
/// angles and where the end effector E should be, it returns the joint goal for the next command.
/// ResolvedRateIk (damped least squares) implements it; SeikoIk (a QP with the equilibrium of the
/// contact) will too.
///
/// Conventions (frame names: README.md, Conventions): poses and twists are those of E in the robot
/// base B; twists are [v; ω] with v the velocity of E's origin and ω the angular velocity, both
/// expressed in B.

#include "core/status.h"
#include "core/types.h"

namespace teleop {

/// One IK request. A plain struct: solvers that need more (the contact state for SEIKO) get more
/// fields here, and solvers that do not use a field ignore it.
struct IkProblem {
  /// Time until the next request [s], > 0: the step covers q̇·dt_s.
  double dt_s{0.0};
  /// Present (measured) joint angles [rad].
  JointVector q{JointVector::Zero()};
  /// Target pose of E in B; its rotation must be orthonormal.
  Eigen::Isometry3d X_BE_target{Eigen::Isometry3d::Identity()};
  /// Feed-forward twist ν* = [v; ω] of the target, in B [m/s, rad/s] (zero for a still target).
  Vector6d V_BE_feedforward{Vector6d::Zero()};
  /// Track the position of E only: the rotation of X_BE_target and ω of ν* are ignored.
  bool position_only{false};
  /// Take the error e on X_BE_measured (the arm's measured end effector) instead of FK(q). The
  /// step still starts from q, so integrating q this way closes the loop on the real arm and
  /// removes its sag and lag (integral action); with the default the IK converges on its model.
  bool error_from_measured{false};
  Eigen::Isometry3d X_BE_measured{Eigen::Isometry3d::Identity()};
};

class IkSolver {
 public:
  virtual ~IkSolver() = default;

  /// Writes the joint goal [rad] for `problem` to *q_goal. Real-time safe: no allocation, no
  /// throw. On rejected input (StatusCode::kNonFiniteInput, kFailed) *q_goal holds the present
  /// joints (projected into the joint range by a solver that enforces one), or is left untouched
  /// when those are not finite themselves.
  virtual Status Solve(const IkProblem& problem, JointVector* q_goal) noexcept = 0;
};

}  // namespace teleop
