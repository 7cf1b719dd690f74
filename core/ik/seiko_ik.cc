#include "core/ik/seiko_ik.h"

#include <cmath>
#include <stdexcept>

#include "core/dynamics/gravity.h"
#include "core/dynamics/static_derivatives.h"
#include "core/ik/rotation_log.h"

namespace teleop {
namespace {

// v scaled down to norm at most `limit` (direction kept)
Eigen::Vector3d Clamp(const Eigen::Vector3d& v, double limit) {
  const double n = v.norm();
  return n > limit ? Eigen::Vector3d(v * (limit / n)) : v;
}

bool Positive(double x) { return std::isfinite(x) && x > 0.0; }
bool NonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

std::string SeikoParams::Validate() const {
  if (!Positive(dt_s) || dt_s > 0.1) return "dt_s must be in (0, 0.1] s";
  for (double w : {position_weight, orientation_weight, posture_weight, step_weight, torque_weight,
                   force_tangent_weight, force_normal_weight, force_step_weight}) {
    if (!NonNegative(w)) return "weights must be finite and >= 0";
  }
  if (!Positive(step_weight) || !Positive(force_step_weight)) {
    return "step_weight and force_step_weight must be > 0 (they keep the QP strictly convex)";
  }
  for (double c : {position_clamp_m, contact_clamp_m, orientation_clamp_rad, posture_clamp_rad}) {
    if (!Positive(c)) return "clamps must be > 0";
  }
  if (!Positive(friction_coefficient)) return "friction_coefficient must be > 0";
  if (!NonNegative(min_normal_force_n) || !(max_normal_force_n > min_normal_force_n) ||
      !std::isfinite(max_normal_force_n)) {
    return "normal force bounds must satisfy 0 <= min_normal_force_n < max_normal_force_n";
  }
  if (!Positive(force_rate_n_per_s)) return "force_rate_n_per_s must be > 0";
  if (!(torque_limit_fraction > 0.0 && torque_limit_fraction <= 1.0)) {
    return "torque_limit_fraction must be in (0, 1]";
  }
  if (!posture_rad.allFinite()) return "posture_rad must be finite";
  return {};
}

SeikoIk::SeikoIk(const SerialChain& chain, const SeikoParams& params)
    : chain_(chain), params_(params), qp_(kN, kEq, kIn) {
  if (const std::string error = params_.Validate(); !error.empty()) {
    throw std::invalid_argument("SeikoParams: " + error);
  }
}

void SeikoIk::Reset(const JointVector& q) noexcept {
  q_d_ = q.cwiseMax(chain_.lower_limits()).cwiseMin(chain_.upper_limits());
  lambda_C_.setZero();
  R_BC_.setIdentity();
}

Status SeikoIk::Step(const Eigen::Isometry3d& X_BE_target, const SeikoContact& contact,
                     SeikoOutput* out) noexcept {
  out->q_d = q_d_;
  out->lambda_C = lambda_C_;
  if (!X_BE_target.matrix().allFinite() || !contact.R_BC.allFinite() ||
      !contact.p_BC_target.allFinite() || !std::isfinite(contact.target_normal_force_n)) {
    return {StatusCode::kNonFiniteInput, "SEIKO input not finite; state held"};
  }
  const double dt = params_.dt_s;
  // the contact frame is world-fixed while in contact, taken from the request when it starts
  if (contact.enabled) R_BC_ = contact.R_BC;

  // 1. kinematics and statics at the present state (one FK pass)
  ChainFrames frames;
  chain_.ComputeFrames(q_d_, &frames);
  const Eigen::Isometry3d& X_BE = frames.X_BE;
  const Jacobian6d J = chain_.Jacobian(frames);
  const PointJacobian3d J_p = J.topRows<3>();
  const Eigen::Vector3d F_B = R_BC_ * lambda_C_;
  const JointVector g = GravityTorques(chain_, frames);
  const Matrix6d G = GravityJacobian(chain_, frames);
  const Matrix6d K_F = ContactForceJacobian(chain_, frames, Eigen::Vector3d::Zero(), F_B);

  // 2. the linearised equilibrium: τ⁺ = τ0 + A_τ·x
  const JointVector tau0 = g - J_p.transpose() * F_B;
  Eigen::Matrix<double, 6, kN> A_tau;
  A_tau.leftCols<6>() = G - K_F;
  A_tau.rightCols<3>() = -J_p.transpose() * R_BC_;

  // 3. costs
  H_.setZero();
  c_.setZero();
  const Eigen::Vector3d e_rot = Clamp(RotationLog(X_BE_target.linear() * X_BE.linear().transpose()),
                                      params_.orientation_clamp_rad);
  {
    Eigen::Matrix<double, 3, kN> A = Eigen::Matrix<double, 3, kN>::Zero();
    A.leftCols<6>() = J.bottomRows<3>();
    AddCost<3>(A, e_rot, Eigen::Vector3d::Constant(params_.orientation_weight));
  }
  // leaving a contact, the force is ramped down at its rate limit before it is set to zero
  const double rate = dt * params_.force_rate_n_per_s;
  const bool releasing = !contact.enabled && lambda_C_.cwiseAbs().maxCoeff() > rate;
  if (!contact.enabled) {
    Eigen::Matrix<double, 3, kN> A = Eigen::Matrix<double, 3, kN>::Zero();
    A.leftCols<6>() = J_p;
    const Eigen::Vector3d e_pos =
        Clamp(X_BE_target.translation() - X_BE.translation(), params_.position_clamp_m);
    AddCost<3>(A, e_pos, Eigen::Vector3d::Constant(params_.position_weight));
  }
  if (contact.enabled || releasing) {
    // in contact toward the target normal force; releasing, toward zero as fast as allowed.
    // While the contact point is still being brought back onto its target the force is held:
    // moving q and λ together is what the linearisation neglects (the (∂J_pᵀ/∂q·Δλ)·Δq term)
    Eigen::Matrix<double, 3, kN> A = Eigen::Matrix<double, 3, kN>::Zero();
    A.rightCols<3>().setIdentity();
    const bool placing = contact.enabled && (contact.p_BC_target - X_BE.translation()).norm() >
                                                params_.contact_clamp_m;
    Eigen::Vector3d lambda_target(0.0, 0.0, contact.enabled ? contact.target_normal_force_n : 0.0);
    if (placing) lambda_target = lambda_C_;
    AddCost<3>(A, lambda_target - lambda_C_,
               Eigen::Vector3d(params_.force_tangent_weight, params_.force_tangent_weight,
                               params_.force_normal_weight));
  }
  {
    Eigen::Matrix<double, 6, kN> A = Eigen::Matrix<double, 6, kN>::Zero();
    A.leftCols<6>().setIdentity();
    JointVector e_q = params_.posture_rad - q_d_;
    e_q = e_q.cwiseMax(-params_.posture_clamp_rad).cwiseMin(params_.posture_clamp_rad);
    AddCost<6>(A, e_q, JointVector::Constant(params_.posture_weight));
    AddCost<6>(A, JointVector::Zero(), JointVector::Constant(params_.step_weight));
  }
  AddCost<6>(A_tau, -tau0, JointVector::Constant(params_.torque_weight));
  {
    Eigen::Matrix<double, 3, kN> A = Eigen::Matrix<double, 3, kN>::Zero();
    A.rightCols<3>().setIdentity();
    AddCost<3>(A, Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(params_.force_step_weight));
  }

  // 4. equalities: in contact the contact point stays where it must; free, the force is zero
  // (none while a force is still being released)
  A_eq_.setZero();
  const int num_eq = releasing ? 0 : kEq;
  num_eq_ = num_eq;
  if (contact.enabled) {
    A_eq_.leftCols<6>() = J_p;
    b_eq_ = Clamp(contact.p_BC_target - X_BE.translation(), params_.contact_clamp_m);
  } else {
    A_eq_.rightCols<3>().setIdentity();
    b_eq_ = -lambda_C_;
  }

  // 5. inequalities (A_in·x ≥ b_in): joint range and step, torque, friction pyramid, force rate
  A_in_.setZero();
  const JointVector step = dt * chain_.velocity_limits();
  const JointVector lo = (chain_.lower_limits() - q_d_).cwiseMax(-step);
  const JointVector hi = (chain_.upper_limits() - q_d_).cwiseMin(step);
  const JointVector tau_max = params_.torque_limit_fraction * chain_.effort_limits();
  int r = 0;
  for (int i = 0; i < 6; ++i, r += 2) {
    A_in_(r, i) = 1.0;
    b_in_(r) = lo[i];
    A_in_(r + 1, i) = -1.0;
    b_in_(r + 1) = -hi[i];
  }
  A_in_.middleRows<6>(r) = A_tau;
  b_in_.segment<6>(r) = -tau_max - tau0;
  r += 6;
  A_in_.middleRows<6>(r) = -A_tau;
  b_in_.segment<6>(r) = -tau_max + tau0;
  r += 6;
  // λ⁺ = λ + Δλ: normal bounds, then μ·λz⁺ ± λx⁺ ≥ 0, μ·λz⁺ ± λy⁺ ≥ 0
  const double mu = params_.friction_coefficient;
  const Eigen::Vector3d& l = lambda_C_;
  const double f_min = contact.enabled ? params_.min_normal_force_n : 0.0;
  A_in_(r, 8) = 1.0;
  b_in_(r++) = f_min - l.z();
  A_in_(r, 8) = -1.0;
  b_in_(r++) = l.z() - params_.max_normal_force_n;
  for (int axis = 0; axis < 2; ++axis) {
    for (const double sign : {1.0, -1.0}) {
      A_in_(r, 8) = mu;
      A_in_(r, 6 + axis) = -sign;
      b_in_(r++) = -(mu * l.z() - sign * l[axis]);
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    A_in_(r, 6 + axis) = 1.0;
    b_in_(r++) = -rate;
    A_in_(r, 6 + axis) = -1.0;
    b_in_(r++) = -rate;
  }

  // 6. solve; on failure hold the state
  const QpProblem problem{H_, c_, A_eq_.topRows(num_eq), b_eq_.head(num_eq), A_in_, b_in_};
  const Status status = qp_.Solve(problem, x_);
  out->qp_iterations = qp_.iterations();
  if (!status.ok()) return status;

  // 7. integrate, and report the torques and the equilibrium residual at the new state
  const JointVector tau_d = tau0 + A_tau * x_;
  q_d_ = (q_d_ + x_.head<6>()).cwiseMax(chain_.lower_limits()).cwiseMin(chain_.upper_limits());
  lambda_C_ += x_.tail<3>();
  chain_.ComputeFrames(q_d_, &frames);
  const JointVector residual =
      GravityTorques(chain_, frames) - tau_d -
      ContactTorques(chain_, frames, Eigen::Vector3d::Zero(), R_BC_ * lambda_C_);
  out->q_d = q_d_;
  out->tau_d = tau_d;
  out->lambda_C = lambda_C_;
  out->equilibrium_residual_n_m = residual.cwiseAbs().maxCoeff();
  return Status::Ok();
}

}  // namespace teleop
