#include "core/command/command_stream.h"

#include <cmath>
#include <stdexcept>

namespace teleop {
namespace {

// a command tick counts as reached this fraction of a period early, so that tick times built by
// adding 1 ms steps do not miss the grid by a rounding error
constexpr double kTickTolerance = 1e-6;

}  // namespace

std::string CommandStreamParams::Validate() const {
  if (!(command_hz > 0.0 && command_hz <= 1000.0)) return "command_hz must be in (0, 1000] Hz";
  if (const std::string error = profile.Validate(); !error.empty()) return "profile." + error;
  if (!lower_rad.allFinite() || !upper_rad.allFinite()) {
    return "lower_rad and upper_rad must be finite";
  }
  if ((lower_rad.array() > upper_rad.array()).any()) {
    return "lower_rad must be <= upper_rad for every joint";
  }
  if (!(stale_after_s > 0.0 && stale_after_s <= 3600.0)) {
    return "stale_after_s must be in (0, 3600] s";
  }
  return {};
}

namespace {

// throws before any member is built from bad params
const CommandStreamParams& Validated(const CommandStreamParams& params) {
  if (const std::string error = params.Validate(); !error.empty()) {
    throw std::invalid_argument("CommandStreamParams: " + error);
  }
  return params;
}

}  // namespace

CommandStream::CommandStream(const CommandStreamParams& params)
    : params_(Validated(params)), profile_(params_.profile) {
  Reset(0.0, JointVector::Zero());
}

JointVector CommandStream::Clamp(const JointVector& x, bool* clamped) const noexcept {
  const JointVector y = x.cwiseMax(params_.lower_rad).cwiseMin(params_.upper_rad);
  *clamped = (y.array() != x.array()).any();
  return y;
}

Status CommandStream::Reset(double t_s, const JointVector& q_hold) noexcept {
  if (!std::isfinite(t_s) || !q_hold.allFinite()) {
    return {StatusCode::kNonFiniteInput, "CommandStream::Reset: non-finite time or position"};
  }
  bool clamped = false;
  const JointVector q = Clamp(q_hold, &clamped);
  profile_.Reset(t_s, q);
  t_origin_s_ = t_s;
  next_tick_ = 0.0;
  latest_goal_ = q;
  latest_goal_t_s_ = t_s;
  last_command_ = JointCommand{t_s, q, profile_.moving_time_s(), profile_.accel_time_s(), false};
  if (clamped) return {StatusCode::kLimited, "CommandStream::Reset: hold position clamped"};
  return Status::Ok();
}

Status CommandStream::Update(double t_s, const JointVector& q_goal, bool goal_valid,
                             JointCommand* out) noexcept {
  *out = last_command_;
  out->issued = false;
  if (!std::isfinite(t_s)) {
    return {StatusCode::kNonFiniteInput, "CommandStream::Update: non-finite time"};
  }

  // keep the latest valid goal; a non-finite one is dropped and the previous kept
  Status input_status = Status::Ok();
  if (goal_valid) {
    if (q_goal.allFinite()) {
      latest_goal_ = q_goal;
      latest_goal_t_s_ = t_s;
    } else {
      input_status = {StatusCode::kNonFiniteInput, "CommandStream::Update: non-finite goal"};
    }
  }

  // is a command tick due?
  const double ticks = (t_s - t_origin_s_) * params_.command_hz;
  if (ticks < next_tick_ - kTickTolerance) return input_status;
  next_tick_ = std::floor(ticks + kTickTolerance) + 1.0;

  Status status = input_status;
  JointVector q_issue;
  if (t_s - latest_goal_t_s_ > params_.stale_after_s) {
    // nothing usable for too long: hold where the servos were last sent
    q_issue = last_command_.q_goal;
    status = {StatusCode::kStaleInput, "CommandStream::Update: goal stale, holding"};
  } else {
    bool clamped = false;
    q_issue = Clamp(latest_goal_, &clamped);
    if (clamped && status.ok()) {
      status = {StatusCode::kLimited, "CommandStream::Update: goal clamped to joint limits"};
    }
  }

  profile_.SetGoal(t_s, q_issue);
  last_command_ =
      JointCommand{t_s, q_issue, profile_.moving_time_s(), profile_.accel_time_s(), true};
  *out = last_command_;
  return status;
}

void CommandStream::Evaluate(double t_s, JointVector* q, JointVector* qdot) const noexcept {
  JointVector q_profile, v_profile;
  profile_.Evaluate(t_s, &q_profile, &v_profile);
  // the velocity-override model may overshoot a goal that sits at a limit: stop at the limit
  bool clamped = false;
  const JointVector q_limited = Clamp(q_profile, &clamped);
  if (clamped) {
    v_profile = (q_limited.array() == q_profile.array()).select(v_profile.array(), 0.0).matrix();
  }
  if (q != nullptr) *q = q_limited;
  if (qdot != nullptr) *qdot = v_profile;
}

}  // namespace teleop
