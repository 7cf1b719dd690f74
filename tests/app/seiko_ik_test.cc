// SEIKO on the ViperX 300s chain from the shipped URDF (real masses): free-space pose tracking,
// a contact that builds the target force while the contact point stays put, limits, equilibrium.
#include "core/ik/seiko_ik.h"

#include <gtest/gtest.h>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "core/dynamics/gravity.h"
#include "core/dynamics/static_derivatives.h"
#include "tests/support/allocation_counter.h"

namespace teleop {
namespace {

const JointVector kToolDownOverBox =
    (JointVector() << 0, 0.137814, -0.174219, 0, 1.607202, 0).finished();

class SeikoIkTest : public ::testing::Test {
 protected:
  SeikoIkTest() : chain_(app::LoadUrdfChain(app::DefaultUrdfPath())) {}
  SerialChain chain_;
  SeikoParams params_;
};

TEST_F(SeikoIkTest, FreeModeReachesAPoseStepWithGravityAsTheTorque) {
  params_.posture_rad = kToolDownOverBox;  // the posture reference near the working pose
  SeikoIk seiko(chain_, params_);
  seiko.Reset(kToolDownOverBox);
  Eigen::Isometry3d target = chain_.Forward(kToolDownOverBox);
  target.translation() += Eigen::Vector3d(0.03, -0.04, 0.02);  // a 5.4 cm step
  SeikoOutput out;
  for (int k = 0; k < 2000; ++k) ASSERT_TRUE(seiko.Step(target, SeikoContact{}, &out).ok());
  const Eigen::Isometry3d X = chain_.Forward(out.q_d);
  EXPECT_LT((X.translation() - target.translation()).norm(), 1e-3);
  EXPECT_LT(Eigen::AngleAxisd(X.linear().transpose() * target.linear()).angle(), 1e-2);
  EXPECT_LT(out.lambda_C.norm(), 1e-12);  // free: no contact force
  // free of contact the equilibrium torque is gravity
  EXPECT_LT((out.tau_d - GravityTorques(chain_, out.q_d)).cwiseAbs().maxCoeff(), 1e-5);
}

TEST_F(SeikoIkTest, FreeModeFollowsASmoothTargetWithTheEquilibriumHeld) {
  // a 5 cm circle at 0.2 Hz, as a teleoperated target moves: one SEIKO step per 1 ms tick
  params_.posture_rad = kToolDownOverBox;
  SeikoIk seiko(chain_, params_);
  seiko.Reset(kToolDownOverBox);
  const Eigen::Isometry3d X0 = chain_.Forward(kToolDownOverBox);
  SeikoOutput out;
  double worst_residual = 0.0, worst_error = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double t = 1e-3 * k, w = 2 * M_PI * 0.2;
    Eigen::Isometry3d target = X0;
    target.translation() += 0.05 * Eigen::Vector3d(std::cos(w * t) - 1.0, std::sin(w * t), 0);
    ASSERT_TRUE(seiko.Step(target, SeikoContact{}, &out).ok());
    worst_residual = std::max(worst_residual, out.equilibrium_residual_n_m);
    if (t > 1.0) {
      worst_error = std::max(worst_error,
                             (chain_.Forward(out.q_d).translation() - target.translation()).norm());
    }
  }
  EXPECT_LT(worst_residual, 1e-6);  // the bar of the SEIKO issue [N·m]
  EXPECT_LT(worst_error, 0.005);
}

TEST_F(SeikoIkTest, ContactBuildsTheTargetForceAndHoldsThePoint) {
  SeikoIk seiko(chain_, params_);
  seiko.Reset(kToolDownOverBox);
  const Eigen::Isometry3d X0 = chain_.Forward(kToolDownOverBox);
  SeikoContact contact;
  contact.enabled = true;
  contact.R_BC = Eigen::Matrix3d::Identity();  // normal +Z: the box top pushes the gripper up
  contact.p_BC_target = X0.translation();
  contact.target_normal_force_n = 5.0;
  SeikoOutput out;
  double worst_residual = 0.0, worst_drift = 0.0;
  for (int k = 0; k < 1000; ++k) {
    ASSERT_TRUE(seiko.Step(X0, contact, &out).ok()) << k;
    worst_residual = std::max(worst_residual, out.equilibrium_residual_n_m);
    worst_drift =
        std::max(worst_drift, (chain_.Forward(out.q_d).translation() - X0.translation()).norm());
    // the force never rises faster than its rate limit, and stays in the friction pyramid
    ASSERT_LE(out.lambda_C.z(), params_.force_rate_n_per_s * params_.dt_s * (k + 1) + 1e-9);
    ASSERT_LE(std::abs(out.lambda_C.x()), params_.friction_coefficient * out.lambda_C.z() + 1e-9);
  }
  EXPECT_NEAR(out.lambda_C.z(), 5.0, 1e-3);  // 20 N/s: there after 0.25 s
  EXPECT_LT(worst_drift, 1e-4);
  EXPECT_LT(worst_residual, 1e-6);
  // τ_d realises the push: g − J_pᵀ·F with F the box's force on the robot
  const JointVector expected =
      GravityTorques(chain_, out.q_d) -
      ContactTorques(chain_, out.q_d, Eigen::Vector3d::Zero(), out.lambda_C);
  EXPECT_LT((out.tau_d - expected).cwiseAbs().maxCoeff(), 1e-6);
}

TEST_F(SeikoIkTest, TorqueLimitsHoldWhenTheTargetForceIsTooMuch) {
  params_.max_normal_force_n = 200.0;
  params_.force_rate_n_per_s = 2000.0;
  SeikoIk seiko(chain_, params_);
  seiko.Reset(kToolDownOverBox);
  const Eigen::Isometry3d X0 = chain_.Forward(kToolDownOverBox);
  SeikoContact contact;
  contact.enabled = true;
  contact.p_BC_target = X0.translation();
  contact.target_normal_force_n = 150.0;  // far beyond what the wrist can hold
  SeikoOutput out;
  const JointVector tau_max = params_.torque_limit_fraction * chain_.effort_limits();
  for (int k = 0; k < 500; ++k) {
    ASSERT_TRUE(seiko.Step(X0, contact, &out).ok()) << k;
    ASSERT_TRUE((out.tau_d.cwiseAbs().array() <= tau_max.array() + 1e-6).all())
        << out.tau_d.transpose();
  }
  EXPECT_LT(out.lambda_C.z(), 150.0);  // limited by the torques, not the target
  EXPECT_GT(out.lambda_C.z(), 1.0);
}

TEST_F(SeikoIkTest, LeavingContactReleasesTheForce) {
  SeikoIk seiko(chain_, params_);
  seiko.Reset(kToolDownOverBox);
  const Eigen::Isometry3d X0 = chain_.Forward(kToolDownOverBox);
  SeikoContact contact;
  contact.enabled = true;
  contact.p_BC_target = X0.translation();
  contact.target_normal_force_n = 3.0;
  SeikoOutput out;
  for (int k = 0; k < 400; ++k) seiko.Step(X0, contact, &out);
  ASSERT_GT(out.lambda_C.z(), 2.9);
  contact.enabled = false;
  for (int k = 0; k < 400; ++k) {
    const double before = out.lambda_C.z();
    ASSERT_TRUE(seiko.Step(X0, contact, &out).ok()) << k;
    ASSERT_GE(out.lambda_C.z(), before - params_.force_rate_n_per_s * params_.dt_s - 1e-9);
  }
  EXPECT_LT(out.lambda_C.norm(), 1e-9);  // released at 20 N/s, then exactly zero
}

TEST_F(SeikoIkTest, NonFiniteInputHoldsAndStepDoesNotAllocate) {
  SeikoIk seiko(chain_, params_);
  seiko.Reset(kToolDownOverBox);
  Eigen::Isometry3d target = chain_.Forward(kToolDownOverBox);
  SeikoOutput out;
  target.translation().x() = NAN;
  EXPECT_EQ(seiko.Step(target, SeikoContact{}, &out).code, StatusCode::kNonFiniteInput);
  EXPECT_EQ(seiko.q_d(), kToolDownOverBox);
  target = chain_.Forward(kToolDownOverBox);
  target.translation().z() += 0.05;
  testing::AllocationCounter counter;
  for (int k = 0; k < 200; ++k) seiko.Step(target, SeikoContact{}, &out);
  EXPECT_EQ(counter.count(), 0u);
  SeikoParams bad;
  bad.step_weight = 0;
  EXPECT_FALSE(bad.Validate().empty());
  EXPECT_THROW(SeikoIk(chain_, bad), std::invalid_argument);
}

}  // namespace
}  // namespace teleop
