#include "core/kinematics/serial_chain.h"

#include <gtest/gtest.h>

#include "tests/support/allocation_counter.h"
#include "tests/support/vx300s_reference.h"

namespace teleop {
namespace {

using testing::RandomConfigurations;
using testing::Vx300sFkReferences;
using testing::Vx300sReferenceChain;

JointVector ToJoints(const std::array<double, 6>& q) { return JointVector(q.data()); }

TEST(SerialChainTest, ForwardMatchesPublishedVectors) {
  const SerialChain chain = Vx300sReferenceChain();
  for (const auto& ref : Vx300sFkReferences()) {
    SCOPED_TRACE(ref.name);
    const Eigen::Isometry3d X_BE = chain.Forward(ToJoints(ref.q));
    EXPECT_LT((X_BE.translation() - ref.p_BE).norm(), 1e-6);
    Eigen::Quaterniond quat(X_BE.linear());
    if (quat.w() < 0) quat.coeffs() = -quat.coeffs();  // up to sign
    EXPECT_LT((quat.coeffs() - ref.R_BE.coeffs()).cwiseAbs().maxCoeff(), 1e-6);
  }
}

TEST(SerialChainTest, HomeIsTheProductOfExponentialsHomeMatrix) {
  // Modern Robotics description: M = [I, (0.536494, 0, 0.42705)] exactly.
  const Eigen::Isometry3d X_BE = Vx300sReferenceChain().Forward(JointVector::Zero());
  EXPECT_NEAR(X_BE.translation().x(), 0.536494, 1e-15);
  EXPECT_NEAR(X_BE.translation().z(), 0.42705, 1e-15);
  EXPECT_TRUE(X_BE.linear().isIdentity(1e-15));
}

// Central differences of FK: linear rows from p(q), angular rows from Ṙ·Rᵀ.
Jacobian6d FiniteDifferenceJacobian(const SerialChain& chain, const JointVector& q, double h) {
  Jacobian6d J;
  const Eigen::Matrix3d R = chain.Forward(q).linear();
  for (int i = 0; i < kNumArmJoints; ++i) {
    JointVector qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const Eigen::Isometry3d Xp = chain.Forward(qp), Xm = chain.Forward(qm);
    J.block<3, 1>(0, i) = (Xp.translation() - Xm.translation()) / (2 * h);
    const Eigen::Matrix3d W = (Xp.linear() - Xm.linear()) / (2 * h) * R.transpose();
    J.block<3, 1>(3, i) =
        Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1)) / 2;
  }
  return J;
}

TEST(SerialChainTest, JacobianMatchesCentralDifferences) {
  const SerialChain chain = Vx300sReferenceChain();
  RandomConfigurations configurations(chain, /*seed=*/42);
  for (int k = 0; k < 100; ++k) {
    const JointVector q = configurations.Next();
    const Jacobian6d J = chain.Jacobian(q);
    const Jacobian6d J_fd = FiniteDifferenceJacobian(chain, q, 1e-6);
    ASSERT_LT((J - J_fd).cwiseAbs().maxCoeff(), 1e-6) << "q = " << q.transpose();
  }
}

TEST(SerialChainTest, CombinedCallAgreesWithSeparateCalls) {
  const SerialChain chain = Vx300sReferenceChain();
  RandomConfigurations configurations(chain, 7);
  const JointVector q = configurations.Next();
  Eigen::Isometry3d X_BE;
  Jacobian6d J;
  chain.ForwardAndJacobian(q, &X_BE, &J);
  EXPECT_TRUE(X_BE.isApprox(chain.Forward(q), 0));
  EXPECT_TRUE(J.isApprox(chain.Jacobian(q), 0));
}

TEST(SerialChainTest, JointFramesEndAtTheTip) {
  const SerialChain chain = Vx300sReferenceChain();
  ChainFrames frames;
  chain.ComputeFrames(JointVector::Zero(), &frames);
  // at zero every frame is translated only: the wrist_rotate axis sits at x = 0.35955 + 0.069744
  EXPECT_NEAR(frames.X_BJ[5].translation().x(), 0.429294, 1e-15);
  EXPECT_NEAR(frames.X_BJ[5].translation().z(), 0.42705, 1e-15);
  EXPECT_NEAR((frames.X_BE.translation() - frames.X_BJ[5].translation()).x(), 0.1072, 1e-15);
}

TEST(SerialChainTest, ForwardAndJacobianDoNotAllocate) {
  const SerialChain chain = Vx300sReferenceChain();
  JointVector q = JointVector::Constant(0.3);
  Eigen::Isometry3d X_BE;
  Jacobian6d J;
  testing::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    chain.ForwardAndJacobian(q, &X_BE, &J);
    X_BE = chain.Forward(q);
    J = chain.Jacobian(q);
    q[k % 6] += 1e-3;
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(SerialChainTest, WithinLimitsRejectsOutOfRangeAndNaN) {
  const SerialChain chain = Vx300sReferenceChain();
  JointVector q = JointVector::Zero();
  EXPECT_TRUE(chain.WithinLimits(q));
  q[1] = -1.86;  // shoulder lower limit is -106° = -1.85005
  EXPECT_FALSE(chain.WithinLimits(q));
  q[1] = std::nan("");
  EXPECT_FALSE(chain.WithinLimits(q));
}

TEST(SerialChainTest, RejectsNonUnitAxisAndReversedLimits) {
  std::array<RevoluteJoint, kNumArmJoints> joints;
  for (auto& j : joints) {
    j.name = "j";
    j.lower_rad = -1;
    j.upper_rad = 1;
  }
  joints[2].axis_J = Eigen::Vector3d(0, 2, 0);
  EXPECT_THROW(SerialChain(joints, Eigen::Isometry3d::Identity(), "b", "e"), std::invalid_argument);
  joints[2].axis_J = Eigen::Vector3d::UnitY();
  joints[4].lower_rad = 2;
  EXPECT_THROW(SerialChain(joints, Eigen::Isometry3d::Identity(), "b", "e"), std::invalid_argument);
}

TEST(SerialChainTest, GeneralAxisAndRotatedOffsetsAgreeWithDifferences) {
  // A chain off the fast paths: tilted axes and rotated joint offsets.
  std::array<RevoluteJoint, kNumArmJoints> joints;
  for (int i = 0; i < kNumArmJoints; ++i) {
    joints[i].name = "j" + std::to_string(i);
    joints[i].lower_rad = -3;
    joints[i].upper_rad = 3;
    joints[i].axis_J = Eigen::Vector3d(0.3 * i, 1.0, -0.2).normalized();
    joints[i].X_PJ = Eigen::Translation3d(0.1, 0.02 * i, 0.05) *
                     Eigen::AngleAxisd(0.4 + i, Eigen::Vector3d(1, 1, 0).normalized());
  }
  const SerialChain chain(joints, Eigen::Isometry3d(Eigen::Translation3d(0.05, 0, 0)), "b", "e");
  RandomConfigurations configurations(chain, 3);
  for (int k = 0; k < 20; ++k) {
    const JointVector q = configurations.Next();
    EXPECT_LT((chain.Jacobian(q) - FiniteDifferenceJacobian(chain, q, 1e-6)).cwiseAbs().maxCoeff(),
              1e-6);
  }
}

}  // namespace
}  // namespace teleop
