#include "core/input/operator_hand.h"

#include <cmath>
#include <stdexcept>

namespace teleop {

std::string OperatorHandParams::Validate() const {
  if (!(std::isfinite(mass_kg) && mass_kg > 0.0)) return "mass_kg must be > 0";
  if (!(std::isfinite(stiffness_n_per_m) && stiffness_n_per_m > 0.0)) {
    return "stiffness_n_per_m must be > 0";
  }
  if (!(std::isfinite(damping_ns_per_m) && damping_ns_per_m >= 0.0)) {
    return "damping_ns_per_m must be >= 0";
  }
  return {};
}

OperatorHand::OperatorHand(const OperatorHandParams& params) : params_(params) {
  if (const std::string error = params_.Validate(); !error.empty()) {
    throw std::invalid_argument("OperatorHandParams: " + error);
  }
}

void OperatorHand::Reset(const Eigen::Vector3d& p_D) {
  p_D_ = p_D;
  v_D_.setZero();
}

Status OperatorHand::Step(double dt_s, const Eigen::Vector3d& p_intended_D,
                          const Eigen::Vector3d& v_intended_D,
                          const Eigen::Vector3d& f_D) noexcept {
  if (!(std::isfinite(dt_s) && dt_s > 0.0) || !p_intended_D.allFinite() ||
      !v_intended_D.allFinite() || !f_D.allFinite()) {
    return {StatusCode::kNonFiniteInput, "operator hand input not finite; state kept"};
  }
  // the grip pulls toward the intention, the device pushes back
  const Eigen::Vector3d force = params_.stiffness_n_per_m * (p_intended_D - p_D_) +
                                params_.damping_ns_per_m * (v_intended_D - v_D_) + f_D;
  v_D_ += dt_s / params_.mass_kg * force;
  p_D_ += dt_s * v_D_;
  return Status::Ok();
}

}  // namespace teleop
