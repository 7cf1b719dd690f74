#include "core/ik/resolved_rate_ik.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/ik/rotation_log.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/vx300s_reference.h"

namespace teleop {
namespace {

using testing::RandomConfigurations;
using testing::Vx300sReferenceChain;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

JointVector Joints(double q0, double q1, double q2, double q3, double q4, double q5) {
  JointVector q;
  q << q0, q1, q2, q3, q4, q5;
  return q;
}

// ViperX configurations; the tests check the singular values they rely on
const double kElbowStretched = -std::atan2(0.3, 0.05955);  // forearm in line with the upper arm
JointVector Regular() { return Joints(0.2, -0.3, 0.4, 0.3, -0.8, 0.2); }     // σ_min 0.125
JointVector Elsewhere() { return Joints(-0.3, 0.1, 0.3, 0.5, -1.0, -0.2); }  // σ_min 0.172
JointVector NearStretched() { return Joints(0.3, -0.2, kElbowStretched + 1e-3, 0.4, 0.5, -0.3); }
JointVector NearStretchedWristStraight() {
  return Joints(0.3, -0.2, kElbowStretched + 1e-3, 0.4, 1e-3, -0.3);
}

Vector6d Twist(double scale = 1.0) {
  Vector6d nu;
  nu << 0.1, -0.05, 0.08, 0.3, -0.2, 0.25;
  return scale * nu;
}

double SigmaMin(const Eigen::MatrixXd& A) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(A).singularValues().minCoeff();
}

// λ² of the schedule (damped_least_squares.h) for the defaults λ_max = 0.02, ε = 0.05
double LambdaSquared(double sigma_min) {
  return sigma_min < 0.05 ? (1 - std::pow(sigma_min / 0.05, 2)) * 0.02 * 0.02 : 0.0;
}

// gains off, caps out of the way: the step is J#·ν*·dt
ResolvedRateIkParams FeedForwardOnly() {
  ResolvedRateIkParams params;
  params.k_t_per_s = 0.0;
  params.k_r_per_s = 0.0;
  params.max_linear_m_per_s = 100.0;
  params.max_angular_rad_per_s = 1000.0;
  return params;
}

IkProblem Problem(const JointVector& q, const Eigen::Isometry3d& X_BE_target,
                  const Vector6d& nu = Vector6d::Zero(), double dt_s = 0.01) {
  IkProblem problem;
  problem.dt_s = dt_s;
  problem.q = q;
  problem.X_BE_target = X_BE_target;
  problem.V_BE_feedforward = nu;
  return problem;
}

TEST(ResolvedRateIkTest, AwayFromSingularityTheStepIsTheInverseJacobian) {
  const SerialChain chain = Vx300sReferenceChain();
  const JointVector q = Regular();
  const Jacobian6d J = chain.Jacobian(q);
  ASSERT_GT(SigmaMin(J), 0.05);  // λ = 0
  const JointVector qdot_exact = J.fullPivLu().solve(Twist(0.2));
  ASSERT_LT(qdot_exact.cwiseAbs().maxCoeff(), M_PI);  // no velocity limit in the way

  ResolvedRateIk ik(chain, FeedForwardOnly());
  JointVector q_goal;
  const IkProblem problem = Problem(q, chain.Forward(q), Twist(0.2), 0.01);
  EXPECT_EQ(ik.Solve(problem, &q_goal).code, StatusCode::kOk);
  EXPECT_LT(((q_goal - q) / 0.01 - qdot_exact).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(ik.diagnostics().damping, 0.0);
  EXPECT_EQ(ik.diagnostics().step_scale, 1.0);

  JointVector qdot;
  EXPECT_EQ(ik.JointVelocity(q, Twist(0.2), &qdot).code, StatusCode::kOk);
  EXPECT_LT((qdot - qdot_exact).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(ResolvedRateIkTest, IteratingConvergesOntoAReachablePose) {
  const SerialChain chain = Vx300sReferenceChain();
  const Eigen::Isometry3d X_target = chain.Forward(Elsewhere());
  ResolvedRateIkParams params;
  params.k_t_per_s = 10.0;
  params.k_r_per_s = 10.0;
  ResolvedRateIk ik(chain, params);
  JointVector q = Regular();
  int iterations = 0;
  for (; iterations < 200; ++iterations) {
    const Eigen::Isometry3d X = chain.Forward(q);
    if ((X.translation() - X_target.translation()).norm() < 1e-6 &&
        RotationLog(X_target.linear() * X.linear().transpose()).norm() < 1e-6) {
      break;
    }
    JointVector q_goal;
    const Status status = ik.Solve(Problem(q, X_target, Vector6d::Zero(), 0.02), &q_goal);
    ASSERT_TRUE(status.ok() || status.code == StatusCode::kLimited) << ToString(status.code);
    q = q_goal;
  }
  // the start is 0.29 m and 0.88 rad away: capped at 3 rad/s for ten steps, then the error
  // shrinks by 1 − k·dt = 0.8 a step (67 steps in all)
  EXPECT_LT(iterations, 100);
  EXPECT_LT((q - Elsewhere()).cwiseAbs().maxCoeff(), 1e-5);  // the same branch
}

TEST(ResolvedRateIkTest, FeedForwardAloneMovesTheTipByNuDt) {
  // K = 0: the tip moves by ν*·Δt up to second-order terms, which quarter when Δt halves
  const SerialChain chain = Vx300sReferenceChain();
  ResolvedRateIk ik(chain, FeedForwardOnly());
  const JointVector q = Regular();
  const Eigen::Isometry3d X0 = chain.Forward(q);
  const Vector6d nu = Twist(0.2);
  auto error = [&](double dt) {
    JointVector q_goal;
    EXPECT_EQ(ik.Solve(Problem(q, X0, nu, dt), &q_goal).code, StatusCode::kOk);
    const Eigen::Isometry3d X1 = chain.Forward(q_goal);
    Vector6d moved;
    moved << X1.translation() - X0.translation(),
        RotationLog(X1.linear() * X0.linear().transpose());
    return (moved - nu * dt).norm();
  };
  const double error_1ms = error(1e-3);
  const double error_half_ms = error(5e-4);
  EXPECT_LT(error_1ms, 1e-3 * nu.norm() * 1e-3);
  EXPECT_GT(error_1ms, 0.0);
  EXPECT_NEAR(error_1ms / error_half_ms, 4.0, 0.2);
}

TEST(ResolvedRateIkTest, NearTheElbowSingularityItIsTheDampedClosedForm) {
  // the arm stretched: q̇ = Jᵀ(JJᵀ + λ²I)⁻¹ν with λ² = (1 − (σ_min/ε)²)·λ_max²
  const SerialChain chain = Vx300sReferenceChain();
  const JointVector q = NearStretched();
  const Jacobian6d J = chain.Jacobian(q);
  const double sigma_min = SigmaMin(J);
  ASSERT_LT(sigma_min, 1e-3);
  const double lambda_squared = LambdaSquared(sigma_min);
  auto closed_form = [&](const Vector6d& nu) -> JointVector {
    return J.transpose() *
           (J * J.transpose() + lambda_squared * Matrix6d::Identity()).ldlt().solve(nu);
  };

  ResolvedRateIk ik(chain, FeedForwardOnly());
  JointVector qdot;
  EXPECT_EQ(ik.JointVelocity(q, Twist(), &qdot).code, StatusCode::kNearSingular);
  EXPECT_LT((qdot - closed_form(Twist())).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(ik.diagnostics().damping, std::sqrt(lambda_squared), 1e-12);
  EXPECT_NEAR(ik.diagnostics().sigma_min, sigma_min, 1e-8);
  EXPECT_EQ(ik.diagnostics().num_damped, 6);

  // the same through Solve, with a twist small enough to stay within the velocity limits
  JointVector q_goal;
  const double dt = 0.01;
  EXPECT_EQ(ik.Solve(Problem(q, chain.Forward(q), Twist(0.05), dt), &q_goal).code,
            StatusCode::kNearSingular);
  EXPECT_LT(((q_goal - q) / dt - closed_form(Twist(0.05))).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(ResolvedRateIkTest, PositionOnlyUsesTheLinearRows) {
  // stretched with the wrist straight: the tip cannot move along the arm; J_v is 3×6
  const SerialChain chain = Vx300sReferenceChain();
  const JointVector q = NearStretchedWristStraight();
  const Eigen::Matrix<double, 3, 6> Jv = chain.Jacobian(q).topRows<3>();
  const double sigma_min = SigmaMin(Jv);
  ASSERT_LT(sigma_min, 1e-3);
  const Eigen::Vector3d v(0.02, -0.01, 0.015);
  const JointVector closed_form =
      Jv.transpose() *
      (Jv * Jv.transpose() + LambdaSquared(sigma_min) * Eigen::Matrix3d::Identity())
          .ldlt()
          .solve(v);

  ResolvedRateIk ik(chain, FeedForwardOnly());
  // the target rotation and ω are ignored: garbage there changes nothing
  Eigen::Isometry3d X_target = chain.Forward(q);
  X_target.linear() = Eigen::Matrix3d::Constant(kNaN);
  Vector6d nu;
  nu << v, kNaN, 5.0, -7.0;
  IkProblem problem = Problem(q, X_target, nu, 0.01);
  problem.position_only = true;
  JointVector q_goal;
  EXPECT_EQ(ik.Solve(problem, &q_goal).code, StatusCode::kNearSingular);
  EXPECT_LT(((q_goal - q) / 0.01 - closed_form).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(ik.diagnostics().sigma_min, sigma_min, 1e-8);
  EXPECT_EQ(ik.diagnostics().orientation_error_rad, 0.0);
}

TEST(ResolvedRateIkTest, TaskWeightsMatterOnlyWhereTheTaskIsNotExact) {
  const SerialChain chain = Vx300sReferenceChain();
  ResolvedRateIkParams weighted = FeedForwardOnly();
  weighted.position_weight = 4.0;
  weighted.orientation_weight = 0.25;
  ResolvedRateIk plain_ik(chain, FeedForwardOnly());
  ResolvedRateIk weighted_ik(chain, weighted);
  JointVector qdot_plain, qdot_weighted;

  // a full-rank 6×6 task is solved exactly, whatever the weights
  plain_ik.JointVelocity(Regular(), Twist(), &qdot_plain);
  weighted_ik.JointVelocity(Regular(), Twist(), &qdot_weighted);
  EXPECT_LT((qdot_plain - qdot_weighted).cwiseAbs().maxCoeff(), 1e-12);

  // damped, it minimises (Jq̇ − ν)ᵀW(Jq̇ − ν) + λ²‖q̇‖²: q̇ = (BᵀB + λ²I)⁻¹·Bᵀ·W^½·ν, B = W^½·J
  const JointVector q = NearStretched();
  Matrix6d root_w = Matrix6d::Zero();
  root_w.diagonal() << 2, 2, 2, 0.5, 0.5, 0.5;
  const Matrix6d B = root_w * chain.Jacobian(q);
  const double lambda_squared = LambdaSquared(SigmaMin(B));
  ASSERT_GT(lambda_squared, 0.0);
  const JointVector closed_form = (B.transpose() * B + lambda_squared * Matrix6d::Identity())
                                      .ldlt()
                                      .solve(B.transpose() * root_w * Twist());
  weighted_ik.JointVelocity(q, Twist(), &qdot_weighted);
  plain_ik.JointVelocity(q, Twist(), &qdot_plain);
  EXPECT_LT((qdot_weighted - closed_form).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT((qdot_weighted - qdot_plain).cwiseAbs().maxCoeff(), 1e-2);
  EXPECT_NEAR(weighted_ik.diagnostics().sigma_min, SigmaMin(B), 1e-8);
}

TEST(ResolvedRateIkTest, DiagnosticsReportTheUnweightedManipulability) {
  const SerialChain chain = Vx300sReferenceChain();
  ResolvedRateIkParams params;
  params.position_weight = 4.0;
  params.orientation_weight = 0.5;
  ResolvedRateIk ik(chain, params);
  const JointVector q = Regular();
  const Jacobian6d J = chain.Jacobian(q);
  JointVector q_goal;
  ik.Solve(Problem(q, chain.Forward(Elsewhere())), &q_goal);
  EXPECT_NEAR(ik.diagnostics().manipulability / std::abs(J.determinant()), 1.0, 1e-12);
  EXPECT_NEAR(ik.diagnostics().position_error_m,
              (chain.Forward(Elsewhere()).translation() - chain.Forward(q).translation()).norm(),
              1e-15);

  IkProblem position = Problem(q, chain.Forward(Elsewhere()));
  position.position_only = true;
  ik.Solve(position, &q_goal);
  const Eigen::Matrix3d JvJvT = J.topRows<3>() * J.topRows<3>().transpose();
  EXPECT_NEAR(ik.diagnostics().manipulability / std::sqrt(JvJvT.determinant()), 1.0, 1e-12);
}

TEST(ResolvedRateIkTest, TheTwistCapScalesTheWholeTwist) {
  const SerialChain chain = Vx300sReferenceChain();
  ResolvedRateIkParams params;  // k_t = k_r = 4 1/s
  params.max_linear_m_per_s = 0.1;
  params.max_angular_rad_per_s = 0.5;
  ResolvedRateIk ik(chain, params);
  const JointVector q = Regular();
  const Eigen::Isometry3d X = chain.Forward(q);
  const double dt = 0.01;

  // 10 m away and 0.5 rad off: ν = [40 m/s along x; 2 rad/s], the linear cap binds
  Eigen::Isometry3d X_target = X;
  X_target.translation() += Eigen::Vector3d(10, 0, 0);
  X_target.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) * X.linear();
  Vector6d nu_uncapped;
  nu_uncapped << 40, 0, 0, 0, 0, 2;
  JointVector q_goal, qdot;
  ik.Solve(Problem(q, X_target, Vector6d::Zero(), dt), &q_goal);
  const double c = 0.1 / 40;
  EXPECT_NEAR(ik.diagnostics().twist_scale, c, 1e-15);
  ik.JointVelocity(q, c * nu_uncapped, &qdot);
  EXPECT_LT((q_goal - q - qdot * dt).cwiseAbs().maxCoeff(), 1e-12);
  const Vector6d commanded = chain.Jacobian(q) * (q_goal - q) / dt;
  EXPECT_NEAR(commanded.head<3>().norm(), 0.1, 1e-9);
  EXPECT_NEAR(commanded(5), 2 * c, 1e-9);

  // on the spot but π/2 off: the angular cap binds
  X_target.translation() = X.translation();
  X_target.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()) * X.linear();
  ik.Solve(Problem(q, X_target, Vector6d::Zero(), dt), &q_goal);
  EXPECT_NEAR(ik.diagnostics().twist_scale, 0.5 / (4 * M_PI / 2), 1e-15);
}

TEST(ResolvedRateIkTest, VelocityLimitsScaleTheWholeStep) {
  const SerialChain chain = Vx300sReferenceChain();
  ResolvedRateIk ik(chain, FeedForwardOnly());
  const JointVector q = Regular();
  const double dt = 0.05;
  JointVector qdot;
  ik.JointVelocity(q, Twist(10.0), &qdot);
  const JointVector unscaled = qdot * dt;
  const JointVector room = chain.velocity_limits() * dt;
  ASSERT_GT((unscaled.cwiseAbs().array() / room.array()).maxCoeff(), 1.5);

  JointVector q_goal;
  EXPECT_EQ(ik.Solve(Problem(q, chain.Forward(q), Twist(10.0), dt), &q_goal).code,
            StatusCode::kLimited);
  const JointVector dq = q_goal - q;
  const double s = dq.dot(unscaled) / unscaled.squaredNorm();
  EXPECT_LT(s, 1.0 / 1.5);
  EXPECT_LT((dq - s * unscaled).norm(), 1e-12 * unscaled.norm());              // parallel
  EXPECT_NEAR((dq.cwiseAbs().array() / room.array()).maxCoeff(), 1.0, 1e-12);  // one binds
  EXPECT_NEAR(ik.diagnostics().step_scale, s, 1e-12);
  EXPECT_TRUE(chain.WithinLimits(q_goal));
}

TEST(ResolvedRateIkTest, PositionLimitsScaleTheWholeStep) {
  const SerialChain chain = Vx300sReferenceChain();
  ResolvedRateIk ik(chain, FeedForwardOnly());
  const int kElbow = 2;
  JointVector q = Regular();
  q[kElbow] = chain.upper_limits()[kElbow] - 1e-3;
  JointVector qdot;
  ik.JointVelocity(q, Twist(0.2), &qdot);
  const Vector6d nu = qdot[kElbow] > 0 ? Twist(0.2) : Twist(-0.2);
  ik.JointVelocity(q, nu, &qdot);
  ASSERT_GT(qdot[kElbow], 0.0);
  ASSERT_LT(qdot.cwiseAbs().maxCoeff(), M_PI);
  // a step that would go 1 mrad past the elbow's stop: halved
  const double dt = 2e-3 / qdot[kElbow];
  const JointVector unscaled = qdot * dt;

  JointVector q_goal;
  EXPECT_EQ(ik.Solve(Problem(q, chain.Forward(q), nu, dt), &q_goal).code, StatusCode::kLimited);
  EXPECT_NEAR(q_goal[kElbow], chain.upper_limits()[kElbow], 1e-15);
  EXPECT_TRUE(chain.WithinLimits(q_goal));
  const JointVector dq = q_goal - q;
  EXPECT_NEAR(ik.diagnostics().step_scale, 0.5, 1e-12);
  EXPECT_LT((dq - 0.5 * unscaled).norm(), 1e-12 * unscaled.norm());

  // at the stop and pushing on: the whole arm holds (one factor for the whole step)
  q[kElbow] = chain.upper_limits()[kElbow];
  EXPECT_EQ(ik.Solve(Problem(q, chain.Forward(q), nu, dt), &q_goal).code, StatusCode::kLimited);
  EXPECT_EQ(q_goal, q);
  EXPECT_EQ(ik.diagnostics().step_scale, 0.0);
}

TEST(ResolvedRateIkTest, LimitedIsReportedBeforeNearSingular) {
  const SerialChain chain = Vx300sReferenceChain();
  ResolvedRateIk ik(chain, FeedForwardOnly());
  const JointVector q = NearStretched();
  JointVector q_goal;
  EXPECT_EQ(ik.Solve(Problem(q, chain.Forward(q), Twist(10.0), 0.05), &q_goal).code,
            StatusCode::kLimited);
  EXPECT_GT(ik.diagnostics().num_damped, 0);
  EXPECT_LT(ik.diagnostics().step_scale, 1.0);
}

TEST(ResolvedRateIkTest, NonFiniteInputHoldsThePresentJoints) {
  const SerialChain chain = Vx300sReferenceChain();
  ResolvedRateIk ik(chain);
  const JointVector q = Regular();
  const IkProblem good = Problem(q, chain.Forward(Elsewhere()), Twist(0.1), 0.01);
  const std::vector<std::function<void(IkProblem*)>> corruptions = {
      [](IkProblem* p) { p->dt_s = kNaN; },
      [](IkProblem* p) { p->dt_s = kInf; },
      [](IkProblem* p) { p->X_BE_target.translation()(1) = kNaN; },
      [](IkProblem* p) { p->X_BE_target.translation()(2) = -kInf; },
      [](IkProblem* p) { p->X_BE_target.linear()(2, 0) = kNaN; },
      [](IkProblem* p) { p->V_BE_feedforward(0) = kInf; },
      [](IkProblem* p) { p->V_BE_feedforward(4) = kNaN; },
  };
  for (std::size_t i = 0; i < corruptions.size(); ++i) {
    IkProblem bad = good;
    corruptions[i](&bad);
    JointVector q_goal = JointVector::Constant(7.0);
    EXPECT_EQ(ik.Solve(bad, &q_goal).code, StatusCode::kNonFiniteInput) << "corruption " << i;
    EXPECT_EQ(q_goal, q) << "corruption " << i;
  }
  // without finite joints there is nothing to hold: the caller's value stays
  IkProblem bad = good;
  bad.q(3) = kNaN;
  JointVector q_goal = JointVector::Constant(7.0);
  EXPECT_EQ(ik.Solve(bad, &q_goal).code, StatusCode::kNonFiniteInput);
  EXPECT_EQ(q_goal, JointVector::Constant(7.0));
  JointVector qdot = JointVector::Constant(7.0);
  EXPECT_EQ(ik.JointVelocity(bad.q, Twist(), &qdot).code, StatusCode::kNonFiniteInput);
  EXPECT_EQ(qdot, JointVector::Constant(7.0));
  EXPECT_EQ(ik.JointVelocity(q, Vector6d::Constant(kNaN), &qdot).code, StatusCode::kNonFiniteInput);
  EXPECT_EQ(qdot, JointVector::Constant(7.0));
}

TEST(ResolvedRateIkTest, NonPositiveTimeStepHolds) {
  const SerialChain chain = Vx300sReferenceChain();
  ResolvedRateIk ik(chain);
  for (const double dt : {0.0, -0.01}) {
    JointVector q_goal;
    EXPECT_EQ(ik.Solve(Problem(Regular(), chain.Forward(Elsewhere()), Twist(), dt), &q_goal).code,
              StatusCode::kFailed);
    EXPECT_EQ(q_goal, Regular());
  }
}

TEST(ResolvedRateIkTest, JointsPastAStopStartFromTheStop) {
  // Sleep rests the shoulder on its −106° stop; a reading slightly beyond starts from the stop
  const SerialChain chain = Vx300sReferenceChain();
  ResolvedRateIk ik(chain, FeedForwardOnly());
  JointVector q = Regular();
  q[1] = chain.lower_limits()[1] - 0.01;
  JointVector q_goal;
  EXPECT_EQ(ik.Solve(Problem(q, chain.Forward(q)), &q_goal).code, StatusCode::kOk);
  JointVector at_stop = q;
  at_stop[1] = chain.lower_limits()[1];
  EXPECT_EQ(q_goal, at_stop);
}

// 1,000 seeded configurations, each with a random target and problem: reachable poses, far
// points, huge coordinates, garbage rotations, huge feed-forward, NaN/inf anywhere, both damping
// scopes, both tasks. The goal is always finite, within the joint range, and one step away at
// most q̇max·Δt.
TEST(ResolvedRateIkTest, EveryGoalIsFiniteAndWithinTheLimits) {
  const SerialChain chain = Vx300sReferenceChain();
  ResolvedRateIkParams kdl_rule;
  kdl_rule.damping_scope = DampingScope::kBelowThreshold;
  ResolvedRateIk ik_all(chain);
  ResolvedRateIk ik_below(chain, kdl_rule);
  RandomConfigurations configurations(chain, 8);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> exponent(0.0, 300.0);
  std::uniform_real_distribution<double> dt_draw(1e-3, 0.1);
  std::uniform_int_distribution<int> element(0, 15);
  const double specials[] = {kNaN, kInf, -kInf};
  int held = 0;
  for (int k = 0; k < 1000; ++k) {
    const JointVector q = configurations.Next();
    IkProblem problem;
    problem.q = q;
    problem.dt_s = dt_draw(rng);
    problem.position_only = k % 3 == 0;
    Eigen::Vector3d axis(unit(rng), unit(rng), unit(rng));
    problem.X_BE_target.linear() = Eigen::AngleAxisd(M_PI * unit(rng), axis.normalized()).matrix();
    for (int i = 0; i < 6; ++i) problem.V_BE_feedforward(i) = 0.1 * unit(rng);
    switch (k % 5) {
      case 0:  // reachable
        problem.X_BE_target = chain.Forward(configurations.Next());
        break;
      case 1:  // out of reach
        problem.X_BE_target.translation() = 5.0 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        break;
      case 2:  // huge coordinates and feed-forward
        problem.X_BE_target.translation() =
            std::pow(10.0, exponent(rng)) * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
        problem.V_BE_feedforward *= std::pow(10.0, exponent(rng));
        break;
      case 3: {  // a NaN or inf somewhere
        const int e = element(rng);
        const double bad = specials[k % 3];
        if (e < 3)
          problem.X_BE_target.translation()(e) = bad;
        else if (e < 12)
          problem.X_BE_target.linear()((e - 3) / 3, (e - 3) % 3) = bad;
        else if (e < 15)
          problem.V_BE_feedforward(e - 12) = bad;
        else
          problem.dt_s = bad;
        break;
      }
      case 4:  // not a rotation at all
        for (int i = 0; i < 9; ++i) problem.X_BE_target.linear()(i / 3, i % 3) = 10.0 * unit(rng);
        break;
    }
    JointVector q_goal = JointVector::Constant(kNaN);
    const Status status = (k % 2 ? ik_below : ik_all).Solve(problem, &q_goal);
    ASSERT_TRUE(q_goal.allFinite()) << "k = " << k;
    ASSERT_TRUE(chain.WithinLimits(q_goal)) << "k = " << k;
    if (status.code == StatusCode::kNonFiniteInput || status.code == StatusCode::kFailed) {
      ASSERT_EQ(q_goal, q) << "k = " << k;
      ++held;
      continue;
    }
    const JointVector bound = chain.velocity_limits() * problem.dt_s * (1 + 1e-12);
    ASSERT_TRUE(((q_goal - q).cwiseAbs().array() <= bound.array()).all()) << "k = " << k;
  }
  // the non-finite draws are held, the rest move (a NaN in an unused rotation does not count)
  EXPECT_GT(held, 150);
  EXPECT_LT(held, 210);
}

TEST(ResolvedRateIkTest, SolveAllocatesNothing) {
  const SerialChain chain = Vx300sReferenceChain();
  ResolvedRateIkParams kdl_rule;
  kdl_rule.damping_scope = DampingScope::kBelowThreshold;
  ResolvedRateIk ik_all(chain);
  ResolvedRateIk ik_below(chain, kdl_rule);
  std::vector<IkProblem> problems;
  for (const JointVector& q :
       {Regular(), NearStretched(), NearStretchedWristStraight(), JointVector::Zero().eval()}) {
    problems.push_back(Problem(q, chain.Forward(Elsewhere()), Twist(), 0.025));
    problems.push_back(problems.back());
    problems.back().position_only = true;
  }
  JointVector q_goal, qdot;
  testing::AllocationCounter counter;
  for (const IkProblem& problem : problems) {
    ik_all.Solve(problem, &q_goal);
    ik_below.Solve(problem, &q_goal);
    ik_all.JointVelocity(problem.q, Twist(), &qdot);
    ik_below.JointVelocity(problem.q, Twist(), &qdot);
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(ResolvedRateIkTest, RejectsBadParameters) {
  EXPECT_EQ(ResolvedRateIkParams{}.Validate(), "");
  const std::vector<std::pair<std::function<void(ResolvedRateIkParams*)>, const char*>> cases = {
      {[](ResolvedRateIkParams* p) { p->k_t_per_s = -1; }, "k_t_per_s"},
      {[](ResolvedRateIkParams* p) { p->k_r_per_s = kNaN; }, "k_r_per_s"},
      {[](ResolvedRateIkParams* p) { p->max_linear_m_per_s = 0; }, "max_linear_m_per_s"},
      {[](ResolvedRateIkParams* p) { p->max_angular_rad_per_s = kInf; }, "max_angular_rad_per_s"},
      {[](ResolvedRateIkParams* p) { p->damping = 0; }, "damping"},
      {[](ResolvedRateIkParams* p) { p->sigma_threshold = -0.05; }, "sigma_threshold"},
      {[](ResolvedRateIkParams* p) { p->damping_scope = static_cast<DampingScope>(7); },
       "damping_scope"},
      {[](ResolvedRateIkParams* p) { p->position_weight = 0; }, "position_weight"},
      {[](ResolvedRateIkParams* p) { p->orientation_weight = kNaN; }, "orientation_weight"},
  };
  const SerialChain chain = Vx300sReferenceChain();
  for (const auto& [corrupt, field] : cases) {
    ResolvedRateIkParams params;
    corrupt(&params);
    EXPECT_EQ(params.Validate().rfind(field, 0), 0u) << params.Validate();
    EXPECT_THROW(ResolvedRateIk(chain, params), std::invalid_argument) << field;
  }
}

TEST(ResolvedRateIkTest, RejectsAChainWithoutVelocityLimits) {
  const SerialChain reference = Vx300sReferenceChain();
  std::array<RevoluteJoint, kNumArmJoints> joints = reference.joints();
  joints[4].velocity_limit_rad_per_s = 0.0;
  const SerialChain chain(joints, reference.X_LE(), "base_link", "ee_gripper_link");
  EXPECT_THROW(ResolvedRateIk{chain}, std::invalid_argument);
}

}  // namespace
}  // namespace teleop

namespace teleop {
namespace {

TEST(ResolvedRateIkMeasuredTest, ErrorOnTheMeasuredPoseIntegratesAwayAnOffset) {
  // the "arm" always sits 1 cm below where q says (a sag the model does not know): closing the
  // loop on the measured pose drives q until the measured pose reaches the target
  const SerialChain chain = testing::Vx300sReferenceChain();
  ResolvedRateIkParams params;
  params.k_t_per_s = 10;
  params.k_r_per_s = 10;
  ResolvedRateIk ik(chain, params);
  JointVector q;
  q << 0, -0.5, 0.9, 0, -0.4, 0;
  IkProblem problem;
  problem.dt_s = 0.01;
  problem.X_BE_target = chain.Forward(q);
  problem.error_from_measured = true;
  for (int k = 0; k < 2000; ++k) {
    problem.q = q;
    problem.X_BE_measured = chain.Forward(q);
    problem.X_BE_measured.translation().z() -= 0.01;
    ASSERT_FALSE(ik.Solve(problem, &q).code == StatusCode::kNonFiniteInput);
  }
  Eigen::Isometry3d measured = chain.Forward(q);
  measured.translation().z() -= 0.01;
  EXPECT_LT((measured.translation() - problem.X_BE_target.translation()).norm(), 1e-6);
  // a non-finite measurement holds
  problem.q = q;
  problem.X_BE_measured.translation().x() = NAN;
  JointVector held;
  EXPECT_EQ(ik.Solve(problem, &held).code, StatusCode::kNonFiniteInput);
  EXPECT_EQ(held, q);
}

}  // namespace
}  // namespace teleop
