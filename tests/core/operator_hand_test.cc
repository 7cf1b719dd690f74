#include "core/input/operator_hand.h"

#include <gtest/gtest.h>

namespace teleop {
namespace {

TEST(OperatorHandTest, FollowsAHeldIntentionToRest) {
  OperatorHand hand(OperatorHandParams{});
  hand.Reset(Eigen::Vector3d::Zero());
  const Eigen::Vector3d target(0.01, -0.02, 0.005);
  for (int k = 0; k < 5000; ++k) {
    hand.Step(1e-3, target, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  }
  EXPECT_TRUE(hand.position_D().isApprox(target, 1e-9));
  EXPECT_LT(hand.velocity_D().norm(), 1e-8);
}

TEST(OperatorHandTest, ASteadyDeviceForceDeflectsTheHandByFOverK) {
  // statics: K_h·(x_i − x) + f = 0 → x = x_i + f/K_h (300 N/m, 1.5 N → 5 mm)
  OperatorHand hand(OperatorHandParams{});
  hand.Reset(Eigen::Vector3d::Zero());
  const Eigen::Vector3d f(0, 0, 1.5);
  for (int k = 0; k < 5000; ++k)
    hand.Step(1e-3, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), f);
  EXPECT_NEAR(hand.position_D().z(), 0.005, 1e-9);
}

TEST(OperatorHandTest, OneStepIsSemiImplicitEuler) {
  OperatorHandParams params{0.5, 200.0, 4.0};
  OperatorHand hand(params);
  hand.Reset(Eigen::Vector3d(0.01, 0, 0));
  hand.Step(0.002, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(0.2, 0, 0));
  // a = (200·(−0.01) + 4·0.1 + 0.2)/0.5 = −2.8; v = −0.0056; x = 0.01 − 0.0000112
  EXPECT_NEAR(hand.velocity_D().x(), -0.0056, 1e-15);
  EXPECT_NEAR(hand.position_D().x(), 0.01 - 0.0000112, 1e-15);
}

TEST(OperatorHandTest, NonFiniteInputKeepsState) {
  OperatorHand hand(OperatorHandParams{});
  hand.Reset(Eigen::Vector3d(0.01, 0, 0));
  EXPECT_EQ(
      hand.Step(1e-3, Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero())
          .code,
      StatusCode::kNonFiniteInput);
  EXPECT_EQ(
      hand.Step(0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero())
          .code,
      StatusCode::kNonFiniteInput);
  EXPECT_EQ(hand.position_D(), Eigen::Vector3d(0.01, 0, 0));
  EXPECT_FALSE((OperatorHandParams{0, 300, 5}.Validate().empty()));
}

}  // namespace
}  // namespace teleop
