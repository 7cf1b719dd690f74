#include "core/command/time_profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace teleop {

std::string TimeProfileParams::Validate() const {
  if (!(moving_time_s >= 0.0 && moving_time_s <= kMaxTime_s)) {
    return "moving_time_s must be in [0, 32.737] s";
  }
  if (!(accel_time_s >= 0.0 && accel_time_s <= kMaxTime_s)) {
    return "accel_time_s must be in [0, 32.737] s";
  }
  return {};
}

TimeProfile::TimeProfile(const TimeProfileParams& params) : params_(params) {
  if (const std::string error = params_.Validate(); !error.empty()) {
    throw std::invalid_argument("TimeProfileParams: " + error);
  }
  // the firmware limits the acceleration time to half the move
  accel_time_s_ = std::min(params_.accel_time_s, 0.5 * params_.moving_time_s);
}

Status TimeProfile::Reset(double t_s, const JointVector& q) noexcept {
  if (!std::isfinite(t_s) || !q.allFinite()) {
    return {StatusCode::kNonFiniteInput, "TimeProfile::Reset: non-finite time or position"};
  }
  t0_s_ = t_s;
  q0_ = q;
  q_goal_ = q;
  v0_.setZero();
  v_cruise_.setZero();
  return Status::Ok();
}

Status TimeProfile::SetGoal(double t_s, const JointVector& q_goal) noexcept {
  if (!std::isfinite(t_s) || !q_goal.allFinite()) {
    return {StatusCode::kNonFiniteInput, "TimeProfile::SetGoal: non-finite time or goal"};
  }
  // the new move starts from wherever the present one has got to
  const double t_start_s = std::max(t_s, t0_s_);
  JointVector q_start, v_start;
  Evaluate(t_start_s, &q_start, &v_start);
  t0_s_ = t_start_s;
  q0_ = q_start;
  v0_ = v_start;
  q_goal_ = q_goal;

  const double T = params_.moving_time_s;
  const double t1 = accel_time_s_;
  const JointVector D = q_goal_ - q0_;
  if (T <= 0.0) {
    v_cruise_.setZero();  // a step: no motion to plan
  } else if (t1 <= 0.0) {
    v_cruise_ = D / T;  // rectangle: constant speed, velocity jumps
  } else {
    // ramp v0 → v_c over t1, cruise, ramp v_c → 0 over t1: D = v0·t1/2 + v_c·(T − t1)
    v_cruise_ = (D - v0_ * (0.5 * t1)) / (T - t1);
  }
  return Status::Ok();
}

void TimeProfile::Evaluate(double t_s, JointVector* q, JointVector* qdot) const noexcept {
  const double T = params_.moving_time_s;
  const double t1 = accel_time_s_;
  double tau = t_s - t0_s_;
  if (!(tau > 0.0)) tau = 0.0;  // also catches NaN

  JointVector q_out, v_out;
  if (t_s >= t0_s_ + T || tau >= T) {
    // arrived (or a step with no profile); comparing with the arrival time itself makes
    // Evaluate(arrival_time_s()) exact whatever t0 − t rounds to
    q_out = q_goal_;
    v_out.setZero();
  } else if (t1 <= 0.0) {
    q_out = q0_ + v_cruise_ * tau;
    v_out = v_cruise_;
  } else if (tau < t1) {
    const JointVector dv = v_cruise_ - v0_;
    q_out = q0_ + v0_ * tau + dv * (0.5 * tau * tau / t1);
    v_out = v0_ + dv * (tau / t1);
  } else if (tau < T - t1) {
    q_out = q0_ + (v0_ + v_cruise_) * (0.5 * t1) + v_cruise_ * (tau - t1);
    v_out = v_cruise_;
  } else {
    // deceleration written backwards from the goal, so arrival is exact
    const double s = T - tau;
    q_out = q_goal_ - v_cruise_ * (0.5 * s * s / t1);
    v_out = v_cruise_ * (s / t1);
  }
  if (q != nullptr) *q = q_out;
  if (qdot != nullptr) *qdot = v_out;
}

}  // namespace teleop
