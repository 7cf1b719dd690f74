#include "core/haptics/virtual_coupling.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/haptics/saturate_norm.h"

namespace teleop {
namespace {

// inputs whose largest component exceeds this are rescaled before any product is formed
constexpr double kRescaleAbove = 1e100;

bool InRange(double x, double lo, double hi) { return x >= lo && x <= hi; }  // false for NaN

// |v| for any finite v; saturates at the largest double instead of overflowing
double SafeNorm(const Eigen::Vector3d& v) {
  const double m = v.cwiseAbs().maxCoeff();
  if (m == 0.0) return 0.0;
  return std::min(m * (v / m).norm(), std::numeric_limits<double>::max());
}

}  // namespace

std::string VirtualCouplingParams::Validate() const {
  if (!InRange(stiffness_n_per_m, 0.0, 1e5)) return "stiffness_n_per_m must be in [0, 1e5] N/m";
  if (!InRange(deadband_m, 0.0, 0.1)) return "deadband_m must be in [0, 0.1] m";
  if (!InRange(damping_ns_per_m, 0.0, 100.0)) return "damping_ns_per_m must be in [0, 100] N·s/m";
  if (!(max_force_n > 0.0 && max_force_n <= 100.0)) return "max_force_n must be in (0, 100] N";
  if (!InRange(force_scale, 1e-6, 1e6)) return "force_scale must be in [1e-6, 1e6]";
  if (!InRange(ramp_time_s, 0.0, 60.0)) return "ramp_time_s must be in [0, 60] s";
  if (!R_BD.allFinite()) return "R_BD must be finite";
  if ((R_BD.transpose() * R_BD - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9) {
    return "R_BD must be orthonormal (|R_BDᵀ·R_BD − I| ≤ 1e-9)";
  }
  if (std::abs(R_BD.determinant() - 1.0) > 1e-9) return "R_BD must have det +1 (± 1e-9)";
  return {};
}

VirtualCoupling::VirtualCoupling(const VirtualCouplingParams& params) : params_(params) {
  if (const std::string error = params_.Validate(); !error.empty()) {
    throw std::invalid_argument("VirtualCouplingParams: " + error);
  }
}

Eigen::Vector3d VirtualCoupling::Deadband(const Eigen::Vector3d& e, double deadband_m) noexcept {
  const double n = SafeNorm(e);
  if (!(n > deadband_m)) return Eigen::Vector3d::Zero();
  // (|e| − δ)·e/|e| written so that it cannot overflow and is exactly 0 at the edge
  return e * (1.0 - deadband_m / n);
}

Status VirtualCoupling::Compute(const CouplingInput& input, CouplingOutput* out) noexcept {
  if (out == nullptr) return {StatusCode::kFailed, "null output"};
  *out = CouplingOutput{};
  if (!std::isfinite(input.t_s) || !input.p_actual_B.allFinite() || !input.p_ref_B.allFinite() ||
      !input.v_stylus_D.allFinite()) {
    return {StatusCode::kNonFiniteInput, "coupling input not finite; force zeroed"};
  }
  // a held clutch ends the ramp, so the release starts a new one
  if (input.clutch_held) ramp_anchored_ = false;
  if (!input.input_fresh) return {StatusCode::kStaleInput, "coupling input stale; force zeroed"};
  if (input.clutch_held) return Status::Ok();

  if (!ramp_anchored_) {
    ramp_anchored_ = true;
    ramp_start_s_ = input.t_s;
  }
  const double ramp = params_.ramp_time_s > 0.0
                          ? std::clamp((input.t_s - ramp_start_s_) / params_.ramp_time_s, 0.0, 1.0)
                          : 1.0;

  // the difference of two finite positions can overflow; halving both keeps the direction
  Eigen::Vector3d e_B = input.p_actual_B - input.p_ref_B;
  double error_scale = 1.0;
  if (!e_B.allFinite()) {
    e_B = 0.5 * input.p_actual_B - 0.5 * input.p_ref_B;
    error_scale = 2.0;
  }
  out->error_m = std::min(error_scale * SafeNorm(e_B), std::numeric_limits<double>::max());
  Eigen::Vector3d e_db_B = Deadband(e_B, params_.deadband_m / error_scale);
  Eigen::Vector3d v_D = input.v_stylus_D;

  // astronomically large inputs are divided by one common factor: the force keeps its direction
  // and its true length is scale·|f_D|
  const double largest = std::max(e_db_B.cwiseAbs().maxCoeff(), v_D.cwiseAbs().maxCoeff());
  const double scale = largest > kRescaleAbove ? largest : 1.0;
  if (scale > 1.0) {
    e_db_B /= scale;
    v_D /= scale;
  }

  // the damping belongs to the coupling: it engages with the spring, from 0 at the deadband edge
  // to full one more deadband width out, so free motion inside the deadband feels nothing and the
  // force stays continuous
  const double engagement =
      params_.deadband_m > 0.0
          ? std::clamp((out->error_m - params_.deadband_m) / params_.deadband_m, 0.0, 1.0)
          : 1.0;

  // spring on the error (robot units, scaled to the device) and damping on the stylus (device)
  Eigen::Vector3d f_D = params_.R_BD.transpose() * e_db_B *
                            (params_.stiffness_n_per_m * error_scale / params_.force_scale) -
                        (engagement * params_.damping_ns_per_m) * v_D;
  bool saturated = false;
  if (scale > 1.0) {
    const double n = f_D.norm();
    if (n > params_.max_force_n / scale) {
      f_D *= params_.max_force_n / n;
      saturated = true;
    } else {
      f_D *= scale;
    }
  }
  saturated = SaturateNorm(params_.max_force_n, &f_D) || saturated;

  out->f_D = ramp * f_D;
  out->f_B = params_.force_scale * (params_.R_BD * out->f_D);
  out->saturated = saturated;
  out->ramp = ramp;
  if (saturated) return {StatusCode::kLimited, "coupling force saturated at max_force_n"};
  return Status::Ok();
}

Status TouchMotorTorques(const TouchKinematics& touch, const Eigen::Vector3d& theta_rad,
                         const Eigen::Vector3d& f_D, Eigen::Vector3d* tau_n_m) noexcept {
  if (tau_n_m == nullptr) return {StatusCode::kFailed, "null output"};
  if (!theta_rad.allFinite() || !f_D.allFinite()) {
    tau_n_m->setZero();
    return {StatusCode::kNonFiniteInput, "joint angles or force not finite; torques zeroed"};
  }
  *tau_n_m = touch.MotorTorques(theta_rad, f_D);
  return Status::Ok();
}

}  // namespace teleop
