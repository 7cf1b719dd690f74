// MouseStylus: the viewer's mouse as a stylus, through the mapping's inverse.
#include "app/viewer/mouse_stylus.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/mapping/frame_mapping.h"

namespace teleop::app {
namespace {

Eigen::Vector3d Tip(MouseStylus* stylus) {
  StylusSample sample;
  EXPECT_TRUE(stylus->Read(1.5, &sample));
  return sample.p_DS;
}

TEST(MouseStylus, StartsAtTheOriginValidAndFresh) {
  MouseStylus stylus(Eigen::Matrix3d::Identity(), 2.0, HapticDeviceSpec{});
  StylusSample sample;
  ASSERT_TRUE(stylus.Read(3.25, &sample));
  EXPECT_TRUE(sample.valid);
  EXPECT_EQ(sample.t_s, 3.25);  // read now: never stale
  EXPECT_EQ(sample.p_DS, Eigen::Vector3d::Zero());
  EXPECT_FALSE(sample.clutch);
}

TEST(MouseStylus, AMoveInRobotAxesMovesTheTargetByThatMuch) {
  // the Touch preset: the mapping turns the device's axes into the robot's
  const Eigen::Matrix3d R_BD = RotationPreset(RotationPresetKind::kTouchToRobot);
  const double scale = 2.0;
  MouseStylus stylus(R_BD, scale, HapticDeviceSpec{});
  const Eigen::Vector3d dp_B(0.02, -0.01, 0.03);
  stylus.MoveInRobotFrame(dp_B);
  const Eigen::Vector3d p_D = Tip(&stylus);
  // the mapping's own direction, p_B = R_BD·(S·p_D) + p_BD, gives the move back
  EXPECT_TRUE((R_BD * (scale * p_D)).isApprox(dp_B, 1e-12)) << (R_BD * (scale * p_D)).transpose();
  EXPECT_NEAR(p_D.norm(), dp_B.norm() / scale, 1e-12);
}

TEST(MouseStylus, TheTipStaysInsideTheDevicesWorkspace) {
  HapticDeviceSpec spec;
  MouseStylus stylus(Eigen::Matrix3d::Identity(), 1.0, spec);
  stylus.Move(Eigen::Vector3d(1.0, -1.0, 0.01));
  const Eigen::Vector3d p_D = Tip(&stylus);
  EXPECT_EQ(p_D.x(), spec.workspace_m.x());
  EXPECT_EQ(p_D.y(), -spec.workspace_m.y());
  EXPECT_DOUBLE_EQ(p_D.z(), 0.01);
  // a non-finite move is ignored
  stylus.Move(Eigen::Vector3d(std::nan(""), 0, 0));
  EXPECT_EQ(Tip(&stylus), p_D);
}

TEST(MouseStylus, TheClutchTogglesAndTravelsWithThePose) {
  MouseStylus stylus(Eigen::Matrix3d::Identity(), 1.0, HapticDeviceSpec{});
  stylus.ToggleClutch();
  StylusSample sample;
  stylus.Read(0.0, &sample);
  EXPECT_TRUE(sample.clutch);
  EXPECT_TRUE(stylus.Current().clutch);
  stylus.ToggleClutch();
  stylus.Read(0.0, &sample);
  EXPECT_FALSE(sample.clutch);
}

TEST(MouseStylus, TheForceIsClampedAndNeverNonFinite) {
  HapticDeviceSpec spec;
  MouseStylus stylus(Eigen::Matrix3d::Identity(), 1.0, spec);
  stylus.WriteForce(0.0, Eigen::Vector3d(0.0, 30.0, 0.0));
  EXPECT_NEAR(stylus.force_D().norm(), spec.max_force_n, 1e-12);
  EXPECT_LE(stylus.force_D().norm(), spec.max_force_n);
  stylus.WriteForce(0.0, Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0.0, 0.0));
  EXPECT_EQ(stylus.force_D(), Eigen::Vector3d::Zero());
}

}  // namespace
}  // namespace teleop::app
