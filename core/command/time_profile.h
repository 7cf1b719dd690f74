#pragma once
/// The motion a group of Dynamixel servos in time-based profile mode (Drive Mode bit 2) plans for
/// every Goal Position write, for the six arm joints (ROBOTIS e-Manual, XM540-W270, Control Table:
/// Drive Mode (10), Profile Acceleration (108), Profile Velocity (112)).
///
/// Registers: Profile Velocity = t3 = moving_time (total move time), Profile Acceleration = t1 =
/// accel_time (acceleration time), t1 clamped to ≤ t3/2. The whole group shares t1 and t3, so all
/// joints start and finish together.
///   moving_time = 0            no profile: the setpoint steps to the goal.
///   accel_time = 0             rectangular velocity: constant speed D/t3 for t3.
///   both non-zero              trapezoid: accelerate for t1, cruise, decelerate over the last t1,
///                              arrive at the goal at t3 with zero velocity. From rest over Δθ:
///                              peak velocity Δθ/(t3 − t1), acceleration Δθ/(t1·(t3 − t1)).
///
/// Re-planning ("velocity override"): a goal written during a move starts a new move of total time
/// t3 from the PRESENT setpoint position q0 and velocity v0, so position and velocity stay
/// continuous. Per joint, with remaining displacement D = q_goal − q0 and T = t3:
///   0 ≤ τ < t1       velocity ramps linearly from v0 to the cruise velocity v_c
///   t1 ≤ τ < T − t1  cruise at v_c
///   T − t1 ≤ τ < T   velocity ramps linearly from v_c to 0
///   τ ≥ T            at rest at q_goal
/// and the displacement fixes v_c = (D − v0·t1/2)/(T − t1) (for v0 = 0 the datasheet's peak
/// Δθ/(t3 − t1)). The firmware's exact rule for a goal change mid-profile is not documented; this
/// is the chosen model, "trapezoid, velocity kept continuous" (tests/core/command_stream_test.cc
/// measures the lag it gives a 40 Hz stream). With a large v0 towards a nearby goal v_c can have
/// the opposite sign, so the setpoint may pass the goal and come back. The rectangular profile
/// (t1 = 0) cannot keep velocity continuous; it restarts at speed D/T. Times are not quantized to
/// the registers' 1 ms; the backend does that.
///
/// Everything is a pure function of the time passed in: no clock, no allocation; the noexcept
/// calls are RT-safe.

#include <string>

#include "core/status.h"
#include "core/types.h"

namespace teleop {

struct TimeProfileParams {
  /// t3, total move time [s] (Profile Velocity in ms); 0 = no profile (step).
  double moving_time_s{0.15};
  /// t1, acceleration time [s] (Profile Acceleration in ms); 0 = rectangular velocity profile.
  /// Values above moving_time_s/2 are clamped to moving_time_s/2 (as the firmware does), not an
  /// error.
  double accel_time_s{0.075};
  /// The registers' range, 0–32737 ms (ROBOTIS e-Manual, XM540-W270, Control Table: Profile
  /// Velocity (112), time-based profile).
  static constexpr double kMaxTime_s = 32.737;
  /// Empty if valid, otherwise what is wrong.
  std::string Validate() const;
};

class TimeProfile {
 public:
  /// Requires params.Validate() to be empty; throws std::invalid_argument otherwise. Starts at
  /// rest at q = 0, t = 0.
  explicit TimeProfile(const TimeProfileParams& params = {});

  /// At rest at q from time t_s on. Non-finite t_s or q is rejected (kNonFiniteInput) and the
  /// profile left unchanged. RT-safe.
  Status Reset(double t_s, const JointVector& q) noexcept;

  /// A Goal Position write at t_s [s]: re-plans from the setpoint position and velocity at t_s
  /// towards q_goal [rad], arriving t_s + moving_time. A non-finite t_s or q_goal is rejected
  /// (kNonFiniteInput) and the profile left unchanged. A t_s before the last goal time is taken
  /// as the last goal time (time never runs backwards). RT-safe.
  Status SetGoal(double t_s, const JointVector& q_goal) noexcept;

  /// The setpoint position q [rad] and velocity qdot [rad/s] at t_s. Meant for t_s ≥ goal_time_s();
  /// earlier or non-finite times give the state at goal_time_s(). After arrival it holds the goal
  /// with zero velocity. Either output may be null. RT-safe.
  void Evaluate(double t_s, JointVector* q, JointVector* qdot) const noexcept;

  const TimeProfileParams& params() const { return params_; }
  /// t1 actually used: min(accel_time_s, moving_time_s/2) [s].
  double accel_time_s() const { return accel_time_s_; }
  double moving_time_s() const { return params_.moving_time_s; }
  /// The goal of the present move [rad].
  const JointVector& goal() const { return q_goal_; }
  /// Time of the last SetGoal or Reset [s].
  double goal_time_s() const { return t0_s_; }
  /// When the present move reaches its goal [s].
  double arrival_time_s() const { return t0_s_ + params_.moving_time_s; }

 private:
  TimeProfileParams params_;
  double accel_time_s_;                        // t1 after clamping
  double t0_s_{0.0};                           // start of the present move
  JointVector q0_{JointVector::Zero()};        // setpoint position at t0
  JointVector v0_{JointVector::Zero()};        // setpoint velocity at t0
  JointVector v_cruise_{JointVector::Zero()};  // v_c of the present move
  JointVector q_goal_{JointVector::Zero()};
};

}  // namespace teleop
