#include "core/ik/damped_least_squares.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "tests/support/allocation_counter.h"
#include "tests/support/vx300s_reference.h"

namespace teleop {
namespace {

using testing::RandomConfigurations;
using testing::Vx300sReferenceChain;

template <int R>
using TaskMatrix = Eigen::Matrix<double, R, kNumArmJoints>;
template <int R>
using TaskVector = Eigen::Matrix<double, R, 1>;

// The independent reference: the SVD formula of damped_least_squares.h, q̇ = Σ fᵢ·vᵢ·uᵢᵀ·b, with
// Eigen's Jacobi SVD (dynamic size, so it shares no code path with ours).
template <int R>
JointVector SvdFormula(const TaskMatrix<R>& A, const TaskVector<R>& b, const DampingSchedule& s,
                       int* num_damped = nullptr, double* lambda = nullptr) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(A),
                                              Eigen::ComputeFullU | Eigen::ComputeFullV);
  const auto& sigma = svd.singularValues();
  const double eps = s.sigma_threshold;
  const double sigma_min = sigma(R - 1);
  const double lambda_squared =
      sigma_min < eps ? (1 - (sigma_min / eps) * (sigma_min / eps)) * s.max_damping * s.max_damping
                      : 0.0;
  JointVector qdot = JointVector::Zero();
  int damped = 0;
  for (int i = 0; i < R; ++i) {
    const bool damp =
        lambda_squared > 0 && (s.scope == DampingScope::kAllSingularValues || sigma(i) < eps);
    const double f = damp ? sigma(i) / (sigma(i) * sigma(i) + lambda_squared) : 1 / sigma(i);
    qdot += f * svd.matrixV().col(i) * svd.matrixU().col(i).dot(b);
    damped += damp;
  }
  if (num_damped) *num_damped = damped;
  if (lambda) *lambda = std::sqrt(lambda_squared);
  return qdot;
}

Eigen::VectorXd SingularValues(const Eigen::MatrixXd& A) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues();
}

JointVector Joints(double q0, double q1, double q2, double q3, double q4, double q5) {
  JointVector q;
  q << q0, q1, q2, q3, q4, q5;
  return q;
}

// ViperX configurations, their singular values checked in the tests that use them
const double kElbowStretched = -std::atan2(0.3, 0.05955);  // forearm in line with the upper arm
JointVector Regular() { return Joints(0.2, -0.3, 0.4, 0.3, -0.8, 0.2); }  // σ_min 0.125
JointVector NearWrist() { return Joints(0, -0.96, 1.16, 0, -0.3, 0); }    // σ_min 0.0165
JointVector Stretched() { return Joints(0.3, -0.2, kElbowStretched, 0.4, 0.5, -0.3); }  // two ≈ 0

Vector6d Twist() {
  Vector6d nu;
  nu << 0.1, -0.05, 0.08, 0.3, -0.2, 0.25;
  return nu;
}

DampingSchedule Schedule(DampingScope scope) {
  DampingSchedule s;
  s.max_damping = 0.02;
  s.sigma_threshold = 0.05;
  s.scope = scope;
  return s;
}

TEST(DampedLeastSquaresTest, AboveTheThresholdItIsTheInverse) {
  const Jacobian6d J = Vx300sReferenceChain().Jacobian(Regular());
  ASSERT_GT(SingularValues(J)(5), 0.05);
  for (const DampingScope scope :
       {DampingScope::kAllSingularValues, DampingScope::kBelowThreshold}) {
    JointVector qdot;
    DampedLeastSquaresInfo info;
    ASSERT_TRUE(DampedLeastSquares<6>(J, Twist(), Schedule(scope), &qdot, &info));
    const JointVector exact = J.fullPivLu().solve(Twist());
    EXPECT_LT((qdot - exact).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_EQ(info.damping, 0.0);
    EXPECT_EQ(info.num_damped, 0);
  }
}

TEST(DampedLeastSquaresTest, DampingAllIsTheClosedForm) {
  // near the wrist singularity: q̇ = Jᵀ(JJᵀ + λ²I)⁻¹ν with λ² = (1 − (σ_min/ε)²)·λ_max²
  const Jacobian6d J = Vx300sReferenceChain().Jacobian(NearWrist());
  const double sigma_min = SingularValues(J)(5);
  ASSERT_LT(sigma_min, 0.05);
  const double lambda_squared = (1 - std::pow(sigma_min / 0.05, 2)) * 0.02 * 0.02;
  const JointVector closed_form =
      J.transpose() *
      (J * J.transpose() + lambda_squared * Matrix6d::Identity()).ldlt().solve(Twist());
  JointVector qdot;
  DampedLeastSquaresInfo info;
  ASSERT_TRUE(
      DampedLeastSquares<6>(J, Twist(), Schedule(DampingScope::kAllSingularValues), &qdot, &info));
  EXPECT_LT((qdot - closed_form).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_NEAR(info.sigma_min, sigma_min, 1e-12);
  EXPECT_NEAR(info.damping, std::sqrt(lambda_squared), 1e-12);
  EXPECT_EQ(info.num_damped, 6);
}

TEST(DampedLeastSquaresTest, DampingBelowThresholdLeavesTheOthersExact) {
  // KDL's rule: one σ below ε near the wrist singularity, two with the arm stretched
  const SerialChain chain = Vx300sReferenceChain();
  const DampingSchedule schedule = Schedule(DampingScope::kBelowThreshold);
  for (const auto& [q, expected_damped] : {std::pair{NearWrist(), 1}, std::pair{Stretched(), 2}}) {
    const Jacobian6d J = chain.Jacobian(q);
    int num_damped = 0;
    double lambda = 0;
    const JointVector reference = SvdFormula<6>(J, Twist(), schedule, &num_damped, &lambda);
    ASSERT_EQ(num_damped, expected_damped);
    JointVector qdot;
    DampedLeastSquaresInfo info;
    ASSERT_TRUE(DampedLeastSquares<6>(J, Twist(), schedule, &qdot, &info));
    EXPECT_LT((qdot - reference).cwiseAbs().maxCoeff(), 1e-10) << "damped " << expected_damped;
    EXPECT_EQ(info.num_damped, expected_damped);
    EXPECT_NEAR(info.damping, lambda, 1e-12);
    // and it is not the damp-everything answer
    const JointVector all = SvdFormula<6>(J, Twist(), Schedule(DampingScope::kAllSingularValues));
    EXPECT_GT((qdot - all).cwiseAbs().maxCoeff(), 1e-4);
  }
}

TEST(DampedLeastSquaresTest, ExactSingularityStaysBounded) {
  // at Home the wrist axes align (σ_min = 0): every fᵢ ≤ 1/(2λ_max), so ‖q̇‖ ≤ ‖ν‖/(2λ_max)
  const Jacobian6d J = Vx300sReferenceChain().Jacobian(JointVector::Zero());
  JointVector qdot;
  DampedLeastSquaresInfo info;
  ASSERT_TRUE(
      DampedLeastSquares<6>(J, Twist(), Schedule(DampingScope::kAllSingularValues), &qdot, &info));
  EXPECT_LT(info.sigma_min, 1e-7);
  EXPECT_NEAR(info.damping, 0.02, 1e-12);
  EXPECT_LE(qdot.norm(), Twist().norm() / (2 * 0.02));
  EXPECT_LT((qdot - SvdFormula<6>(J, Twist(), Schedule(DampingScope::kAllSingularValues)))
                .cwiseAbs()
                .maxCoeff(),
            1e-10);
}

TEST(DampedLeastSquaresTest, SigmaMinAndManipulabilityMatchTheSvd) {
  const SerialChain chain = Vx300sReferenceChain();
  RandomConfigurations configurations(chain, 17);
  for (int k = 0; k < 100; ++k) {
    const Jacobian6d J = chain.Jacobian(configurations.Next());
    JointVector qdot;
    DampedLeastSquaresInfo info;
    ASSERT_TRUE(DampedLeastSquares<6>(J, Twist(), Schedule(DampingScope::kAllSingularValues), &qdot,
                                      &info));
    ASSERT_NEAR(info.sigma_min, SingularValues(J)(5), 1e-8);
    ASSERT_NEAR(info.manipulability, std::abs(J.determinant()), 1e-12);
  }
}

// 1,000 seeded configurations, each with a random twist, both scopes, full pose and position:
// the Gram-matrix route agrees with the SVD formula. Every 100th configuration is an exact
// singularity (Home, or the stretched arm).
TEST(DampedLeastSquaresTest, AgreesWithTheSvdFormulaOnRandomConfigurations) {
  const SerialChain chain = Vx300sReferenceChain();
  RandomConfigurations configurations(chain, 99);
  std::mt19937_64 rng(100);
  std::uniform_real_distribution<double> component(-1.0, 1.0);
  int damped = 0;
  for (int k = 0; k < 1000; ++k) {
    JointVector q = configurations.Next();
    if (k % 100 == 0) q = JointVector::Zero();
    if (k % 100 == 1) q = Stretched();
    const Jacobian6d J = chain.Jacobian(q);
    Vector6d nu;
    for (int i = 0; i < 6; ++i) nu(i) = component(rng);
    for (const DampingScope scope :
         {DampingScope::kAllSingularValues, DampingScope::kBelowThreshold}) {
      const DampingSchedule schedule = Schedule(scope);
      JointVector qdot;
      DampedLeastSquaresInfo info;
      ASSERT_TRUE(DampedLeastSquares<6>(J, nu, schedule, &qdot, &info));
      ASSERT_LT((qdot - SvdFormula<6>(J, nu, schedule)).cwiseAbs().maxCoeff(), 1e-9) << "k = " << k;
      damped += info.num_damped > 0;
      const TaskMatrix<3> A = J.topRows<3>();
      const Eigen::Vector3d v = nu.head<3>();
      ASSERT_TRUE(DampedLeastSquares<3>(A, v, schedule, &qdot, &info));
      ASSERT_LT((qdot - SvdFormula<3>(A, v, schedule)).cwiseAbs().maxCoeff(), 1e-9)
          << "position, k = " << k;
    }
  }
  // the draw exercises both sides of the threshold
  EXPECT_GT(damped, 200);
  EXPECT_LT(damped, 1800);
}

TEST(DampedLeastSquaresTest, AllocatesNothing) {
  const SerialChain chain = Vx300sReferenceChain();
  const Jacobian6d J_regular = chain.Jacobian(Regular());
  const Jacobian6d J_wrist = chain.Jacobian(NearWrist());
  const Jacobian6d J_stretched = chain.Jacobian(Stretched());
  JointVector qdot;
  DampedLeastSquaresInfo info;
  testing::AllocationCounter counter;
  for (const DampingScope scope :
       {DampingScope::kAllSingularValues, DampingScope::kBelowThreshold}) {
    for (const Jacobian6d* J : {&J_regular, &J_wrist, &J_stretched}) {
      DampedLeastSquares<6>(*J, Twist(), Schedule(scope), &qdot, &info);
      const TaskMatrix<3> A = J->topRows<3>();
      DampedLeastSquares<3>(A, Twist().head<3>().eval(), Schedule(scope), &qdot, &info);
    }
  }
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace teleop
