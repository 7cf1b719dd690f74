#pragma once
/// MujocoRobot: the RobotBackend of the simulated ViperX 300s in a MujocoWorld.
///
/// Each physics step the six position actuators get the setpoint of a TimeProfile fed with the
/// issued commands, so the simulated servos move like Dynamixels in time-based profile mode (a
/// trapezoid re-planned on every goal, core/command/time_profile.h) and then follow it with the
/// servo's stiffness, damping and force limit from the MJCF. Read() reports q, q̇, the actuator
/// torques, the end-effector site pose and the summed contact force on the robot from the box, in
/// B.
///
/// One instant: after Configure and after every Advance, mjData holds a complete forward pass
/// (mj_forward) of its present qpos, qvel and controls — the controls being the servo setpoint at
/// the present time, which the next physics step applies. So q, q̇, the actuator torques, the site
/// pose and the contact force of one RobotState all belong to the same physics time. (A plain
/// mj_step loop would leave q and q̇ one step ahead of the poses and contacts, which come from the
/// forward pass at the start of that step.) This costs no extra forward pass per step: Advance
/// runs mj_step's sequence with the forward pass moved to the end of each step (mujoco_robot.cc).
/// The contact force is the constraint solution for the controls of the present setpoint; a goal
/// written before the next Advance re-solves only if it moves the setpoint at that time.
/// Read, Write and Advance are noexcept and allocation-free.

#include <array>
#include <string>

#include "app/sim/mujoco_world.h"
#include "core/command/time_profile.h"
#include "core/kinematics/serial_chain.h"
#include "core/robot_backend.h"

namespace teleop::app {

struct MujocoRobotConfig {
  std::string ee_site{"ee_gripper"};  ///< site at ee_gripper_link
  std::string contact_body{"box"};    ///< the obstacle whose force on the robot is reported
  std::string base_body{"base_link"};
  JointVector q_initial{JointVector::Zero()};
  double gripper_opening_m{0.04};  ///< left finger slide setpoint
  /// Physics run before t = 0 with the arm held at q_initial, so a run starts settled (sagged).
  double settle_s{1.0};
  TimeProfileParams profile;
};

class MujocoRobot final : public RobotBackend {
 public:
  /// `world` must outlive the robot; `chain` names the six arm joints (same names in the MJCF).
  MujocoRobot(MujocoWorld* world, const SerialChain& chain, const MujocoRobotConfig& config);

  /// Resolves joints, actuators, site and bodies (throws MujocoLoadError naming what is missing),
  /// places the arm at q_initial and lets it settle for settle_s; the clock then reads 0.
  void Configure() override;
  void Activate() override {}
  void Deactivate() noexcept override {}

  Status Read(double t_s, RobotState* state) noexcept override;
  Status Write(double t_s, const JointCommand& command) noexcept override;

  /// Steps the physics until its time reaches t_s (whole steps), the servos tracking the profile;
  /// returns with the forward pass of the state reached (see above). MuJoCo's warnings behave as
  /// under mj_step (mj_checkPos, mj_checkVel, mj_checkAcc reset a diverged state and count it).
  void Advance(double t_s) noexcept;

  /// The servo setpoint the actuators are given now [rad].
  const JointVector& setpoint() const { return setpoint_; }
  const MujocoWorld& world() const { return *world_; }

 private:
  // the servo setpoint at t_s into the arm's controls; true if any control changed
  bool SetActuatorTargets(double t_s) noexcept;

  MujocoWorld* world_;
  std::array<std::string, kNumArmJoints> joint_names_;
  MujocoRobotConfig config_;
  TimeProfile profile_;
  std::array<int, kNumArmJoints> qpos_adr_{}, dof_adr_{}, actuator_{};
  int finger_qpos_[2]{-1, -1};
  int gripper_actuator_{-1};
  int site_{-1}, base_body_{-1}, contact_body_{-1};
  JointVector setpoint_{JointVector::Zero()};
};

}  // namespace teleop::app
