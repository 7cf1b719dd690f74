#include "core/ik/seiko_contact_switch.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace teleop {
namespace {

bool Positive(double x) { return std::isfinite(x) && x > 0.0; }

// SEIKO's force is as asked when within this of the request [N]
constexpr double kCaughtUp_n = 0.1;

// a right-handed frame [t1 t2 n] with n as its third column
Eigen::Matrix3d FrameWithNormal(const Eigen::Vector3d& n) {
  // the base axis least aligned with n gives the first tangent
  Eigen::Vector3d a = Eigen::Vector3d::UnitX();
  if (std::abs(n.x()) > 0.9) a = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d t1 = (a - n * n.dot(a)).normalized();
  Eigen::Matrix3d R;
  R.col(0) = t1;
  R.col(1) = n.cross(t1);
  R.col(2) = n;
  return R;
}

}  // namespace

std::string SeikoContactSwitchParams::Validate() const {
  if (!Positive(onset_force_n)) return "onset_force_n must be > 0";
  if (!Positive(push_stiffness_n_per_m)) return "push_stiffness_n_per_m must be > 0";
  if (!(std::isfinite(push_deadband_m) && push_deadband_m >= 0.0)) {
    return "push_deadband_m must be >= 0";
  }
  if (!Positive(max_target_force_n)) return "max_target_force_n must be > 0";
  if (!(std::isfinite(release_margin_m) && release_margin_m >= 0.0)) {
    return "release_margin_m must be >= 0";
  }
  if (!(std::isfinite(force_gain_per_s) && force_gain_per_s >= 0.0)) {
    return "force_gain_per_s must be >= 0";
  }
  if (!(std::isfinite(max_force_correction_n) && max_force_correction_n >= 0.0)) {
    return "max_force_correction_n must be >= 0";
  }
  return {};
}

SeikoContactSwitch::SeikoContactSwitch(const SeikoContactSwitchParams& params) : params_(params) {
  if (const std::string error = params_.Validate(); !error.empty()) {
    throw std::invalid_argument("SeikoContactSwitchParams: " + error);
  }
}

void SeikoContactSwitch::Reset() noexcept {
  in_contact_ = false;
  armed_ = true;
  depth_m_ = 0.0;
  target_n_ = measured_n_ = correction_n_ = 0.0;
}

void SeikoContactSwitch::Update(double dt_s, const RobotState& robot,
                                const Eigen::Vector3d& p_BE_target, double lambda_z_n,
                                SeikoContact* request) noexcept {
  const bool measured =
      robot.valid && robot.f_contact_B.allFinite() && robot.X_BE.translation().allFinite();
  const double f = measured && robot.in_contact ? robot.f_contact_B.norm() : 0.0;

  // 1. free: a firm enough measured contact starts one, at the measured point and normal
  if (!in_contact_) {
    if (!armed_ && f < 0.5 * params_.onset_force_n) armed_ = true;
    if (armed_ && f >= params_.onset_force_n) {
      R_BC_ = FrameWithNormal(robot.f_contact_B / f);
      p_BC_ = robot.X_BE.translation();
      in_contact_ = true;
      armed_ = false;
      correction_n_ = 0.0;
    }
  }

  // 2. in contact: the target's depth beyond the surface is the push; above it, the release
  depth_m_ = target_n_ = measured_n_ = 0.0;
  if (in_contact_ && p_BE_target.allFinite()) {
    depth_m_ = R_BC_.col(2).dot(p_BC_ - p_BE_target);
    if (depth_m_ < -params_.release_margin_m) {
      in_contact_ = false;
      depth_m_ = 0.0;
    } else {
      target_n_ = std::clamp(params_.push_stiffness_n_per_m * (depth_m_ - params_.push_deadband_m),
                             0.0, params_.max_target_force_n);
    }
  }

  // 3. the force loop on the measured normal force, while there is a force to make
  if (in_contact_ && measured) measured_n_ = R_BC_.col(2).dot(robot.f_contact_B);
  if (!in_contact_ || target_n_ <= 0.0) {
    correction_n_ = 0.0;
  } else if (measured && std::isfinite(dt_s) && dt_s > 0.0 &&
             std::abs(lambda_z_n - (target_n_ + correction_n_)) < kCaughtUp_n) {
    correction_n_ =
        std::clamp(correction_n_ + params_.force_gain_per_s * (target_n_ - measured_n_) * dt_s,
                   -params_.max_force_correction_n, params_.max_force_correction_n);
  }

  request->enabled = in_contact_;
  request->R_BC = R_BC_;
  request->p_BC_target = p_BC_;
  request->target_normal_force_n = target_n_ > 0.0 ? std::max(0.0, target_n_ + correction_n_) : 0.0;
}

}  // namespace teleop
