#include "core/dynamics/static_derivatives.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/allocation_counter.h"
#include "tests/support/vx300s_reference.h"

namespace teleop {
namespace {

constexpr double kStep = 1e-6;  // central-difference step [rad]

// The published ViperX geometry with lumped masses off every axis, and a tip frame that is
// rotated against the last joint, so that "p_EP is in E" is tested rather than assumed.
SerialChain MassiveChain() {
  const SerialChain reference = testing::Vx300sReferenceChain();
  std::array<RevoluteJoint, kNumArmJoints> joints = reference.joints();
  for (int i = 0; i < kNumArmJoints; ++i) {
    joints[i].mass_kg = 0.3 + 0.1 * i;
    joints[i].p_JC = Eigen::Vector3d(0.05 * i, 0.01 * (i % 2) - 0.004, -0.02 + 0.003 * i);
  }
  Eigen::Isometry3d X_LE = reference.X_LE();
  X_LE.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix();
  return SerialChain(joints, X_LE, "base_link", "ee_gripper_link");
}

// Same two-link planar chain as gravity_test.cc: joints 1 and 2 about +Y carry the masses.
SerialChain PlanarTwoLink(double m1, double l1, double m2, double c2) {
  std::array<RevoluteJoint, kNumArmJoints> joints;
  for (int i = 0; i < kNumArmJoints; ++i) {
    joints[i].name = "j" + std::to_string(i);
    joints[i].lower_rad = -4;
    joints[i].upper_rad = 4;
    joints[i].axis_J = Eigen::Vector3d::UnitY();
  }
  joints[0].axis_J = Eigen::Vector3d::UnitZ();
  joints[1].mass_kg = m1;
  joints[1].p_JC = Eigen::Vector3d(l1, 0, 0);
  joints[2].X_PJ.translation() = Eigen::Vector3d(l1, 0, 0);
  joints[2].mass_kg = m2;
  joints[2].p_JC = Eigen::Vector3d(c2, 0, 0);
  return SerialChain(joints, Eigen::Isometry3d::Identity(), "b", "e");
}

Eigen::Vector3d RandomVector(std::mt19937_64* rng, double half_range) {
  std::uniform_real_distribution<double> u(-half_range, half_range);
  return Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
}

// Central differences of a JointVector-valued map, column k = ∂f/∂q_k.
template <typename F>
Matrix6d CentralDifference(const F& f, const JointVector& q) {
  Matrix6d D;
  for (int k = 0; k < kNumArmJoints; ++k) {
    JointVector qp = q, qm = q;
    qp[k] += kStep;
    qm[k] -= kStep;
    D.col(k) = (f(qp) - f(qm)) / (2 * kStep);
  }
  return D;
}

TEST(StaticDerivativesTest, PlanarTwoLinkGravityJacobianClosedForm) {
  // g1 = −(m1 + m2)·g0·l1·cos q1 − m2·g0·c2·cos(q1 + q2), g2 = −m2·g0·c2·cos(q1 + q2)
  // (gravity_test.cc), differentiated by hand
  const double m1 = 1.5, l1 = 0.3, m2 = 0.7, c2 = 0.2, g0 = 9.81;
  const SerialChain chain = PlanarTwoLink(m1, l1, m2, c2);
  JointVector q = JointVector::Zero();
  q << 0.3, 0.4, -0.9, 0.2, -0.1, 0.5;
  const Matrix6d G = GravityJacobian(chain, q);
  const double s12 = m2 * g0 * c2 * std::sin(q[1] + q[2]);
  Matrix6d expected = Matrix6d::Zero();
  expected(1, 1) = (m1 + m2) * g0 * l1 * std::sin(q[1]) + s12;
  expected(1, 2) = s12;
  expected(2, 1) = s12;
  expected(2, 2) = s12;
  EXPECT_LT((G - expected).cwiseAbs().maxCoeff(), 1e-14) << G;
}

TEST(StaticDerivativesTest, GravityJacobianMatchesCentralDifferences) {
  const SerialChain chain = MassiveChain();
  const Eigen::Vector3d gravity_B(0.3, -0.2, -9.81);  // tilted, so every row is exercised
  const auto g = [&](const JointVector& q) { return GravityTorques(chain, q, gravity_B); };
  testing::RandomConfigurations configurations(chain, 31);
  for (int n = 0; n < 100; ++n) {
    const JointVector q = configurations.Next();
    const Matrix6d G = GravityJacobian(chain, q, gravity_B);
    const Matrix6d numeric = CentralDifference(g, q);
    ASSERT_LT((G - numeric).cwiseAbs().maxCoeff(), 1e-7) << "configuration " << n;
    // the Hessian of the potential: symmetric by itself, not only by our construction
    ASSERT_LT((numeric - numeric.transpose()).cwiseAbs().maxCoeff(), 2e-7);
    ASSERT_EQ(G, G.transpose());
  }
}

TEST(StaticDerivativesTest, PointJacobianIsTheDerivativeOfTheBodyFixedPoint) {
  const SerialChain chain = MassiveChain();
  std::mt19937_64 rng(5);
  testing::RandomConfigurations configurations(chain, 32);
  for (int n = 0; n < 100; ++n) {
    const JointVector q = configurations.Next();
    const Eigen::Vector3d p_EP = RandomVector(&rng, 0.1);
    const PointJacobian3d J = PointJacobian(chain, q, p_EP);
    for (int k = 0; k < kNumArmJoints; ++k) {
      JointVector qp = q, qm = q;
      qp[k] += kStep;
      qm[k] -= kStep;
      const Eigen::Vector3d numeric =
          (chain.Forward(qp) * p_EP - chain.Forward(qm) * p_EP) / (2 * kStep);
      ASSERT_LT((J.col(k) - numeric).cwiseAbs().maxCoeff(), 1e-8) << "configuration " << n;
    }
  }
}

TEST(StaticDerivativesTest, PointJacobianAtTheTipIsTheTranslationalJacobian) {
  const SerialChain chain = MassiveChain();
  const JointVector q = (JointVector() << 0.1, -0.5, 0.7, 0.3, 1.1, -0.4).finished();
  const PointJacobian3d J_p = PointJacobian(chain, q, Eigen::Vector3d::Zero());
  const Jacobian6d J = chain.Jacobian(q);
  EXPECT_LT((J_p - J.topRows<3>()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(StaticDerivativesTest, ContactTorquesDoVirtualWork) {
  // J_pᵀF is the gradient of F·p_BP(q) for a world-fixed F
  const SerialChain chain = MassiveChain();
  std::mt19937_64 rng(6);
  testing::RandomConfigurations configurations(chain, 33);
  for (int n = 0; n < 100; ++n) {
    const JointVector q = configurations.Next();
    const Eigen::Vector3d p_EP = RandomVector(&rng, 0.1);
    const Eigen::Vector3d F_B = RandomVector(&rng, 20.0);
    const JointVector tau = ContactTorques(chain, q, p_EP, F_B);
    for (int k = 0; k < kNumArmJoints; ++k) {
      JointVector qp = q, qm = q;
      qp[k] += kStep;
      qm[k] -= kStep;
      const double numeric =
          F_B.dot(chain.Forward(qp) * p_EP - chain.Forward(qm) * p_EP) / (2 * kStep);
      ASSERT_NEAR(tau[k], numeric, 1e-7) << "configuration " << n;
    }
  }
}

TEST(StaticDerivativesTest, ContactForceJacobianMatchesCentralDifferences) {
  const SerialChain chain = MassiveChain();
  std::mt19937_64 rng(7);
  testing::RandomConfigurations configurations(chain, 34);
  for (int n = 0; n < 100; ++n) {
    const JointVector q = configurations.Next();
    const Eigen::Vector3d p_EP = RandomVector(&rng, 0.1);
    const Eigen::Vector3d F_B = RandomVector(&rng, 20.0);
    const auto tau = [&](const JointVector& qq) { return ContactTorques(chain, qq, p_EP, F_B); };
    const Matrix6d K = ContactForceJacobian(chain, q, p_EP, F_B);
    const Matrix6d numeric = CentralDifference(tau, q);
    ASSERT_LT((K - numeric).cwiseAbs().maxCoeff(), 1e-7) << "configuration " << n;
    // K_F is the Hessian of F·p(q) (static_derivatives.h)
    ASSERT_LT((numeric - numeric.transpose()).cwiseAbs().maxCoeff(), 2e-7);
    ASSERT_EQ(K, K.transpose());
  }
}

TEST(StaticDerivativesTest, EquilibriumLinearisationMatchesCentralDifferences) {
  // A_q = G − K_F (seiko_ik.h) against differences of τ0(q) = g(q) − J_pᵀR_cλ at a fixed λ
  const SerialChain chain = MassiveChain();
  const Eigen::Matrix3d R_c =
      Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1, 0.3).normalized()).toRotationMatrix();
  const Eigen::Vector3d lambda_C(0.5, -0.8, 6.0);
  const Eigen::Vector3d F_B = R_c * lambda_C;
  const Eigen::Vector3d p_EP(0.01, -0.02, 0.005);
  const auto tau0 = [&](const JointVector& q) {
    return JointVector(GravityTorques(chain, q) - ContactTorques(chain, q, p_EP, F_B));
  };
  testing::RandomConfigurations configurations(chain, 35);
  for (int n = 0; n < 100; ++n) {
    const JointVector q = configurations.Next();
    const Matrix6d A_q = GravityJacobian(chain, q) - ContactForceJacobian(chain, q, p_EP, F_B);
    ASSERT_LT((A_q - CentralDifference(tau0, q)).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(StaticDerivativesTest, FrameOverloadsAgreeWithJointOverloads) {
  const SerialChain chain = MassiveChain();
  const JointVector q = (JointVector() << -0.6, 0.2, -0.3, 1.4, 0.5, 2.0).finished();
  const Eigen::Vector3d p_EP(0.02, 0.01, -0.03), F_B(1.0, -2.0, 3.0);
  ChainFrames frames;
  chain.ComputeFrames(q, &frames);
  EXPECT_EQ(PointJacobian(chain, frames, p_EP), PointJacobian(chain, q, p_EP));
  EXPECT_EQ(ContactTorques(chain, frames, p_EP, F_B), ContactTorques(chain, q, p_EP, F_B));
  EXPECT_EQ(ContactForceJacobian(chain, frames, p_EP, F_B),
            ContactForceJacobian(chain, q, p_EP, F_B));
  EXPECT_EQ(GravityJacobian(chain, frames), GravityJacobian(chain, q));
}

TEST(StaticDerivativesTest, DoesNotAllocate) {
  const SerialChain chain = MassiveChain();
  const Eigen::Vector3d p_EP(0.0, 0.0, 0.01), F_B(0.0, 0.0, 5.0);
  testing::AllocationCounter counter;
  JointVector q = JointVector::Constant(0.2);
  double sink = 0.0;
  for (int k = 0; k < 50; ++k) {
    ChainFrames frames;
    chain.ComputeFrames(q, &frames);
    sink += GravityJacobian(chain, q).sum() + GravityJacobian(chain, frames).sum();
    sink += ContactForceJacobian(chain, q, p_EP, F_B).sum() +
            ContactForceJacobian(chain, frames, p_EP, F_B).sum();
    sink += PointJacobian(chain, q, p_EP).sum() + PointJacobian(chain, frames, p_EP).sum();
    q += ContactTorques(chain, q, p_EP, F_B) * 1e-6 +
         ContactTorques(chain, frames, p_EP, F_B) * 1e-6;
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_TRUE(std::isfinite(sink));
}

}  // namespace
}  // namespace teleop
