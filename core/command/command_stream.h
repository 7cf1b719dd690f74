#pragma once
/// Turns a joint goal that may change every haptic tick (1 kHz) into servo commands issued at a
/// fixed command rate, the way the original Python system drove the ViperX: a Sync Write of the
/// goal positions every 25 ms (40 Hz) with moving_time 0.15 s, so each goal is approached by the
/// servos' time-based trapezoid and successive profiles overlap into one smooth motion
/// (Interbotix interbotix_xs_modules arm.py, set_trajectory_time; ROBOTIS e-Manual, XM540-W270,
/// Control Table: Profile Velocity (112)).
///
/// Command ticks fall at t_reset + k/command_hz, k = 0, 1, 2, …; an Update at or after a tick
/// issues one command, and ticks missed in between are skipped, never issued in a burst. On a
/// command tick the latest valid goal is clamped into [lower_rad, upper_rad] and issued. A
/// non-finite goal is rejected and the last valid one kept, so the arm holds. If no valid goal has
/// arrived for more than stale_after_s, the last issued goal is issued again (the hold position;
/// after Reset, the reset position) until a valid goal arrives.
///
/// The stream also owns the TimeProfile of the servos, fed with every issued command, so Evaluate
/// tells where the servos' profile puts the joints: the simulated servo setpoint, and the
/// "expected" arm position for force feedback. Its output is kept within the joint limits: the
/// overshoot the velocity-override model makes when a far goal is re-issued every period (about
/// 2.5 % of a step at 40 Hz with 0.15 s / 0.075 s) is cut at the limit, with velocity 0 there.
///
/// Update and Evaluate are RT-safe: noexcept, no allocation, no clock (time is passed in).

#include <string>

#include "core/command/time_profile.h"
#include "core/io_types.h"
#include "core/status.h"
#include "core/types.h"

namespace teleop {

struct CommandStreamParams {
  /// Rate of servo commands [Hz], in (0, 1000]. 40 Hz as in the original system.
  double command_hz{40.0};
  /// The servos' time-based profile sent with every command (0.15 s / 0.075 s).
  TimeProfileParams profile{};
  /// Joint limits [rad], lower ≤ upper. The default is the Dynamixel position-mode range ±π, ticks
  /// 0–4095 about 2048 (ROBOTIS e-Manual, XM540-W270, Control Table: Goal Position (116)); pass the
  /// URDF limits for the real arm.
  JointVector lower_rad{JointVector::Constant(-3.14159265358979323846)};
  JointVector upper_rad{JointVector::Constant(3.14159265358979323846)};
  /// A goal older than this [s] is stale and the stream holds, in (0, 3600].
  double stale_after_s{0.1};
  /// Empty if valid, otherwise what is wrong.
  std::string Validate() const;
};

class CommandStream {
 public:
  /// Requires params.Validate() to be empty; throws std::invalid_argument otherwise. Starts as
  /// Reset(0, 0 clamped into the limits).
  explicit CommandStream(const CommandStreamParams& params = {});

  /// Restarts the command grid at t_s with the servos at rest at q_hold [rad] (clamped into the
  /// limits: kLimited); the next Update at or after t_s issues. Non-finite input is rejected
  /// (kNonFiniteInput) and nothing changes. RT-safe.
  Status Reset(double t_s, const JointVector& q_hold) noexcept;

  /// One haptic tick at t_s [s] with the latest goal q_goal [rad]; goal_valid = false means "no
  /// goal this tick" (q_goal is ignored). *out always receives the last issued command, with
  /// out->issued = true only when this call issued it. Status, most severe first:
  ///   kStaleInput      a command was due and the goal is stale: the hold position was issued
  ///   kNonFiniteInput  q_goal (with goal_valid) or t_s was not finite and was rejected
  ///   kLimited         the issued goal was clamped into the joint limits
  ///   kOk              otherwise.
  /// RT-safe; out must not be null.
  Status Update(double t_s, const JointVector& q_goal, bool goal_valid, JointCommand* out) noexcept;

  /// The servos' profile setpoint q [rad] and velocity qdot [rad/s] at t_s (≥ the last command
  /// time), within the joint limits. Either output may be null. RT-safe.
  void Evaluate(double t_s, JointVector* q, JointVector* qdot) const noexcept;

  const CommandStreamParams& params() const { return params_; }
  double period_s() const { return 1.0 / params_.command_hz; }
  const TimeProfile& profile() const { return profile_; }
  /// The last command issued (issued = false until the first one after Reset).
  const JointCommand& last_command() const { return last_command_; }

 private:
  // x clamped into the joint limits; *clamped tells whether anything changed
  JointVector Clamp(const JointVector& x, bool* clamped) const noexcept;

  CommandStreamParams params_;
  TimeProfile profile_;
  double t_origin_s_{0.0};                        // where the command grid starts
  double next_tick_{0.0};                         // index k of the next command tick
  JointVector latest_goal_{JointVector::Zero()};  // latest valid goal, as received
  double latest_goal_t_s_{0.0};
  JointCommand last_command_{};
};

}  // namespace teleop
