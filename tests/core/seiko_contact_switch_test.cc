// When the teleoperated SEIKO presses and how hard: onset from the measured force, the push
// depth as the target normal force, release, re-arming, and the force loop with its anti-windup.
#include "core/ik/seiko_contact_switch.h"

#include <gtest/gtest.h>

#include <cmath>

namespace teleop {
namespace {

RobotState Touching(const Eigen::Vector3d& p_BE, const Eigen::Vector3d& f_B) {
  RobotState s;
  s.valid = true;
  s.X_BE.translation() = p_BE;
  s.f_contact_B = f_B;
  s.in_contact = f_B.norm() > 0.0;
  return s;
}

const Eigen::Vector3d kSurface(0.4, 0.0, 0.1);

TEST(SeikoContactSwitch, AFirmMeasuredContactStartsOneAtThePointAndNormalMeasured) {
  SeikoContactSwitch sw(SeikoContactSwitchParams{});
  SeikoContact req;
  sw.Update(1e-3, Touching(kSurface, {0, 0, 0.4}), kSurface, 0.0, &req);  // below onset (0.5 N)
  EXPECT_FALSE(req.enabled);
  const Eigen::Vector3d f(0.0, 0.6, 0.8);  // a tilted surface, 1 N
  sw.Update(1e-3, Touching(kSurface, f), kSurface, 0.0, &req);
  ASSERT_TRUE(req.enabled);
  EXPECT_LT((req.R_BC.col(2) - f).norm(), 1e-12);
  EXPECT_LT((req.R_BC.transpose() * req.R_BC - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(req.R_BC.determinant(), 1.0, 1e-12);
  EXPECT_EQ(req.p_BC_target, kSurface);
}

TEST(SeikoContactSwitch, ThePushBeyondTheSurfaceIsTheTargetForceUpToItsCap) {
  SeikoContactSwitchParams p;
  p.force_gain_per_s = 0.0;  // open loop: the request is the operator's target
  SeikoContactSwitch sw(p);
  SeikoContact req;
  sw.Update(1e-3, Touching(kSurface, {0, 0, 1}), kSurface, 0.0, &req);
  // 1 cm below the surface: 400 N/m · (0.01 − 0.003) m = 2.8 N
  sw.Update(1e-3, Touching(kSurface, {0, 0, 1}), kSurface - Eigen::Vector3d(0, 0, 0.01), 0.0, &req);
  EXPECT_NEAR(sw.depth_m(), 0.01, 1e-15);
  EXPECT_NEAR(req.target_normal_force_n, 2.8, 1e-12);
  // inside the deadband nothing; far below, the cap
  sw.Update(1e-3, Touching(kSurface, {0, 0, 1}), kSurface - Eigen::Vector3d(0, 0, 0.002), 0.0,
            &req);
  EXPECT_EQ(req.target_normal_force_n, 0.0);
  EXPECT_TRUE(req.enabled);
  sw.Update(1e-3, Touching(kSurface, {0, 0, 1}), kSurface - Eigen::Vector3d(0, 0, 1.0), 0.0, &req);
  EXPECT_EQ(req.target_normal_force_n, p.max_target_force_n);
  // a sideways target does not push
  sw.Update(1e-3, Touching(kSurface, {0, 0, 1}), kSurface + Eigen::Vector3d(0.05, 0, 0), 0.0, &req);
  EXPECT_EQ(req.target_normal_force_n, 0.0);
}

TEST(SeikoContactSwitch, TheTargetAboveTheSurfaceEndsItAndOnlyALowForceReArms) {
  SeikoContactSwitch sw(SeikoContactSwitchParams{});
  SeikoContact req;
  sw.Update(1e-3, Touching(kSurface, {0, 0, 1}), kSurface, 0.0, &req);
  ASSERT_TRUE(req.enabled);
  sw.Update(1e-3, Touching(kSurface, {0, 0, 1}), kSurface + Eigen::Vector3d(0, 0, 0.0019), 0.0,
            &req);
  EXPECT_TRUE(req.enabled);  // within the 2 mm release margin
  sw.Update(1e-3, Touching(kSurface, {0, 0, 1}), kSurface + Eigen::Vector3d(0, 0, 0.0021), 0.0,
            &req);
  EXPECT_FALSE(req.enabled);
  EXPECT_EQ(req.target_normal_force_n, 0.0);
  // still pressing while the force is released: no new contact until it falls below 0.25 N
  sw.Update(1e-3, Touching(kSurface, {0, 0, 0.8}), kSurface, 0.0, &req);
  EXPECT_FALSE(req.enabled);
  sw.Update(1e-3, Touching(kSurface, {0, 0, 0.2}), kSurface, 0.0, &req);
  sw.Update(1e-3, Touching(kSurface, {0, 0, 0.6}), kSurface, 0.0, &req);
  EXPECT_TRUE(req.enabled);
}

TEST(SeikoContactSwitch, TheForceLoopIntegratesOnlyOnceSeikoHasCaughtUp) {
  SeikoContactSwitchParams p;
  p.force_gain_per_s = 2.0;
  p.max_force_correction_n = 1.0;
  SeikoContactSwitch sw(p);
  SeikoContact req;
  const Eigen::Vector3d target = kSurface - Eigen::Vector3d(0, 0, 0.013);  // 4 N
  sw.Update(1e-3, Touching(kSurface, {0, 0, 3}), target, 0.0, &req);
  EXPECT_NEAR(req.target_normal_force_n, 4.0, 1e-12);  // the onset tick: nothing integrated
  // SEIKO still far from 4 N (rate-limited): no integration, however low the measured force
  for (int k = 0; k < 100; ++k) sw.Update(1e-3, Touching(kSurface, {0, 0, 3}), target, 1.0, &req);
  EXPECT_NEAR(req.target_normal_force_n, 4.0, 1e-12);
  // caught up: 0.1 s of a 1 N shortfall adds 2/s · 1 N · 0.1 s = 0.2 N
  double lambda = 4.0;
  for (int k = 0; k < 100; ++k) {
    sw.Update(1e-3, Touching(kSurface, {0, 0, 3}), target, lambda, &req);
    lambda = req.target_normal_force_n;  // SEIKO follows exactly
  }
  EXPECT_NEAR(req.target_normal_force_n, 4.2, 1e-9);
  EXPECT_NEAR(sw.measured_normal_force_n(), 3.0, 1e-12);
  EXPECT_NEAR(sw.target_normal_force_n(), 4.0, 1e-12);
  // bounded by c_max
  for (int k = 0; k < 5000; ++k) {
    sw.Update(1e-3, Touching(kSurface, {0, 0, 3}), target, lambda, &req);
    lambda = req.target_normal_force_n;
  }
  EXPECT_NEAR(req.target_normal_force_n, 5.0, 1e-9);
  // no push, no correction
  sw.Update(1e-3, Touching(kSurface, {0, 0, 3}), kSurface, lambda, &req);
  EXPECT_EQ(req.target_normal_force_n, 0.0);
}

TEST(SeikoContactSwitch, BrokenMeasurementsNeverStartAContact) {
  SeikoContactSwitch sw(SeikoContactSwitchParams{});
  SeikoContact req;
  sw.Update(1e-3, Touching(kSurface, {0, 0, NAN}), kSurface, 0.0, &req);
  EXPECT_FALSE(req.enabled);
  RobotState invalid = Touching(kSurface, {0, 0, 5});
  invalid.valid = false;
  sw.Update(1e-3, invalid, kSurface, 0.0, &req);
  EXPECT_FALSE(req.enabled);
  RobotState far = Touching({INFINITY, 0, 0}, {0, 0, 5});
  sw.Update(1e-3, far, kSurface, 0.0, &req);
  EXPECT_FALSE(req.enabled);
}

TEST(SeikoContactSwitch, ValidateNamesTheField) {
  SeikoContactSwitchParams p;
  p.push_stiffness_n_per_m = -1;
  EXPECT_NE(p.Validate().find("push_stiffness_n_per_m"), std::string::npos);
  EXPECT_THROW(SeikoContactSwitch{p}, std::invalid_argument);
  p = {};
  p.force_gain_per_s = NAN;
  EXPECT_NE(p.Validate().find("force_gain_per_s"), std::string::npos);
}

}  // namespace
}  // namespace teleop
