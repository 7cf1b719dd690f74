#include "core/mapping/frame_mapping.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/allocation_counter.h"

namespace teleop {
namespace {

const Eigen::Matrix3d kI = Eigen::Matrix3d::Identity();

TEST(FrameMappingTest, TouchPresetMapsDeviceAxesToRobotAxes) {
  // device +X right -> robot -Y; +Y up -> +Z; +Z toward the user -> -X (operator behind the robot,
  // facing its way)
  const Eigen::Matrix3d R = RotationPreset(RotationPresetKind::kTouchToRobot);
  EXPECT_EQ(R * Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY());
  EXPECT_EQ(R * Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ());
  EXPECT_EQ(R * Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX());
  EXPECT_DOUBLE_EQ(R.determinant(), 1.0);
  EXPECT_EQ(RotationPreset(RotationPresetKind::kIdentity), kI);
}

TEST(FrameMappingTest, MapsScaledRotatedAndOffset) {
  FrameMapping mapping(FrameMappingParams{});  // S = 2, T = (0.30, 0, 0.20)
  Eigen::Isometry3d X;
  ASSERT_TRUE(mapping.Map({0.01, 0.02, -0.03}, kI, false, &X).ok());
  // R·(2·p) = R·(0.02, 0.04, −0.06) = (0.06, −0.02, 0.04)
  EXPECT_TRUE(X.translation().isApprox(Eigen::Vector3d(0.36, -0.02, 0.24), 1e-15));
}

TEST(FrameMappingTest, AnchorPutsTheFirstTargetOnTheArm) {
  FrameMapping mapping(FrameMappingParams{});
  Eigen::Isometry3d X_BE = Eigen::Isometry3d::Identity();
  X_BE.translation() << 0.4, 0.1, 0.3;
  X_BE.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Vector3d p_DS(0.02, -0.01, 0.03);
  mapping.Anchor(p_DS, kI, X_BE);
  Eigen::Isometry3d X;
  mapping.Map(p_DS, kI, false, &X);
  EXPECT_TRUE(X.isApprox(X_BE, 1e-15));
  // then motion maps with the scale and rotation: 1 cm up on the stylus is 2 cm up for the arm
  mapping.Map(p_DS + Eigen::Vector3d(0, 0.01, 0), kI, false, &X);
  EXPECT_TRUE(X.translation().isApprox(X_BE.translation() + Eigen::Vector3d(0, 0, 0.02), 1e-15));
}

TEST(FrameMappingTest, ClutchHoldsTheTargetAndReleaseDoesNotJump) {
  FrameMapping mapping(FrameMappingParams{});
  Eigen::Isometry3d X, held;
  mapping.Map({0, 0, 0}, kI, false, &X);
  mapping.Map({0.01, 0, 0}, kI, false, &held);
  // held: the stylus travels 5 cm while the target stays
  mapping.Map({0.03, 0, 0}, kI, true, &X);
  EXPECT_TRUE(X.isApprox(held, 0));
  mapping.Map({0.06, 0, 0}, kI, true, &X);
  EXPECT_TRUE(X.isApprox(held, 0));
  EXPECT_TRUE(mapping.clutch_held());
  // released: the target continues from where it was held
  mapping.Map({0.06, 0, 0}, kI, false, &X);
  EXPECT_TRUE(X.translation().isApprox(held.translation(), 1e-15));
  mapping.Map({0.07, 0, 0}, kI, false, &X);
  // 1 cm of device +X is 2 cm of robot −Y
  EXPECT_TRUE(X.translation().isApprox(held.translation() + Eigen::Vector3d(0, -0.02, 0), 1e-15));
}

TEST(FrameMappingTest, WorkspaceClampActsOnTheOutputOnly) {
  FrameMappingParams params;
  params.workspace_max_m.z() = 0.30;
  FrameMapping mapping(params);
  Eigen::Isometry3d X;
  // device +Y 0.1 m -> robot z = 0.20 + 0.2 = 0.40, above the 0.30 ceiling
  const Status s = mapping.Map({0, 0.1, 0}, kI, false, &X);
  EXPECT_EQ(s.code, StatusCode::kLimited);
  EXPECT_DOUBLE_EQ(X.translation().z(), 0.30);
  // coming back inside gives the true mapped point again
  EXPECT_TRUE(mapping.Map({0, 0.02, 0}, kI, false, &X).ok());
  EXPECT_NEAR(X.translation().z(), 0.24, 1e-15);
}

TEST(FrameMappingTest, RelativeOrientationFollowsTheStylusInRobotAxes) {
  FrameMappingParams params;
  params.map_orientation = true;
  FrameMapping mapping(params);
  Eigen::Isometry3d X_BE = Eigen::Isometry3d::Identity();
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  mapping.Anchor(Eigen::Vector3d::Zero(), R0, X_BE);
  Eigen::Isometry3d X;
  mapping.Map(Eigen::Vector3d::Zero(), R0, false, &X);
  // a 0.3 rad turn about device +Y (up) is a 0.3 rad turn about robot +Z
  const Eigen::Matrix3d R1 =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix() * R0;
  mapping.Map(Eigen::Vector3d::Zero(), R1, false, &X);
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(X.linear().isApprox(expected, 1e-14));
}

TEST(FrameMappingTest, FixedOrientationIgnoresStylusRotation) {
  FrameMapping mapping(FrameMappingParams{});
  Eigen::Isometry3d X_BE = Eigen::Isometry3d::Identity();
  X_BE.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  mapping.Anchor(Eigen::Vector3d::Zero(), kI, X_BE);
  Eigen::Isometry3d X;
  mapping.Map(Eigen::Vector3d::Zero(),
              Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix(), false, &X);
  EXPECT_TRUE(X.linear().isApprox(X_BE.linear(), 0));
}

TEST(FrameMappingTest, NonFiniteSampleHoldsTheTarget) {
  FrameMapping mapping(FrameMappingParams{});
  Eigen::Isometry3d X, held;
  mapping.Map({0.01, 0, 0}, kI, false, &held);
  EXPECT_EQ(mapping.Map({NAN, 0, 0}, kI, false, &X).code, StatusCode::kNonFiniteInput);
  EXPECT_TRUE(X.isApprox(held, 0));
  Eigen::Matrix3d bad = kI;
  bad(1, 1) = INFINITY;
  EXPECT_EQ(mapping.Map({0, 0, 0}, bad, false, &X).code, StatusCode::kNonFiniteInput);
  EXPECT_TRUE(X.isApprox(held, 0));
}

TEST(FrameMappingTest, ForcesGoBackThroughTheTransposeAndForceScale) {
  FrameMappingParams params;
  params.force_scale = 2.0;
  const FrameMapping mapping(params);
  // the arm blocked behind a target that moved forward: f_B along −X pushes the hand toward
  // the user (+Z_D), halved by the force scale
  EXPECT_TRUE(mapping.ForceToDevice({-1, 0, 0}).isApprox(Eigen::Vector3d(0, 0, 0.5), 1e-15));
  EXPECT_TRUE(mapping.VelocityToRobot({0, 0.1, 0}).isApprox(Eigen::Vector3d(0, 0, 0.2), 1e-15));
}

TEST(FrameMappingTest, ValidateNamesTheProblem) {
  FrameMappingParams p;
  EXPECT_TRUE(p.Validate().empty());
  p.R_BD = Eigen::Vector3d(1, 1, -1).asDiagonal();  // a reflection
  EXPECT_NE(p.Validate().find("determinant"), std::string::npos);
  p = FrameMappingParams{};
  p.scale = 0;
  EXPECT_NE(p.Validate().find("scale"), std::string::npos);
  p = FrameMappingParams{};
  p.workspace_min_m.x() = 1.0;
  EXPECT_NE(p.Validate().find("workspace"), std::string::npos);
  EXPECT_THROW(FrameMapping{p}, std::invalid_argument);
}

TEST(FrameMappingTest, PropertyOutputFiniteAndInsideTheWorkspace) {
  FrameMappingParams params;
  params.map_orientation = true;
  FrameMapping mapping(params);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> pick(0, 9);
  Eigen::Isometry3d X;
  testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    if (pick(rng) == 0) p[k % 3] = (k % 2) ? NAN : INFINITY;
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d(u(rng), u(rng), 1).normalized())
            .toRotationMatrix();
    mapping.Map(p, R, pick(rng) < 2, &X);
    ASSERT_TRUE(X.matrix().allFinite());
    ASSERT_TRUE((X.translation().array() >= params.workspace_min_m.array()).all());
    ASSERT_TRUE((X.translation().array() <= params.workspace_max_m.array()).all());
    ASSERT_LT((X.linear().transpose() * X.linear() - kI).norm(), 1e-9);
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace teleop
