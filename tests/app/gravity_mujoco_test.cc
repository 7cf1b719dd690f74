// g(q) from the URDF chain against MuJoCo's own inverse dynamics on the shipped MJCF.
#include <gtest/gtest.h>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/sim/mujoco_handles.h"
#include "core/dynamics/gravity.h"
#include "tests/support/mujoco_warning_guard.h"
#include "tests/support/vx300s_reference.h"

namespace teleop::app {
namespace {

TEST(GravityMujocoTest, MatchesMujocoRneAtZeroVelocity) {
  testing::MujocoWarningGuard guard;
  const SerialChain chain = LoadUrdfChain(DefaultUrdfPath());
  const MjModelPtr model = LoadMjcf(SourceTreeRoot() + "/models/vx300s/vx300s.xml");
  const MjDataPtr data = MakeData(*model);
  std::vector<mjtNum> rne(model->nv);
  testing::RandomConfigurations configurations(chain, 21);
  for (int k = 0; k < 100; ++k) {
    const JointVector q = configurations.Next();
    mj_resetData(model.get(), data.get());
    for (int i = 0; i < kNumArmJoints; ++i) {
      const int joint = RequireId(*model, mjOBJ_JOINT, chain.joint(i).name, "joint");
      data->qpos[model->jnt_qposadr[joint]] = q[i];
    }
    data->qpos[6] = 0.035;  // fingers anywhere: their pair's weight acts at a fixed point
    data->qpos[7] = -0.035;
    mj_fwdPosition(model.get(), data.get());
    mj_rne(model.get(), data.get(), 0, rne.data());
    const JointVector g = GravityTorques(chain, q, Eigen::Map<Eigen::Vector3d>(model->opt.gravity));
    for (int i = 0; i < kNumArmJoints; ++i) ASSERT_NEAR(g[i], rne[i], 1e-9) << "joint " << i;
  }
  // zero-pose holding torques (qfrc_bias) of MuJoCo Menagerie's trossen_vx300s model (shoulder
  // −3.956, elbow −3.104 N·m) differ only by the Menagerie's fused gripper; ours must be close
  const JointVector g0 = GravityTorques(chain, JointVector::Zero());
  EXPECT_NEAR(g0[1], -3.956, 0.05);
  EXPECT_NEAR(g0[2], -3.104, 0.05);
  EXPECT_TRUE(guard.Warnings(data.get()).empty());
}

}  // namespace
}  // namespace teleop::app
