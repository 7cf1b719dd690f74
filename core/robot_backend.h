#pragma once
/// The arm, simulated or real, behind one interface (the ros2_control lifecycle):
///   Configure()  connect or load, check the hardware, preallocate — may throw
///   Activate()   torque on; Write() is accepted from here on — may throw
///   Read/Write   the real-time path: noexcept, no allocation, a Status instead of exceptions
///   Deactivate() hold position — never throws. The real arm keeps its torque on unless
///                configured otherwise: without it the arm falls under gravity.
/// Implementations: MujocoRobot (app/sim), DynamixelRobot (app/hardware). Non-copyable: one owner
/// per physical robot.

#include <string>

#include "core/io_types.h"
#include "core/status.h"

namespace teleop {

class RobotBackend {
 public:
  RobotBackend(const RobotBackend&) = delete;
  RobotBackend& operator=(const RobotBackend&) = delete;
  virtual ~RobotBackend() = default;

  virtual void Configure() = 0;
  virtual void Activate() = 0;
  virtual void Deactivate() noexcept = 0;

  /// The measured state at t_s [s].
  virtual Status Read(double t_s, RobotState* state) noexcept = 0;
  /// Sends `command` if command.issued; otherwise nothing is sent, except that a real arm holds
  /// its position once commands have gone stale.
  virtual Status Write(double t_s, const JointCommand& command) noexcept = 0;

  /// After Read or Write returned kFailed: what failed, in words that name the device (port,
  /// servo ID) and the cause, for the error that ends the run; "" if the backend has nothing to
  /// add to the Status detail. Not real-time (allocates).
  virtual std::string DescribeFailure() const { return {}; }

 protected:
  RobotBackend() = default;
};

}  // namespace teleop
