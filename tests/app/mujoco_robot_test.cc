// The simulated arm behind the RobotBackend interface: settles, follows the servo profile, and
// reports the contact force from the box.
#include "app/sim/mujoco_robot.h"

#include <gtest/gtest.h>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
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
  robot.Advance(0.076);  // the last step starts at 0.075 s, mid-move: half way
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
