#include "core/kinematics/touch_kinematics.h"

#include <gtest/gtest.h>

#include <random>

namespace teleop {
namespace {

TEST(TouchKinematicsTest, ZeroAnglesPutTheGimbalAtTheOrigin) {
  const TouchKinematics touch;
  EXPECT_TRUE(touch.Forward(Eigen::Vector3d::Zero()).isZero(1e-15));
}

TEST(TouchKinematicsTest, JacobianAtZeroIsTheLinkLengths) {
  // at θ = 0: ∂x/∂θ1 = −l1, ∂y/∂θ2 = l1, ∂z/∂θ3 = l2, all else 0
  const TouchKinematics touch(TouchKinematicsParams{0.134, 0.1325});
  Eigen::Matrix3d expected;
  expected << -0.134, 0, 0, 0, 0.134, 0, 0, 0, 0.1325;
  EXPECT_TRUE(touch.Jacobian(Eigen::Vector3d::Zero()).isApprox(expected, 1e-15));
}

TEST(TouchKinematicsTest, KnownPose) {
  // θ2 = π/2 lifts the upper arm vertical: reach l2·sin θ3 = 0, height l1 + (l2 − l2) = l1
  const TouchKinematics touch(TouchKinematicsParams{0.134, 0.1325});
  const Eigen::Vector3d p = touch.Forward(Eigen::Vector3d(0.0, M_PI / 2, 0.0));
  EXPECT_NEAR(p.x(), 0.0, 1e-15);
  EXPECT_NEAR(p.y(), 0.134, 1e-15);
  EXPECT_NEAR(p.z(), -0.134, 1e-15);
}

TEST(TouchKinematicsTest, JacobianMatchesCentralDifferences) {
  const TouchKinematics touch;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-1.0, 1.5);
  const double h = 1e-6;
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d theta(angle(rng), angle(rng), angle(rng));
    Eigen::Matrix3d J_fd;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d tp = theta, tm = theta;
      tp[i] += h;
      tm[i] -= h;
      J_fd.col(i) = (touch.Forward(tp) - touch.Forward(tm)) / (2 * h);
    }
    ASSERT_LT((touch.Jacobian(theta) - J_fd).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(TouchKinematicsTest, MotorTorquesDoTheSameWorkAsTheTipForce) {
  // virtual work: τ·δθ = f·δp for a small joint motion
  const TouchKinematics touch;
  const Eigen::Vector3d theta(0.2, 0.4, -0.3), dtheta(1e-7, -2e-7, 3e-7), f_D(1.0, -2.0, 0.5);
  const Eigen::Vector3d tau = touch.MotorTorques(theta, f_D);
  const Eigen::Vector3d dp = touch.Forward(theta + dtheta) - touch.Forward(theta);
  EXPECT_NEAR(tau.dot(dtheta), f_D.dot(dp), 1e-12);
  EXPECT_TRUE(tau.isApprox(touch.Jacobian(theta).transpose() * f_D, 1e-15));
}

TEST(TouchKinematicsTest, RejectsBadLinkLengths) {
  EXPECT_FALSE((TouchKinematicsParams{0.0, 0.13}.Validate().empty()));
  EXPECT_FALSE((TouchKinematicsParams{0.13, std::nan("")}.Validate().empty()));
  EXPECT_THROW(TouchKinematics(TouchKinematicsParams{-1, 0.1}), std::invalid_argument);
}

}  // namespace
}  // namespace teleop
