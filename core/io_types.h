#pragma once
/// Plain data passed between the pipeline stages and the backends. No behaviour, no allocation.

#include "core/types.h"

namespace teleop {

/// One servo command for the arm group: a Sync Write of the goal positions together with the
/// time-based profile (Profile Velocity = moving_time, Profile Acceleration = accel_time,
/// hardware.md §4.1).
struct JointCommand {
  double t_s{0.0};                          ///< when the command was issued [s]
  JointVector q_goal{JointVector::Zero()};  ///< goal positions [rad], within the joint limits
  double moving_time_s{0.0};                ///< total move time t3 [s]; 0 = step
  double accel_time_s{0.0};                 ///< acceleration time t1 [s], ≤ moving_time_s/2
  bool issued{false};  ///< true only on the tick that issues it; otherwise this is the last one
};

}  // namespace teleop
