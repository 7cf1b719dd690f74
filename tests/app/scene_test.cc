// The shipped scene: it loads cleanly, the arm clears the box and the floor at its named poses,
// the servo model follows the ROBOTIS numbers, and a held pose settles with a servo's sag.
#include <gtest/gtest.h>

#include <cmath>

#include "app/model/source_tree.h"
#include "app/sim/mujoco_handles.h"
#include "app/sim/world_config.h"
#include "tests/support/mujoco_warning_guard.h"

namespace teleop::app {
namespace {

constexpr const char* kArmJoints[] = {"waist",        "shoulder",    "elbow",
                                      "forearm_roll", "wrist_angle", "wrist_rotate"};

struct NamedPose {
  const char* name;
  double q[6];
};
// Interbotix Home (all zeros) and Sleep ([0, -1.85, 1.55, 0, 0.8, 0], vx300s.yaml)
constexpr NamedPose kPoses[] = {{"home", {0, 0, 0, 0, 0, 0}},
                                {"sleep", {0, -1.85, 1.55, 0, 0.8, 0}}};

class SceneTest : public ::testing::Test {
 protected:
  SceneTest() : model_(LoadMjcf(DefaultSceneModelPath())), data_(MakeData(*model_)) {}

  int JointQpos(const char* joint) const {
    return model_->jnt_qposadr[RequireId(*model_, mjOBJ_JOINT, joint, "joint")];
  }
  int JointDof(const char* joint) const {
    return model_->jnt_dofadr[RequireId(*model_, mjOBJ_JOINT, joint, "joint")];
  }

  // arm at `pose`, fingers half open, every actuator holding the present position
  void SetPose(const NamedPose& pose) {
    mj_resetData(model_.get(), data_.get());
    for (int i = 0; i < 6; ++i) data_->qpos[JointQpos(kArmJoints[i])] = pose.q[i];
    data_->qpos[JointQpos("left_finger")] = 0.04;
    data_->qpos[JointQpos("right_finger")] = -0.04;
    for (int a = 0; a < model_->nu; ++a) {
      data_->ctrl[a] = data_->qpos[model_->jnt_qposadr[model_->actuator_trnid[2 * a]]];
    }
    mj_forward(model_.get(), data_.get());
  }

  testing::MujocoWarningGuard guard_;
  MjModelPtr model_;
  MjDataPtr data_;
};

TEST_F(SceneTest, LoadsWithoutWarnings) {
  mj_forward(model_.get(), data_.get());
  EXPECT_TRUE(guard_.Warnings(data_.get()).empty());
  EXPECT_EQ(model_->nq, 8);  // six arm joints and two finger slides
  EXPECT_EQ(model_->nu, 7);  // six arm servos and the gripper
  EXPECT_EQ(model_->opt.timestep, 0.001);
  EXPECT_GE(model_->vis.global.offwidth, 640);
  EXPECT_GE(model_->vis.global.offheight, 480);
  for (const char* camera : {"front", "side", "facing"}) {
    EXPECT_GE(mj_name2id(model_.get(), mjOBJ_CAMERA, camera), 0) << camera;
  }
}

TEST_F(SceneTest, BoxIsFixedWithinReachWithTopAtTenCentimetres) {
  const int box = RequireId(*model_, mjOBJ_BODY, "box", "body");
  EXPECT_EQ(model_->body_jntnum[box], 0);  // welded to the world
  mj_forward(model_.get(), data_.get());
  const int top = RequireId(*model_, mjOBJ_SITE, "box_top", "site");
  EXPECT_NEAR(data_->site_xpos[3 * top + 2], 0.10, 1e-12);
  // about a 10 cm cube in front of the arm
  const int geom = RequireId(*model_, mjOBJ_GEOM, "box", "geom");
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(model_->geom_size[3 * geom + k], 0.05, 1e-12);
  const double dx = data_->site_xpos[3 * top], dz = data_->site_xpos[3 * top + 2] - 0.12705;
  EXPECT_LT(std::hypot(dx, dz), 0.6);  // shoulder axis to the top face, well inside 0.75 m reach
}

TEST_F(SceneTest, BoxIsWhatAScenarioWithoutWorldSays) {
  // world.box's defaults (app/sim/world_config.h) describe this file's box, so that a scenario
  // without world: simulates the file as written
  const BoxConfig defaults;
  const int body = RequireId(*model_, mjOBJ_BODY, "box", "body");
  const int geom = RequireId(*model_, mjOBJ_GEOM, "box", "geom");
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(model_->body_pos[3 * body + k] + model_->geom_pos[3 * geom + k],
                defaults.center_m[k], 1e-15);
    EXPECT_NEAR(2.0 * model_->geom_size[3 * geom + k], defaults.size_m[k], 1e-15);
  }
  EXPECT_EQ(model_->geom_friction[3 * geom], defaults.friction);
  EXPECT_EQ(defaults.contact, BoxContact::kMjcf);
  EXPECT_TRUE(WorldConfig{}.Validate().empty());
}

TEST_F(SceneTest, ArmClearsBoxAndFloorAtNamedPoses) {
  for (const NamedPose& pose : kPoses) {
    SCOPED_TRACE(pose.name);
    SetPose(pose);
    EXPECT_EQ(data_->ncon, 0);
    for (int g = 0; g < model_->ngeom; ++g) {
      if (model_->geom_bodyid[g] == 0) continue;  // the floor itself
      // every geom's bounding sphere centre is above the floor
      EXPECT_GT(data_->geom_xpos[3 * g + 2], 0.0) << mj_id2name(model_.get(), mjOBJ_GEOM, g);
    }
  }
  EXPECT_TRUE(guard_.Warnings(data_.get()).empty());
}

// ROBOTIS e-manual: stall torque and no-load speed at 12 V; position P gain 800 (KPP = 800/128
// PWM per pulse), PWM limit 885 = full duty, 4096 pulses per revolution.
double ServoStiffness(double stall_n_m) {
  return stall_n_m * (800.0 / 128.0) * (4096.0 / (2 * M_PI)) / 885.0;
}

TEST_F(SceneTest, ServoParametersFollowTheDatasheet) {
  struct Servo {
    const char* joint;
    double stall_n_m;      // XM540-W270 10.6, two on shoulder and elbow; XM430-W350 4.1
    double no_load_rad_s;  // 30 rpm and 46 rpm
  };
  const double kXm540 = 10.6, kXm430 = 4.1, kW540 = 30 * 2 * M_PI / 60, kW430 = 46 * 2 * M_PI / 60;
  const Servo servos[] = {{"waist", kXm540, kW540},       {"shoulder", 2 * kXm540, kW540},
                          {"elbow", 2 * kXm540, kW540},   {"forearm_roll", kXm540, kW540},
                          {"wrist_angle", kXm540, kW540}, {"wrist_rotate", kXm430, kW430}};
  for (const Servo& s : servos) {
    SCOPED_TRACE(s.joint);
    const int actuator = RequireId(*model_, mjOBJ_ACTUATOR, s.joint, "actuator");
    const int joint = RequireId(*model_, mjOBJ_JOINT, s.joint, "joint");
    EXPECT_EQ(model_->actuator_trnid[2 * actuator], joint);
    EXPECT_NEAR(model_->actuator_gainprm[mjNGAIN * actuator], ServoStiffness(s.stall_n_m), 0.01);
    EXPECT_NEAR(model_->actuator_biasprm[mjNBIAS * actuator + 1], -ServoStiffness(s.stall_n_m),
                0.01);
    EXPECT_TRUE(model_->actuator_forcelimited[actuator]);
    EXPECT_NEAR(model_->actuator_forcerange[2 * actuator + 1], s.stall_n_m, 1e-9);
    EXPECT_NEAR(model_->dof_damping[model_->jnt_dofadr[joint]], s.stall_n_m / s.no_load_rad_s,
                1e-3);
  }
}

TEST_F(SceneTest, HeldPoseSettlesWithServoSagWithoutDriftOrRinging) {
  for (const NamedPose& pose : kPoses) {
    SCOPED_TRACE(pose.name);
    SetPose(pose);
    // 3 s of holding; keep each arm joint's trajectory
    const int steps = static_cast<int>(3.0 / model_->opt.timestep);
    std::vector<std::array<double, 6>> q(steps);
    for (int k = 0; k < steps; ++k) {
      mj_step(model_.get(), data_.get());
      for (int i = 0; i < 6; ++i) q[k][i] = data_->qpos[JointQpos(kArmJoints[i])];
    }
    const auto& q_end = q.back();
    const auto& q_2s = q[static_cast<int>(2.0 / model_->opt.timestep)];
    for (int i = 0; i < 6; ++i) {
      SCOPED_TRACE(kArmJoints[i]);
      const int actuator = RequireId(*model_, mjOBJ_ACTUATOR, kArmJoints[i], "actuator");
      const double stiffness = model_->actuator_gainprm[mjNGAIN * actuator];
      // settled: no drift over the last second, no residual motion
      EXPECT_LT(std::abs(q_end[i] - q_2s[i]), 1e-6);
      EXPECT_LT(std::abs(data_->qvel[JointDof(kArmJoints[i])]), 1e-5);
      // the sag is the gravity torque over the servo stiffness, unless the joint rests on its
      // limit (the shoulder at Sleep lies in its cradle at -106°)
      const double sag = pose.q[i] - q_end[i];
      const double gravity = data_->qfrc_bias[JointDof(kArmJoints[i])];
      const int joint = RequireId(*model_, mjOBJ_JOINT, kArmJoints[i], "joint");
      const double to_limit = std::min(std::abs(q_end[i] - model_->jnt_range[2 * joint]),
                                       std::abs(q_end[i] - model_->jnt_range[2 * joint + 1]));
      if (to_limit < 1e-3) {
        EXPECT_GT(sag * gravity, 0.0);  // still sags the way gravity pulls
        EXPECT_LT(std::abs(sag), std::abs(gravity / stiffness));
      } else {
        EXPECT_NEAR(sag, gravity / stiffness, 1e-5);
      }
      // no ringing: the approach overshoots the final sag by at most 15 % and only once
      if (std::abs(sag) > 5e-3) {
        const double direction = sag > 0 ? -1.0 : 1.0;  // the way the joint sags
        double overshoot = 0.0;
        int crossings = 0;
        bool beyond = false;
        for (const auto& qk : q) {
          const double past = direction * (qk[i] - q_end[i]);
          overshoot = std::max(overshoot, past);
          const bool now_beyond = past > 1e-4;
          if (now_beyond && !beyond) ++crossings;
          beyond = now_beyond;
        }
        EXPECT_LE(overshoot, 0.15 * std::abs(sag));
        EXPECT_LE(crossings, 1);
      }
    }
  }
  EXPECT_TRUE(guard_.Warnings(data_.get()).empty());
}

}  // namespace
}  // namespace teleop::app
