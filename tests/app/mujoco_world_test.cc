// Contact-force sign and frame: a box resting on the floor feels its weight pushed back up.
#include "app/sim/mujoco_world.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/mujoco_warning_guard.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

TEST(MujocoWorldTest, RestingBoxFeelsItsWeightFromTheFloor) {
  testing::MujocoWarningGuard guard;
  MujocoWorld world(testing::WriteTempFile("resting_box.xml", R"(
    <mujoco>
      <option timestep="0.001"/>
      <worldbody>
        <geom name="floor" type="plane" size="0 0 0.05"/>
        <body name="box" pos="0 0 0.05">
          <freejoint/>
          <geom type="box" size="0.05 0.05 0.05" mass="2.0"/>
        </body>
      </worldbody>
    </mujoco>)"));
  world.Step(2000);  // settle
  const int box = mj_name2id(&world.model(), mjOBJ_BODY, "box");
  int contacts = 0;
  // the floor belongs to the world body (id 0): force on the box tree from the world
  const Eigen::Vector3d f_on_box = world.ContactForceOnTree(world.RootBody(box), 0, &contacts);
  EXPECT_GT(contacts, 0);
  EXPECT_NEAR(f_on_box.z(), 2.0 * 9.81, 0.02);  // up, the weight
  EXPECT_NEAR(f_on_box.x(), 0.0, 1e-6);
  EXPECT_NEAR(f_on_box.y(), 0.0, 1e-6);
  EXPECT_TRUE(guard.Warnings(&world.data()).empty());
}

TEST(MujocoWorldTest, ForceIsEqualAndOppositeOnTheOtherBody) {
  testing::MujocoWarningGuard guard;
  // a free box resting on a fixed box: the force on the lower box from the upper one is −weight
  MujocoWorld world(testing::WriteTempFile("stacked.xml", R"(
    <mujoco>
      <option timestep="0.001"/>
      <worldbody>
        <body name="base" pos="0 0 0.05"><geom type="box" size="0.1 0.1 0.05"/></body>
        <body name="top" pos="0 0 0.15">
          <freejoint/>
          <geom type="box" size="0.05 0.05 0.05" mass="1.0"/>
        </body>
      </worldbody>
    </mujoco>)"));
  world.Step(2000);
  const int base = mj_name2id(&world.model(), mjOBJ_BODY, "base");
  const int top = mj_name2id(&world.model(), mjOBJ_BODY, "top");
  const Eigen::Vector3d on_top = world.ContactForceOnTree(world.RootBody(top), base);
  const Eigen::Vector3d on_base = world.ContactForceOnTree(world.RootBody(base), top);
  EXPECT_NEAR(on_top.z(), 9.81, 0.01);
  EXPECT_TRUE(on_base.isApprox(-on_top, 1e-12));
  EXPECT_TRUE(guard.Warnings(&world.data()).empty());
}

}  // namespace
}  // namespace teleop::app
