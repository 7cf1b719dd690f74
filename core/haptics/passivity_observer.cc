#include "core/haptics/passivity_observer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/haptics/saturate_norm.h"

namespace teleop {

std::string PassivityObserverParams::Validate() const {
  if (!(alpha_max_ns_per_m > 0.0 && alpha_max_ns_per_m <= 1e4)) {
    return "alpha_max_ns_per_m must be in (0, 1e4] N·s/m";
  }
  if (!(v_eps_m_per_s >= 0.0 && v_eps_m_per_s <= 1.0)) return "v_eps_m_per_s must be in [0, 1] m/s";
  if (!(max_force_n > 0.0 && max_force_n <= 100.0)) return "max_force_n must be in (0, 100] N";
  if (!(max_speed_m_per_s > 0.0 && max_speed_m_per_s <= 1e3)) {
    return "max_speed_m_per_s must be in (0, 1e3] m/s";
  }
  if (!(max_gap_s > 0.0 && max_gap_s <= 3600.0)) return "max_gap_s must be in (0, 3600] s";
  if (!(max_speed_m_per_s > v_eps_m_per_s)) return "max_speed_m_per_s must exceed v_eps_m_per_s";
  return {};
}

PassivityObserver::PassivityObserver(const PassivityObserverParams& params) : params_(params) {
  if (const std::string error = params_.Validate(); !error.empty()) {
    throw std::invalid_argument("PassivityObserverParams: " + error);
  }
}

void PassivityObserver::Reset() noexcept {
  has_previous_ = false;
  t_previous_s_ = 0.0;
  energy_j_ = 0.0;
  corrected_energy_j_ = 0.0;
  alpha_ns_per_m_ = 0.0;
}

Status PassivityObserver::Apply(double t_s, const Eigen::Vector3d& v_D,
                                Eigen::Vector3d* f_D) noexcept {
  if (f_D == nullptr) return {StatusCode::kFailed, "null force"};
  if (!std::isfinite(t_s) || !v_D.allFinite() || !f_D->allFinite()) {
    f_D->setZero();
    return {StatusCode::kNonFiniteInput, "passivity input not finite; force zeroed"};
  }
  const double speed = v_D.norm();
  if (!(speed <= params_.max_speed_m_per_s)) {
    f_D->setZero();
    return {StatusCode::kFailed, "stylus speed above max_speed_m_per_s; force zeroed"};
  }
  if (has_previous_ && !(t_s > t_previous_s_)) {
    f_D->setZero();
    return {StatusCode::kFailed, "passivity timestamps must increase; force zeroed"};
  }
  bool limited = SaturateNorm(params_.max_force_n, f_D);
  const double dt_s = t_s - t_previous_s_;
  const bool gap = has_previous_ && !(dt_s <= params_.max_gap_s);
  if (!has_previous_ || gap) {
    // no interval to observe: start from this tick
    has_previous_ = true;
    t_previous_s_ = t_s;
    alpha_ns_per_m_ = 0.0;
    if (gap) return {StatusCode::kStaleInput, "tick gap above max_gap_s; interval not observed"};
    if (limited) return {StatusCode::kLimited, "force capped at max_force_n"};
    return Status::Ok();
  }
  t_previous_s_ = t_s;
  // corrected_energy_j_ is E_obs(n−1) plus what the previous correction dissipated
  energy_j_ = corrected_energy_j_ + dt_s * (-f_D->dot(v_D));
  alpha_ns_per_m_ = 0.0;
  if (energy_j_ < 0.0 && speed > params_.v_eps_m_per_s) {
    const double alpha_needed = -energy_j_ / (dt_s * speed * speed);
    if (alpha_needed > params_.alpha_max_ns_per_m) limited = true;
    alpha_ns_per_m_ = std::min(alpha_needed, params_.alpha_max_ns_per_m);
  }
  const Eigen::Vector3d f_in_D = *f_D;
  *f_D -= alpha_ns_per_m_ * v_D;
  limited = SaturateNorm(params_.max_force_n, f_D) || limited;
  corrected_energy_j_ = energy_j_ + dt_s * (-(*f_D - f_in_D).dot(v_D));
  if (limited) return {StatusCode::kLimited, "passivity damping or force limited"};
  return Status::Ok();
}

}  // namespace teleop
