#pragma once
/// The arm, simulated or real, behind one interface (the ros2_control lifecycle):
///   Configure()  connect or load, check the hardware, preallocate — may throw
///   Activate()   torque on; Write() is accepted from here on — may throw
///   Read/Write   the real-time path: noexcept, no allocation, a Status instead of exceptions
///   Deactivate() hold position and torque off (real arm) — never throws
/// Implementations: MujocoRobot (app/sim), DynamixelRobot (app/hardware). Non-copyable: one owner
/// per physical robot.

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
  /// Sends `command` if command.issued; otherwise nothing changes.
  virtual Status Write(double t_s, const JointCommand& command) noexcept = 0;

 protected:
  RobotBackend() = default;
};

}  // namespace teleop
