#include "core/dynamics/gravity.h"

#include <gtest/gtest.h>

#include "tests/support/allocation_counter.h"
#include "tests/support/vx300s_reference.h"

namespace teleop {
namespace {

// A two-link planar chain (joints 2 and 3 about +Y, everything else massless) whose gravity
// torques are known in closed form.
SerialChain PlanarTwoLink(double m1, double l1, double m2, double c2) {
  std::array<RevoluteJoint, kNumArmJoints> joints;
  for (int i = 0; i < kNumArmJoints; ++i) {
    joints[i].name = "j" + std::to_string(i);
    joints[i].lower_rad = -4;
    joints[i].upper_rad = 4;
    joints[i].axis_J = Eigen::Vector3d::UnitY();
  }
  joints[0].axis_J = Eigen::Vector3d::UnitZ();  // vertical: carries no gravity torque
  joints[1].mass_kg = m1;
  joints[1].p_JC = Eigen::Vector3d(l1, 0, 0);  // point mass at the elbow
  joints[2].X_PJ.translation() = Eigen::Vector3d(l1, 0, 0);
  joints[2].mass_kg = m2;
  joints[2].p_JC = Eigen::Vector3d(c2, 0, 0);
  return SerialChain(joints, Eigen::Isometry3d::Identity(), "b", "e");
}

TEST(GravityTest, PlanarTwoLinkClosedForm) {
  // rotation about +Y by θ tilts +X down: a link along x at angle θ sits at height −l·sin θ
  const double m1 = 1.5, l1 = 0.3, m2 = 0.7, c2 = 0.2, g0 = 9.81;
  const SerialChain chain = PlanarTwoLink(m1, l1, m2, c2);
  JointVector q = JointVector::Zero();
  q[1] = 0.4;
  q[2] = -0.9;
  const JointVector g = GravityTorques(chain, q);
  // holding torque = ∂V/∂q with V = m g h: h1 = −l1 sin q1, h2 = −l1 sin q1 − c2 sin(q1 + q2)
  const double expected_2 = m2 * g0 * (-c2 * std::cos(q[1] + q[2]));
  const double expected_1 =
      m1 * g0 * (-l1 * std::cos(q[1])) + m2 * g0 * (-l1 * std::cos(q[1])) + expected_2;
  EXPECT_NEAR(g[1], expected_1, 1e-14);
  EXPECT_NEAR(g[2], expected_2, 1e-14);
  EXPECT_EQ(g[0], 0.0);
}

TEST(GravityTest, IsTheGradientOfPotentialEnergy) {
  // lumped masses on the published chain geometry
  SerialChain reference = testing::Vx300sReferenceChain();
  std::array<RevoluteJoint, kNumArmJoints> joints = reference.joints();
  for (int i = 0; i < kNumArmJoints; ++i) {
    joints[i].mass_kg = 0.3 + 0.1 * i;
    joints[i].p_JC = Eigen::Vector3d(0.05 * i, 0.01 * (i % 2), -0.02);
  }
  const SerialChain chain(joints, reference.X_LE(), "base_link", "ee_gripper_link");
  auto potential = [&](const JointVector& q) {
    ChainFrames frames;
    chain.ComputeFrames(q, &frames);
    double v = 0.0;
    for (int i = 0; i < kNumArmJoints; ++i) {
      v -= chain.joint(i).mass_kg * kGravity_B.dot(frames.X_BJ[i] * chain.joint(i).p_JC);
    }
    return v;
  };
  testing::RandomConfigurations configurations(chain, 8);
  for (int k = 0; k < 100; ++k) {
    const JointVector q = configurations.Next();
    const JointVector g = GravityTorques(chain, q);
    for (int j = 0; j < kNumArmJoints; ++j) {
      JointVector qp = q, qm = q;
      qp[j] += 1e-6;
      qm[j] -= 1e-6;
      ASSERT_NEAR(g[j], (potential(qp) - potential(qm)) / 2e-6, 1e-7);
    }
  }
}

TEST(GravityTest, DoesNotAllocate) {
  const SerialChain chain = testing::Vx300sReferenceChain();
  testing::AllocationCounter counter;
  JointVector q = JointVector::Constant(0.2);
  for (int k = 0; k < 50; ++k) q += GravityTorques(chain, q) * 1e-6;
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace teleop
