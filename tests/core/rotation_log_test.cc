#include "core/ik/rotation_log.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

namespace teleop {
namespace {

Eigen::Matrix3d Rotation(double angle_rad, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
}

TEST(RotationLogTest, IdentityIsZero) {
  EXPECT_EQ(RotationLog(Eigen::Matrix3d::Identity()), Eigen::Vector3d::Zero());
}

TEST(RotationLogTest, TurnsAboutPrincipalAxes) {
  // below π/2 (skew part), and beyond it (symmetric part)
  EXPECT_LT((RotationLog(Rotation(0.3, Eigen::Vector3d::UnitZ())) - Eigen::Vector3d(0, 0, 0.3))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  EXPECT_LT((RotationLog(Rotation(-1.2, Eigen::Vector3d::UnitX())) - Eigen::Vector3d(-1.2, 0, 0))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
  EXPECT_LT((RotationLog(Rotation(2.5, Eigen::Vector3d::UnitY())) - Eigen::Vector3d(0, 2.5, 0))
                .cwiseAbs()
                .maxCoeff(),
            1e-15);
}

TEST(RotationLogTest, HalfTurnAboutADiagonalAxis) {
  // R = 2·a·aᵀ − I has no skew part; the axis must come from the symmetric part. (The shortcut
  // a ≈ (π/2)·(diag R + 1) would give (π/2, π/2, 0) here, of length 2.22 instead of π.)
  const Eigen::Vector3d a = Eigen::Vector3d(1, 1, 0).normalized();
  const Eigen::Matrix3d R = 2.0 * a * a.transpose() - Eigen::Matrix3d::Identity();
  const Eigen::Vector3d w = RotationLog(R);
  EXPECT_NEAR(w.norm(), M_PI, 1e-15);
  EXPECT_LT(w.normalized().cross(a).norm(), 1e-15);
  // either sign is a logarithm of a half turn; both map back onto R
  EXPECT_TRUE(Rotation(w.norm(), w).isApprox(R, 1e-15));
}

TEST(RotationLogTest, JustShortOfAHalfTurnKeepsItsSign) {
  const Eigen::Vector3d a = Eigen::Vector3d(1, 2, 3).normalized();
  const double angle = M_PI - 1e-9;
  const Eigen::Vector3d w = RotationLog(Rotation(angle, a));
  EXPECT_LT((w - angle * a).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::Vector3d w_negative = RotationLog(Rotation(-angle, a));
  EXPECT_LT((w_negative + angle * a).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(RotationLogTest, TinyAngleKeepsRelativePrecision) {
  const Eigen::Vector3d a(0.6, 0.0, 0.8);
  const Eigen::Vector3d w = RotationLog(Rotation(1e-10, a));
  EXPECT_LT((w - 1e-10 * a).norm(), 1e-10 * 1e-14);
}

TEST(RotationLogTest, InvertsTheExponentialOverTheWholeRange) {
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> angle(0.0, M_PI);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Vector3d a = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const double theta = angle(rng);
    const Eigen::Vector3d w = RotationLog(Rotation(theta, a));
    ASSERT_LT((w - theta * a).cwiseAbs().maxCoeff(), 1e-12) << "θ = " << theta;
  }
}

}  // namespace
}  // namespace teleop
