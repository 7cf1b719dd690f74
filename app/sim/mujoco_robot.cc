#include "app/sim/mujoco_robot.h"

#include <cmath>

namespace teleop::app {

MujocoRobot::MujocoRobot(MujocoWorld* world, const SerialChain& chain,
                         const MujocoRobotConfig& config)
    : world_(world), config_(config), profile_(config.profile) {
  for (int i = 0; i < kNumArmJoints; ++i) joint_names_[i] = chain.joint(i).name;
}

void MujocoRobot::Configure() {
  const mjModel& m = world_->model();
  for (int i = 0; i < kNumArmJoints; ++i) {
    const int joint = RequireId(m, mjOBJ_JOINT, joint_names_[i], "joint");
    qpos_adr_[i] = m.jnt_qposadr[joint];
    dof_adr_[i] = m.jnt_dofadr[joint];
    actuator_[i] = -1;
    for (int a = 0; a < m.nu; ++a) {
      if (m.actuator_trntype[a] == mjTRN_JOINT && m.actuator_trnid[2 * a] == joint)
        actuator_[i] = a;
    }
    if (actuator_[i] < 0) {
      throw MujocoLoadError("model has no actuator on joint '" + joint_names_[i] + "'");
    }
  }
  const char* fingers[] = {"left_finger", "right_finger"};
  for (int f = 0; f < 2; ++f) {
    const int joint = mj_name2id(&m, mjOBJ_JOINT, fingers[f]);
    finger_qpos_[f] = joint >= 0 ? m.jnt_qposadr[joint] : -1;
  }
  gripper_actuator_ = mj_name2id(&m, mjOBJ_ACTUATOR, "gripper");
  site_ = RequireId(m, mjOBJ_SITE, config_.ee_site, "site");
  base_body_ = RequireId(m, mjOBJ_BODY, config_.base_body, "body");
  contact_body_ = RequireId(m, mjOBJ_BODY, config_.contact_body, "body");

  // place the arm, hold it there and let it settle under gravity; then restart the clock
  mjData& d = world_->data();
  mj_resetData(&m, &d);
  for (int i = 0; i < kNumArmJoints; ++i) d.qpos[qpos_adr_[i]] = config_.q_initial[i];
  if (finger_qpos_[0] >= 0) d.qpos[finger_qpos_[0]] = config_.gripper_opening_m;
  if (finger_qpos_[1] >= 0) d.qpos[finger_qpos_[1]] = -config_.gripper_opening_m;
  if (gripper_actuator_ >= 0) d.ctrl[gripper_actuator_] = config_.gripper_opening_m;
  if (!profile_.Reset(0.0, config_.q_initial).ok()) {
    throw MujocoLoadError("initial joint positions are not finite");
  }
  SetActuatorTargets(0.0);
  const int settle_steps = static_cast<int>(std::lround(config_.settle_s / m.opt.timestep));
  world_->Step(settle_steps);
  // the invariant Advance keeps: mjData holds the full forward pass of its state and controls
  d.time = 0.0;
  mj_forward(&m, &d);
}

bool MujocoRobot::SetActuatorTargets(double t_s) noexcept {
  profile_.Evaluate(t_s, &setpoint_, nullptr);
  mjData& d = world_->data();
  bool changed = false;
  for (int i = 0; i < kNumArmJoints; ++i) {
    changed = changed || d.ctrl[actuator_[i]] != setpoint_[i];
    d.ctrl[actuator_[i]] = setpoint_[i];
  }
  return changed;
}

void MujocoRobot::Advance(double t_s) noexcept {
  const mjModel& m = world_->model();
  mjData& d = world_->data();
  // mj_step's own sequence (MuJoCo 2.2.2 mujoco.h: mj_checkPos, mj_checkVel, mj_forward,
  // mj_checkAcc, then the integrator), turned around so that the forward pass of the state just
  // reached is done at the end of a step instead of at the start of the next: it is the one the
  // next step integrates, so a step still costs one forward pass. Only when the servo setpoint has
  // moved since (a goal written in between) are actuation, acceleration and the constraint solve
  // redone for the new controls (mj_forwardSkip past the position and velocity stages).
  // whole steps: stop when the next step would overshoot t_s by more than half a step
  while (d.time + 0.5 * m.opt.timestep < t_s) {
    const bool moved = SetActuatorTargets(d.time);
    if (m.opt.integrator == mjINT_IMPLICIT) {
      mj_step(&m, &d);  // 2.2 has no public implicit integrator: mj_step redoes the forward pass
    } else {
      if (moved) mj_forwardSkip(&m, &d, mjSTAGE_VEL, 0);
      mj_checkAcc(&m, &d);
      if (m.opt.enableflags & mjENBL_FWDINV) mj_compareFwdInv(&m, &d);
      if (m.opt.integrator == mjINT_RK4) {
        mj_RungeKutta(&m, &d, 4);
      } else {
        mj_Euler(&m, &d);
      }
      mj_checkPos(&m, &d);
      mj_checkVel(&m, &d);
    }
    SetActuatorTargets(d.time);
    mj_forward(&m, &d);
  }
}

Status MujocoRobot::Write(double t_s, const JointCommand& command) noexcept {
  if (!command.issued) return Status::Ok();
  return profile_.SetGoal(t_s, command.q_goal);
}

Status MujocoRobot::Read(double t_s, RobotState* state) noexcept {
  const mjData& d = world_->data();
  state->t_s = t_s;
  for (int i = 0; i < kNumArmJoints; ++i) {
    state->q[i] = d.qpos[qpos_adr_[i]];
    state->qdot[i] = d.qvel[dof_adr_[i]];
    state->effort[i] = d.actuator_force[actuator_[i]];
  }
  // the site pose relative to the base body (the base sits at the world origin in our scene)
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity(), X_WB = Eigen::Isometry3d::Identity();
  X_WS.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.site_xmat + 9 * site_);
  X_WS.translation() = Eigen::Map<const Eigen::Vector3d>(d.site_xpos + 3 * site_);
  X_WB.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.xmat + 9 * base_body_);
  X_WB.translation() = Eigen::Map<const Eigen::Vector3d>(d.xpos + 3 * base_body_);
  state->X_BE = X_WB.inverse() * X_WS;
  int contacts = 0;
  const Eigen::Vector3d f_W =
      world_->ContactForceOnTree(world_->RootBody(base_body_), contact_body_, &contacts);
  state->f_contact_B = X_WB.linear().transpose() * f_W;
  state->in_contact = contacts > 0;
  state->valid = state->q.allFinite() && state->X_BE.matrix().allFinite();
  if (!state->valid) return {StatusCode::kFailed, "simulation state is not finite"};
  return Status::Ok();
}

}  // namespace teleop::app
