// The simulated arm behind the RobotBackend interface: settles, follows the servo profile, reports
// the contact force from the box wherever world: puts it, and reports one instant per state.
#include "app/sim/mujoco_robot.h"

#include <gtest/gtest.h>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/sim/scene_model.h"
#include "tests/support/mujoco_warning_guard.h"
#include "tests/support/newton_ik.h"

namespace teleop::app {
namespace {

class MujocoRobotTest : public ::testing::Test {
 protected:
  MujocoRobotTest() : chain_(LoadUrdfChain(DefaultUrdfPath())), world_(DefaultSceneModelPath()) {}

  // the commanded goal issued at 40 Hz for `duration_s`, physics in 1 ms ticks
  void Hold(MujocoRobot* robot, const JointVector& goal, double from_s, double duration_s) {
    for (double t = from_s; t < from_s + duration_s - 1e-9; t += 0.001) {
      JointCommand command;
      command.issued = std::fmod(t + 1e-9, 0.025) < 0.001;
      command.q_goal = goal;
      robot->Write(t, command);
      robot->Advance(t + 0.001);
    }
  }

  testing::MujocoWarningGuard guard_;
  SerialChain chain_;
  MujocoWorld world_;
};

TEST_F(MujocoRobotTest, StartsSettledAtTheInitialPoseWithServoSag) {
  MujocoRobotConfig config;
  MujocoRobot robot(&world_, chain_, config);
  robot.Configure();
  EXPECT_EQ(world_.time_s(), 0.0);
  RobotState state;
  ASSERT_TRUE(robot.Read(0.0, &state).ok());
  EXPECT_TRUE(state.valid);
  EXPECT_FALSE(state.in_contact);
  EXPECT_NEAR(state.q[1], 0.0427, 0.001);  // the shoulder sags g/K forward (scene_test)
  EXPECT_LT(state.qdot.norm(), 1e-3);
  // the reported pose is the site at ee_gripper_link: FK of the measured joints
  EXPECT_LT((state.X_BE.translation() - chain_.Forward(state.q).translation()).norm(), 1e-9);
  EXPECT_TRUE(guard_.Warnings(&world_.data()).empty());
}

TEST_F(MujocoRobotTest, FollowsTheTimeProfileToTheGoal) {
  MujocoRobotConfig config;
  MujocoRobot robot(&world_, chain_, config);
  robot.Configure();
  JointVector goal;
  goal << 0.4, -0.3, 0.5, 0.2, 0.6, -0.3;
  JointCommand command;
  command.issued = true;
  command.q_goal = goal;
  robot.Write(0.0, command);
  robot.Advance(0.075);  // the physics reaches 0.075 s, mid-move: its next step applies half way
  EXPECT_NEAR(robot.setpoint()[0], 0.2, 1e-9);
  robot.Advance(2.0);
  EXPECT_TRUE(robot.setpoint().isApprox(goal, 1e-12));
  RobotState state;
  robot.Read(2.0, &state);
  // the waist carries no gravity load: it reaches the goal; the others sag a little
  EXPECT_NEAR(state.q[0], 0.4, 1e-4);
  EXPECT_LT((state.q - goal).cwiseAbs().maxCoeff(), 0.05);
  EXPECT_TRUE(guard_.Warnings(&world_.data()).empty());
}

TEST_F(MujocoRobotTest, PressingTheBoxTopReportsAnUpwardForceOnTheRobot) {
  MujocoRobotConfig config;
  MujocoRobot robot(&world_, chain_, config);
  robot.Configure();
  // tool down high over the box, then 4 cm above its top (z = 0.10; the pads reach 5.5 mm past
  // ee_gripper_link and the arm sags about a centimetre), then 3 cm into it
  JointVector high, above, into;
  ASSERT_TRUE(testing::NewtonIk(chain_, testing::ToolDownAt({0.40, 0, 0.25}),
                                JointVector::Constant(0.3), &high));
  ASSERT_TRUE(testing::NewtonIk(chain_, testing::ToolDownAt({0.40, 0, 0.14}), high, &above));
  ASSERT_TRUE(testing::NewtonIk(chain_, testing::ToolDownAt({0.40, 0, 0.07}), above, &into));
  Hold(&robot, high, 0.0, 1.0);
  Hold(&robot, above, 1.0, 1.0);
  RobotState state;
  robot.Read(2.0, &state);
  EXPECT_FALSE(state.in_contact);
  EXPECT_EQ(state.f_contact_B, Eigen::Vector3d::Zero());
  Hold(&robot, into, 2.0, 2.0);
  robot.Read(4.0, &state);
  EXPECT_TRUE(state.in_contact);
  EXPECT_GT(state.f_contact_B.z(), 1.0);  // the box pushes the gripper up
  EXPECT_LT(std::abs(state.f_contact_B.x()), state.f_contact_B.z());
  EXPECT_TRUE(guard_.Warnings(&world_.data()).empty());
}

// the press of the test above in a world of its own: tool down over (x, 0), from high to z_into
void Hold40Hz(MujocoRobot* robot, const JointVector& goal, double from_s, double duration_s);
void PressAt(const SerialChain& chain, MujocoRobot* robot, double x, double z_into) {
  JointVector high, above, into;
  ASSERT_TRUE(testing::NewtonIk(chain, testing::ToolDownAt({x, 0, 0.25}),
                                JointVector::Constant(0.3), &high));
  ASSERT_TRUE(testing::NewtonIk(chain, testing::ToolDownAt({x, 0, 0.14}), high, &above));
  ASSERT_TRUE(testing::NewtonIk(chain, testing::ToolDownAt({x, 0, z_into}), above, &into));
  Hold40Hz(robot, high, 0.0, 1.0);
  Hold40Hz(robot, above, 1.0, 1.0);
  Hold40Hz(robot, into, 2.0, 2.0);
}

void Hold40Hz(MujocoRobot* robot, const JointVector& goal, double from_s, double duration_s) {
  for (double t = from_s; t < from_s + duration_s - 1e-9; t += 0.001) {
    JointCommand command;
    command.issued = std::fmod(t + 1e-9, 0.025) < 0.001;
    command.q_goal = goal;
    robot->Write(t, command);
    robot->Advance(t + 0.001);
  }
}

// the contacts between the box and the robot, and where they are
struct BoxContacts {
  int count{0};
  Eigen::Vector3d lo{Eigen::Vector3d::Constant(1e9)}, hi{Eigen::Vector3d::Constant(-1e9)};
};
BoxContacts ContactsWithBox(const MujocoWorld& world) {
  const mjModel& m = world.model();
  const mjData& d = world.data();
  const int box = mj_name2id(&m, mjOBJ_BODY, "box");
  BoxContacts c;
  for (int i = 0; i < d.ncon; ++i) {
    if (m.geom_bodyid[d.contact[i].geom1] != box && m.geom_bodyid[d.contact[i].geom2] != box) {
      continue;
    }
    ++c.count;
    const Eigen::Map<const Eigen::Vector3d> p(d.contact[i].pos);
    c.lo = c.lo.cwiseMin(p);
    c.hi = c.hi.cwiseMax(p);
  }
  return c;
}

TEST_F(MujocoRobotTest, ContactIsWhereTheWorldPutsTheBox) {
  // the box moved 10 cm forward: the press over its old centre meets nothing, over its new one it
  // meets the top face
  WorldConfig moved;
  moved.box.center_m = {0.50, 0.0, 0.05};
  for (const double x : {0.40, 0.50}) {
    SCOPED_TRACE(x);
    MujocoWorld world(
        std::shared_ptr<const mjModel>(LoadSceneModel(DefaultSceneModelPath(), moved)));
    MujocoRobot robot(&world, chain_, MujocoRobotConfig{});
    robot.Configure();
    PressAt(chain_, &robot, x, 0.07);
    RobotState state;
    robot.Read(4.0, &state);
    const BoxContacts c = ContactsWithBox(world);
    if (x == 0.40) {
      EXPECT_FALSE(state.in_contact);
      EXPECT_EQ(c.count, 0);
    } else {
      EXPECT_TRUE(state.in_contact);
      EXPECT_GT(state.f_contact_B.z(), 1.0);
      ASSERT_GT(c.count, 0);
      EXPECT_GT(c.lo.x(), 0.45 - 1e-3);  // on the top face of the box where it now is
      EXPECT_LT(c.hi.x(), 0.55 + 1e-3);
      EXPECT_NEAR(c.lo.z(), 0.10, 0.01);
      EXPECT_NEAR(c.hi.z(), 0.10, 0.01);
    }
    EXPECT_TRUE(guard_.Warnings(&world.data()).empty());
  }
  // a box 6 cm lower (top at z = 0.04): the press 3 cm into the old top now stops short of it
  WorldConfig lower;
  lower.box.center_m = {0.40, 0.0, 0.02};
  lower.box.size_m = {0.10, 0.10, 0.04};
  MujocoWorld world(std::shared_ptr<const mjModel>(LoadSceneModel(DefaultSceneModelPath(), lower)));
  MujocoRobot robot(&world, chain_, MujocoRobotConfig{});
  robot.Configure();
  PressAt(chain_, &robot, 0.40, 0.07);
  EXPECT_EQ(ContactsWithBox(world).count, 0);
}

TEST_F(MujocoRobotTest, TheArmPressingASpringBoxSinksFOverKAtEveryContactPoint) {
  // the mapping of scene_model.h at the real gripper: held in the box, each finger pad's contact
  // points carry k times their penetration. The pads keep rocking a little on their slides
  // (±0.25 m/s² along the normal), so the press is judged on 0.5 s averages, where the damping
  // and the rocking average out: mean Σfᵢ = k·mean Σpᵢ.
  for (const double k : {3000.0, 30000.0}) {
    SCOPED_TRACE(k);
    WorldConfig world_config;
    world_config.box.contact = BoxContact::kSpring;
    world_config.box.stiffness_n_per_m = k;
    MujocoWorld world(
        std::shared_ptr<const mjModel>(LoadSceneModel(DefaultSceneModelPath(), world_config)));
    MujocoRobot robot(&world, chain_, MujocoRobotConfig{});
    robot.Configure();
    PressAt(chain_, &robot, 0.40, 0.08);
    const mjModel& m = world.model();
    const mjData& d = world.data();
    const int box = mj_name2id(&m, mjOBJ_BODY, "box");
    std::vector<double> force_n(m.ngeom, 0.0), depth_m(m.ngeom, 0.0);
    const JointVector goal = robot.setpoint();
    int samples = 0;
    for (double t = 4.0; t < 4.5 - 1e-9; t += 0.001, ++samples) {
      JointCommand command;
      command.issued = std::fmod(t + 1e-9, 0.025) < 0.001;
      command.q_goal = goal;
      robot.Write(t, command);
      robot.Advance(t + 0.001);
      for (int i = 0; i < d.ncon; ++i) {
        const mjContact& c = d.contact[i];
        if (m.geom_bodyid[c.geom1] != box && m.geom_bodyid[c.geom2] != box) continue;
        const int robot_geom = m.geom_bodyid[c.geom1] == box ? c.geom2 : c.geom1;
        mjtNum f[6];
        mj_contactForce(&m, &d, i, f);
        force_n[robot_geom] += f[0];
        depth_m[robot_geom] += -c.dist;
      }
    }
    int pads = 0;
    for (int g = 0; g < m.ngeom; ++g) {
      const double mean_force_n = force_n[g] / samples, mean_depth_m = depth_m[g] / samples;
      if (mean_force_n < 0.5) continue;  // grazing, too little to judge
      ++pads;
      EXPECT_NEAR(mean_depth_m, mean_force_n / k, 0.10 * mean_force_n / k)
          << mj_id2name(&m, mjOBJ_GEOM, g) << " carries " << mean_force_n << " N";
    }
    EXPECT_GE(pads, 1);
    EXPECT_TRUE(guard_.Warnings(&world.data()).empty());
  }
}

TEST_F(MujocoRobotTest, OneStateIsOneInstant) {
  // moving fast and in contact: after each Advance, the pose and the contact force reported are
  // those of the q and q̇ reported (MuJoCo's kinematics and a fresh mj_forward of the same state)
  MujocoRobot robot(&world_, chain_, MujocoRobotConfig{});
  robot.Configure();
  JointVector high, into;
  ASSERT_TRUE(testing::NewtonIk(chain_, testing::ToolDownAt({0.40, 0, 0.25}),
                                JointVector::Constant(0.3), &high));
  ASSERT_TRUE(testing::NewtonIk(chain_, testing::ToolDownAt({0.40, 0, 0.07}), high, &into));
  Hold(&robot, high, 0.0, 1.0);
  MujocoWorld fresh(world_.shared_model());
  const mjModel& m = world_.model();
  const int site = mj_name2id(&m, mjOBJ_SITE, "ee_gripper");
  const int box = mj_name2id(&m, mjOBJ_BODY, "box");
  const int base = mj_name2id(&m, mjOBJ_BODY, "base_link");
  int checked_moving = 0, checked_contact = 0;
  for (double t = 1.0; t < 3.0 - 1e-9; t += 0.001) {
    JointCommand command;
    command.issued = std::fmod(t + 1e-9, 0.025) < 0.001;  // goals change the setpoint mid-run
    command.q_goal = into;
    robot.Write(t, command);
    robot.Advance(t + 0.001);
    RobotState state;
    ASSERT_TRUE(robot.Read(t + 0.001, &state).ok());
    mj_copyData(&fresh.data(), &m, &world_.data());
    mj_forward(&m, &fresh.data());
    const mjData& f = fresh.data();
    Eigen::Isometry3d X_BE = Eigen::Isometry3d::Identity();  // base_link at the world origin
    X_BE.linear() =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(f.site_xmat + 9 * site);
    X_BE.translation() = Eigen::Map<const Eigen::Vector3d>(f.site_xpos + 3 * site);
    ASSERT_LT((state.X_BE.matrix() - X_BE.matrix()).cwiseAbs().maxCoeff(), 1e-12) << t;
    // the URDF chain of the same q: as close as the two models agree (scene_test, 1e-9)
    ASSERT_LT((state.X_BE.translation() - chain_.Forward(state.q).translation()).norm(), 1e-9) << t;
    const Eigen::Vector3d f_fresh = fresh.ContactForceOnTree(fresh.RootBody(base), box);
    ASSERT_LT((state.f_contact_B - f_fresh).norm(), 1e-9 * (1.0 + f_fresh.norm())) << t;
    if (state.qdot.norm() > 0.5) ++checked_moving;
    if (state.in_contact) ++checked_contact;
  }
  EXPECT_GT(checked_moving, 50);  // q moved ≥ 0.5 mrad per step: one step older would show
  EXPECT_GT(checked_contact, 500);
  EXPECT_TRUE(guard_.Warnings(&world_.data()).empty());
}

TEST_F(MujocoRobotTest, MissingSiteIsAClearError) {
  MujocoRobotConfig config;
  config.ee_site = "no_such_site";
  MujocoRobot robot(&world_, chain_, config);
  try {
    robot.Configure();
    FAIL();
  } catch (const MujocoLoadError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_site"), std::string::npos);
  }
}

}  // namespace
}  // namespace teleop::app
