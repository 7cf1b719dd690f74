#include "core/ik/resolved_rate_ik.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/ik/rotation_log.h"

namespace teleop {
namespace {

// false for NaN
bool InClosedRange(double x, double lo, double hi) { return x >= lo && x <= hi; }
bool InHalfOpenRange(double x, double lo, double hi) { return x > lo && x <= hi; }

// ‖x‖ that survives components beyond 1e154, where the squares overflow
double RobustNorm(const Eigen::Vector3d& x) {
  const double norm = x.norm();
  return std::isfinite(norm) ? norm : x.stableNorm();
}

}  // namespace

std::string ResolvedRateIkParams::Validate() const {
  if (!InClosedRange(k_t_per_s, 0.0, 1000.0)) return "k_t_per_s must be in [0, 1000] 1/s";
  if (!InClosedRange(k_r_per_s, 0.0, 1000.0)) return "k_r_per_s must be in [0, 1000] 1/s";
  if (!InHalfOpenRange(max_linear_m_per_s, 0.0, 100.0)) {
    return "max_linear_m_per_s must be in (0, 100] m/s";
  }
  if (!InHalfOpenRange(max_angular_rad_per_s, 0.0, 1000.0)) {
    return "max_angular_rad_per_s must be in (0, 1000] rad/s";
  }
  if (!InHalfOpenRange(damping, 0.0, 10.0)) return "damping must be in (0, 10]";
  if (!InHalfOpenRange(sigma_threshold, 0.0, 10.0)) return "sigma_threshold must be in (0, 10]";
  if (damping_scope != DampingScope::kAllSingularValues &&
      damping_scope != DampingScope::kBelowThreshold) {
    return "damping_scope must be kAllSingularValues or kBelowThreshold";
  }
  if (!InHalfOpenRange(position_weight, 0.0, 1e6)) return "position_weight must be in (0, 1e6]";
  if (!InHalfOpenRange(orientation_weight, 0.0, 1e6)) {
    return "orientation_weight must be in (0, 1e6]";
  }
  return {};
}

ResolvedRateIk::ResolvedRateIk(const SerialChain& chain, const ResolvedRateIkParams& params)
    : chain_(chain), params_(params) {
  if (const std::string error = params_.Validate(); !error.empty()) {
    throw std::invalid_argument("ResolvedRateIkParams: " + error);
  }
  for (const RevoluteJoint& joint : chain_.joints()) {
    const double limit = joint.velocity_limit_rad_per_s;
    if (!(std::isfinite(limit) && limit > 0.0)) {
      throw std::invalid_argument("ResolvedRateIk: joint '" + joint.name +
                                  "' needs a finite, positive velocity limit");
    }
  }
  schedule_.max_damping = params_.damping;
  schedule_.sigma_threshold = params_.sigma_threshold;
  schedule_.scope = params_.damping_scope;
}

template <int R>
bool ResolvedRateIk::TaskVelocity(const Jacobian6d& J, const Vector6d& nu,
                                  JointVector* qdot) noexcept {
  // W^½ scales the rows: √w_p the linear ones, √w_o the angular ones
  const double root_wp = std::sqrt(params_.position_weight);
  const double root_wo = std::sqrt(params_.orientation_weight);
  double row_weights = root_wp * root_wp * root_wp;
  DampedLeastSquaresInfo info;
  bool solved = false;
  if constexpr (R == 6) {
    row_weights *= root_wo * root_wo * root_wo;
    if (root_wp == 1.0 && root_wo == 1.0) {
      solved = DampedLeastSquares<6>(J, nu, schedule_, qdot, &info);
    } else {
      Eigen::Matrix<double, 6, 1> row_scale;
      row_scale << Eigen::Vector3d::Constant(root_wp), Eigen::Vector3d::Constant(root_wo);
      const Jacobian6d A = row_scale.asDiagonal() * J;
      const Vector6d b = row_scale.cwiseProduct(nu);
      solved = DampedLeastSquares<6>(A, b, schedule_, qdot, &info);
    }
  } else {
    const Eigen::Matrix<double, 3, kNumArmJoints> A = root_wp * J.topRows<3>();
    const Eigen::Vector3d b = root_wp * nu.head<3>();
    solved = DampedLeastSquares<3>(A, b, schedule_, qdot, &info);
  }
  if (!solved) return false;
  diagnostics_.sigma_min = info.sigma_min;
  diagnostics_.damping = info.damping;
  diagnostics_.num_damped = info.num_damped;
  // √det(W^½·J_t·J_tᵀ·W^½) carries the product of the row weights; the log wants J_t's own
  diagnostics_.manipulability = info.manipulability / row_weights;
  return true;
}

Status ResolvedRateIk::Solve(const IkProblem& problem, JointVector* q_goal) noexcept {
  const JointVector& lower = chain_.lower_limits();
  const JointVector& upper = chain_.upper_limits();
  if (!problem.q.allFinite()) return {StatusCode::kNonFiniteInput, "q is not finite"};
  // a joint resting just past a stop starts from the stop
  const JointVector q = problem.q.cwiseMax(lower).cwiseMin(upper);
  *q_goal = q;

  const bool position_only = problem.position_only;
  const Eigen::Isometry3d& X_target = problem.X_BE_target;
  const Vector6d& nu_ff = problem.V_BE_feedforward;
  const bool finite =
      std::isfinite(problem.dt_s) && X_target.translation().allFinite() &&
      nu_ff.head<3>().allFinite() &&
      (position_only || (X_target.linear().allFinite() && nu_ff.tail<3>().allFinite()));
  if (!finite || (problem.error_from_measured && !problem.X_BE_measured.matrix().allFinite())) {
    return {StatusCode::kNonFiniteInput,
            "dt_s, X_BE_target, V_BE_feedforward or X_BE_measured is not finite"};
  }
  if (!(problem.dt_s > 0.0)) return {StatusCode::kFailed, "dt_s must be positive"};
  const double dt = problem.dt_s;

  Eigen::Isometry3d X_BE;
  Jacobian6d J;
  chain_.ForwardAndJacobian(q, &X_BE, &J);
  // the error is taken on the model, or on the measured arm (closing the loop through q)
  if (problem.error_from_measured) X_BE = problem.X_BE_measured;

  // ν = ν* + K·e, all in B
  Vector6d nu = Vector6d::Zero();
  const Eigen::Vector3d e_p = X_target.translation() - X_BE.translation();
  nu.head<3>() = nu_ff.head<3>() + params_.k_t_per_s * e_p;
  diagnostics_.position_error_m = RobustNorm(e_p);
  diagnostics_.orientation_error_rad = 0.0;
  if (!position_only) {
    const Eigen::Vector3d e_R = RotationLog(X_target.linear() * X_BE.linear().transpose());
    nu.tail<3>() = nu_ff.tail<3>() + params_.k_r_per_s * e_R;
    diagnostics_.orientation_error_rad = e_R.norm();
  }

  // the velocity profile: one factor on the whole twist keeps its direction
  double twist_scale = 1.0;
  const double v_norm = RobustNorm(nu.head<3>());
  if (v_norm > params_.max_linear_m_per_s) twist_scale = params_.max_linear_m_per_s / v_norm;
  if (!position_only) {
    const double w_norm = RobustNorm(nu.tail<3>());
    if (w_norm > params_.max_angular_rad_per_s) {
      twist_scale = std::min(twist_scale, params_.max_angular_rad_per_s / w_norm);
    }
  }
  nu *= twist_scale;
  diagnostics_.twist_scale = twist_scale;

  JointVector qdot = JointVector::Zero();
  const bool solved = position_only ? TaskVelocity<3>(J, nu, &qdot) : TaskVelocity<6>(J, nu, &qdot);
  const JointVector dq = qdot * dt;
  if (!solved || !dq.allFinite()) return {StatusCode::kFailed, "the step is not finite"};

  // one factor on the whole step: each joint's velocity limit and the room left to its stop
  const JointVector v_room = chain_.velocity_limits() * dt;
  double step_scale = 1.0;
  for (int i = 0; i < kNumArmJoints; ++i) {
    const double magnitude = std::abs(dq[i]);
    const double room = std::min(v_room[i], dq[i] > 0.0 ? upper[i] - q[i] : q[i] - lower[i]);
    if (magnitude * step_scale > room) step_scale = room / magnitude;
  }
  diagnostics_.step_scale = step_scale;

  // q + s·Δq may sit an ulp outside a box it touches: clamp into both
  const JointVector low = lower.cwiseMax(q - v_room);
  const JointVector high = upper.cwiseMin(q + v_room);
  *q_goal = (q + step_scale * dq).cwiseMax(low).cwiseMin(high);

  if (step_scale < 1.0) return {StatusCode::kLimited, "a joint velocity or position limit"};
  if (diagnostics_.num_damped > 0) return {StatusCode::kNearSingular, "damping active"};
  return Status::Ok();
}

Status ResolvedRateIk::JointVelocity(const JointVector& q, const Vector6d& V_BE,
                                     JointVector* qdot) noexcept {
  if (!q.allFinite() || !V_BE.allFinite()) {
    return {StatusCode::kNonFiniteInput, "q or V_BE is not finite"};
  }
  if (!TaskVelocity<6>(chain_.Jacobian(q), V_BE, qdot)) {
    return {StatusCode::kFailed, "the damped least-squares step broke down"};
  }
  if (diagnostics_.num_damped > 0) return {StatusCode::kNearSingular, "damping active"};
  return Status::Ok();
}

}  // namespace teleop
