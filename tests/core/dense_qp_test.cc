#include "core/ik/qp/dense_qp.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>

#include "tests/support/allocation_counter.h"
#include "tests/support/random_qp.h"

namespace teleop {
namespace {

using testing::OwnedQp;
using testing::RandomSeikoQp;

// SEIKO's point-contact QP (core/ik/seiko_ik.h): 9 variables, 3 equalities, 36 inequalities
constexpr int kSeikoN = testing::kSeikoQpN;
constexpr int kSeikoEq = testing::kSeikoQpEq;
constexpr int kSeikoIn = testing::kSeikoQpIn;
constexpr double kKktTolerance = 1e-9;

QpKktResidual Kkt(const DenseQpSolver& solver, const QpProblem& p, const Eigen::VectorXd& x) {
  return QpKktResiduals(p, x, solver.equality_multipliers(), solver.inequality_multipliers());
}

class DenseQpTest : public ::testing::Test {
 protected:
  // one solver with SEIKO's capacity solves every smaller hand-made problem as well
  DenseQpSolver solver_{kSeikoN, kSeikoEq, kSeikoIn};
};

TEST_F(DenseQpTest, UnconstrainedMinimum) {
  // min x0² + 2·x1² − 2·x0 − 8·x1: x = (1, 2); x0 + x1 ≥ 0 stays inactive
  OwnedQp qp(2);
  qp.H << 2, 0, 0, 4;
  qp.c << -2, -8;
  qp.A_in.resize(1, 2);
  qp.b_in.resize(1);
  qp.A_in << 1, 1;
  qp.b_in.resize(1);
  qp.b_in << 0;
  Eigen::VectorXd x(2);
  ASSERT_TRUE(solver_.Solve(qp.problem(), x).ok());
  EXPECT_NEAR(x(0), 1.0, 1e-15);
  EXPECT_NEAR(x(1), 2.0, 1e-15);
  EXPECT_EQ(solver_.active_inequalities().size(), 0);
  EXPECT_EQ(solver_.inequality_multipliers()(0), 0.0);
  EXPECT_EQ(solver_.iterations(), 0);
  EXPECT_NEAR(solver_.objective(), -9.0, 1e-14);
  EXPECT_LT(Kkt(solver_, qp.problem(), x).Max(), kKktTolerance);
}

TEST_F(DenseQpTest, OneActiveBound) {
  // min (x0 − 1)² + (x1 − 2)² s.t. x1 ≤ 1, x0 ≥ −5: x = (1, 1), λ = (2, 0)
  OwnedQp qp(2);
  qp.H << 2, 0, 0, 2;
  qp.c << -2, -4;
  qp.A_in.resize(2, 2);
  qp.b_in.resize(2);
  qp.A_in << 0, -1, 1, 0;
  qp.b_in.resize(2);
  qp.b_in << -1, -5;
  Eigen::VectorXd x(2);
  ASSERT_TRUE(solver_.Solve(qp.problem(), x).ok());
  EXPECT_NEAR(x(0), 1.0, 1e-15);
  EXPECT_NEAR(x(1), 1.0, 1e-15);
  ASSERT_EQ(solver_.active_inequalities().size(), 1);
  EXPECT_EQ(solver_.active_inequalities()(0), 0);
  EXPECT_TRUE(solver_.inequality_active(0));
  EXPECT_FALSE(solver_.inequality_active(1));
  EXPECT_NEAR(solver_.inequality_multipliers()(0), 2.0, 1e-14);
  EXPECT_EQ(solver_.inequality_multipliers()(1), 0.0);
  EXPECT_EQ(solver_.iterations(), 1);
  EXPECT_LT(Kkt(solver_, qp.problem(), x).Max(), kKktTolerance);
}

TEST_F(DenseQpTest, EqualityOnly) {
  // min ½‖x‖² s.t. x0 + x1 + x2 = 3: x = (1, 1, 1), μ = 1
  OwnedQp qp(3);
  qp.H.setIdentity();
  qp.c.setZero();
  qp.A_eq.resize(1, 3);
  qp.A_eq << 1, 1, 1;
  qp.b_eq.resize(1);
  qp.b_eq << 3;
  Eigen::VectorXd x(3);
  ASSERT_TRUE(solver_.Solve(qp.problem(), x).ok());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(x(i), 1.0, 1e-15);
  EXPECT_NEAR(solver_.equality_multipliers()(0), 1.0, 1e-15);
  EXPECT_EQ(solver_.iterations(), 1);
  EXPECT_LT(Kkt(solver_, qp.problem(), x).Max(), kKktTolerance);
}

TEST_F(DenseQpTest, TwoEqualitiesWithNegativeMultiplier) {
  // min ½‖x − (0, 0, 5)‖² s.t. x0 = 1, x1 = −2: x = (1, −2, 5), μ = (1, −2) (free sign)
  OwnedQp qp(3);
  qp.H.setIdentity();
  qp.c << 0, 0, -5;
  qp.A_eq.resize(2, 3);
  qp.A_eq << 1, 0, 0, 0, 1, 0;
  qp.b_eq.resize(2);
  qp.b_eq << 1, -2;
  Eigen::VectorXd x(3);
  ASSERT_TRUE(solver_.Solve(qp.problem(), x).ok());
  EXPECT_NEAR(x(0), 1.0, 1e-15);
  EXPECT_NEAR(x(1), -2.0, 1e-15);
  EXPECT_NEAR(x(2), 5.0, 1e-15);
  EXPECT_NEAR(solver_.equality_multipliers()(0), 1.0, 1e-15);
  EXPECT_NEAR(solver_.equality_multipliers()(1), -2.0, 1e-15);
}

TEST_F(DenseQpTest, BoxCornerSolution) {
  // min ½‖x − (3, −3)‖² in the box −1 ≤ x ≤ 1: the corner (1, −1); rows x0 ≥ −1, −x0 ≥ −1,
  // x1 ≥ −1, −x1 ≥ −1, so rows 1 and 2 are active, each with λ = 2
  OwnedQp qp(2);
  qp.H.setIdentity();
  qp.c << -3, 3;
  qp.A_in.resize(4, 2);
  qp.A_in << 1, 0, -1, 0, 0, 1, 0, -1;
  qp.b_in = -Eigen::VectorXd::Ones(4);
  Eigen::VectorXd x(2);
  ASSERT_TRUE(solver_.Solve(qp.problem(), x).ok());
  EXPECT_NEAR(x(0), 1.0, 1e-15);
  EXPECT_NEAR(x(1), -1.0, 1e-15);
  ASSERT_EQ(solver_.active_inequalities().size(), 2);
  EXPECT_TRUE(solver_.inequality_active(1));
  EXPECT_TRUE(solver_.inequality_active(2));
  const Eigen::Vector4d lambda_expected(0, 2, 2, 0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(solver_.inequality_multipliers()(i), lambda_expected(i), 1e-14) << i;
  }
  EXPECT_NEAR(solver_.objective(), 0.5 * 8.0 - 9.0, 1e-14);  // ½‖x‖² + cᵀx
  EXPECT_LT(Kkt(solver_, qp.problem(), x).Max(), kKktTolerance);
}

TEST_F(DenseQpTest, RedundantInequalityStaysInactive) {
  // min (x0 − 3)² + (x1 − 3)² s.t. x0 ≤ 1, x1 ≤ 1, x0 + x1 ≤ 2 (three lines through (1, 1)),
  // plus a duplicate of x0 + x1 ≤ 2: the most violated, x0 + x1 ≤ 2, is added first and lands
  // on (1, 1), where the rest hold with equality and are never added. λ = (0, 0, 4, 0).
  OwnedQp qp(2);
  qp.H = 2 * Eigen::Matrix2d::Identity();
  qp.c << -6, -6;
  qp.A_in.resize(4, 2);
  qp.b_in.resize(4);
  qp.A_in << -1, 0, 0, -1, -1, -1, -1, -1;
  qp.b_in << -1, -1, -2, -2;
  Eigen::VectorXd x(2);
  ASSERT_TRUE(solver_.Solve(qp.problem(), x).ok());
  EXPECT_NEAR(x(0), 1.0, 1e-15);
  EXPECT_NEAR(x(1), 1.0, 1e-15);
  ASSERT_EQ(solver_.active_inequalities().size(), 1);
  EXPECT_EQ(solver_.active_inequalities()(0), 2);
  EXPECT_NEAR(solver_.inequality_multipliers()(2), 4.0, 1e-14);
  EXPECT_LT(Kkt(solver_, qp.problem(), x).Max(), kKktTolerance);
}

TEST_F(DenseQpTest, RedundantEqualityIsSkipped) {
  // x0 + x1 + x2 = 3 twice (the second scaled by 2): the second is dependent and consistent
  OwnedQp qp(3);
  qp.H.setIdentity();
  qp.c.setZero();
  qp.A_eq.resize(2, 3);
  qp.A_eq << 1, 1, 1, 2, 2, 2;
  qp.b_eq.resize(2);
  qp.b_eq << 3, 6;
  Eigen::VectorXd x(3);
  ASSERT_TRUE(solver_.Solve(qp.problem(), x).ok());
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(x(i), 1.0, 1e-15);
  EXPECT_NEAR(solver_.equality_multipliers()(0), 1.0, 1e-15);
  EXPECT_EQ(solver_.equality_multipliers()(1), 0.0);
  EXPECT_LT(Kkt(solver_, qp.problem(), x).Max(), kKktTolerance);
}

TEST_F(DenseQpTest, TwoConstraintsAddedInTurn) {
  // min ½‖x − (0, −4)‖² s.t. x1 ≥ −1 (row 0), x0 + x1 ≥ 1 (row 1). Row 1 is the most violated
  // (by 5) and lands on (2.5, −1.5), which violates row 0; adding it gives (2, −1) with
  // stationarity (2, 3) = λ₀·(0, 1) + λ₁·(1, 1): λ = (1, 2), no drop.
  OwnedQp qp(2);
  qp.H.setIdentity();
  qp.c << 0, 4;
  qp.A_in.resize(2, 2);
  qp.b_in.resize(2);
  qp.A_in << 0, 1, 1, 1;
  qp.b_in << -1, 1;
  Eigen::VectorXd x(2);
  ASSERT_TRUE(solver_.Solve(qp.problem(), x).ok());
  EXPECT_NEAR(x(0), 2.0, 1e-14);
  EXPECT_NEAR(x(1), -1.0, 1e-14);
  ASSERT_EQ(solver_.active_inequalities().size(), 2);
  EXPECT_EQ(solver_.active_inequalities()(0), 1);
  EXPECT_EQ(solver_.active_inequalities()(1), 0);
  EXPECT_NEAR(solver_.inequality_multipliers()(0), 1.0, 1e-14);
  EXPECT_NEAR(solver_.inequality_multipliers()(1), 2.0, 1e-14);
  EXPECT_EQ(solver_.iterations(), 2);
  EXPECT_LT(Kkt(solver_, qp.problem(), x).Max(), kKktTolerance);
}

TEST_F(DenseQpTest, PartialStepDropsAConstraint) {
  // min ½‖x‖² s.t. 10·x0 ≥ 10 (row 0) and x0 + 2·x1 ≥ 6 (row 1). Row 0 is the most violated
  // (by 10) and is added: x = (1, 0), violating row 1 by 5. With both active row 0's multiplier
  // would be −0.025, so it reaches zero first (partial step) and row 0 is dropped; the full
  // step then projects onto row 1 alone: x = 1.2·(1, 2) = (1.2, 2.4), where row 0 holds.
  // Three steps: add, drop, add.
  OwnedQp qp(2);
  qp.H.setIdentity();
  qp.c.setZero();
  qp.A_in.resize(2, 2);
  qp.b_in.resize(2);
  qp.A_in << 10, 0, 1, 2;
  qp.b_in << 10, 6;
  Eigen::VectorXd x(2);
  ASSERT_TRUE(solver_.Solve(qp.problem(), x).ok());
  EXPECT_NEAR(x(0), 1.2, 1e-14);
  EXPECT_NEAR(x(1), 2.4, 1e-14);
  ASSERT_EQ(solver_.active_inequalities().size(), 1);
  EXPECT_EQ(solver_.active_inequalities()(0), 1);
  EXPECT_FALSE(solver_.inequality_active(0));
  EXPECT_EQ(solver_.inequality_multipliers()(0), 0.0);
  EXPECT_NEAR(solver_.inequality_multipliers()(1), 1.2, 1e-14);
  EXPECT_EQ(solver_.iterations(), 3);
  EXPECT_LT(Kkt(solver_, qp.problem(), x).Max(), kKktTolerance);
}

TEST_F(DenseQpTest, InfeasibleInequalitiesAreReported) {
  // x0 ≥ 1 and x0 ≤ 0
  OwnedQp qp(2);
  qp.H.setIdentity();
  qp.c.setZero();
  qp.A_in.resize(2, 2);
  qp.b_in.resize(2);
  qp.A_in << 1, 0, -1, 0;
  qp.b_in << 1, 0;
  Eigen::VectorXd x = Eigen::Vector2d(7, 7);
  const Status s = solver_.Solve(qp.problem(), x);
  EXPECT_EQ(s.code, StatusCode::kFailed);
  EXPECT_STREQ(s.detail, "QP inequality constraints are infeasible");
  EXPECT_EQ(x, Eigen::VectorXd(Eigen::Vector2d(7, 7)));  // untouched
}

TEST_F(DenseQpTest, InfeasibleWithEqualitiesIsReported) {
  // x0 + x1 = 0 with x0 ≥ 1 and x1 ≥ 1
  OwnedQp qp(2);
  qp.H.setIdentity();
  qp.c.setZero();
  qp.A_eq.resize(1, 2);
  qp.A_eq << 1, 1;
  qp.b_eq.resize(1);
  qp.b_eq << 0;
  qp.A_in.setIdentity(2, 2);
  qp.b_in.resize(2);
  qp.b_in << 1, 1;
  Eigen::VectorXd x(2);
  const Status s = solver_.Solve(qp.problem(), x);
  EXPECT_EQ(s.code, StatusCode::kFailed);
  EXPECT_STREQ(s.detail, "QP inequality constraints are infeasible");
}

TEST_F(DenseQpTest, InconsistentEqualitiesAreReported) {
  OwnedQp qp(2);
  qp.H.setIdentity();
  qp.c.setZero();
  qp.A_eq.resize(2, 2);
  qp.A_eq << 1, 0, 1, 0;
  qp.b_eq.resize(2);
  qp.b_eq << 1, 2;
  Eigen::VectorXd x(2);
  const Status s = solver_.Solve(qp.problem(), x);
  EXPECT_EQ(s.code, StatusCode::kFailed);
  EXPECT_STREQ(s.detail, "equality constraints are inconsistent");
}

TEST_F(DenseQpTest, NonFiniteInputIsRejected) {
  OwnedQp qp(2);
  qp.H.setIdentity();
  qp.c.setZero();
  qp.A_in.resize(1, 2);
  qp.b_in.resize(1);
  qp.A_in << 1, 1;
  qp.b_in.resize(1);
  for (double bad :
       {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    qp.b_in << bad;
    Eigen::VectorXd x = Eigen::Vector2d(7, 7);
    EXPECT_EQ(solver_.Solve(qp.problem(), x).code, StatusCode::kNonFiniteInput);
    EXPECT_EQ(x, Eigen::VectorXd(Eigen::Vector2d(7, 7)));
  }
  qp.b_in << 0;
  qp.H(1, 0) = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd x(2);
  EXPECT_EQ(solver_.Solve(qp.problem(), x).code, StatusCode::kNonFiniteInput);
}

TEST_F(DenseQpTest, NonPositiveDefiniteHessianIsRejected) {
  OwnedQp qp(2);
  qp.c.setZero();
  Eigen::VectorXd x = Eigen::Vector2d(7, 7);
  for (const Eigen::Matrix2d& H :
       {Eigen::Matrix2d(Eigen::Vector2d(1, -1).asDiagonal()),
        Eigen::Matrix2d(Eigen::Vector2d(1, 0).asDiagonal()),
        (Eigen::Matrix2d() << 1, 2, 2, 1).finished()}) {  // indefinite: eigenvalues 3, −1
    qp.H = H;
    const Status s = solver_.Solve(qp.problem(), x);
    EXPECT_EQ(s.code, StatusCode::kFailed);
    EXPECT_STREQ(s.detail, "H is not positive definite");
  }
  EXPECT_EQ(x, Eigen::VectorXd(Eigen::Vector2d(7, 7)));
}

TEST_F(DenseQpTest, SizesBeyondCapacityAreRejected) {
  OwnedQp qp(kSeikoN + 1);
  qp.H.setIdentity();
  qp.c.setZero();
  Eigen::VectorXd x(kSeikoN + 1);
  EXPECT_EQ(solver_.Solve(qp.problem(), x).code, StatusCode::kFailed);
  OwnedQp small(2);
  small.H.setIdentity();
  small.c.setZero();
  Eigen::VectorXd wrong(3);
  EXPECT_EQ(solver_.Solve(small.problem(), wrong).code, StatusCode::kFailed);
}

TEST(DenseQpConfigTest, InvalidConfigOrSizesThrow) {
  EXPECT_EQ(DenseQpConfig{}.Validate(), "");
  DenseQpConfig bad;
  bad.feasibility_tolerance = 0.0;
  EXPECT_NE(bad.Validate().find("feasibility_tolerance"), std::string::npos);
  EXPECT_THROW(DenseQpSolver(9, 3, 36, bad), std::invalid_argument);
  bad = {};
  bad.max_iterations = 0;
  EXPECT_NE(bad.Validate().find("max_iterations"), std::string::npos);
  EXPECT_THROW(DenseQpSolver(0, 0, 0), std::invalid_argument);
  EXPECT_THROW(DenseQpSolver(2, -1, 0), std::invalid_argument);
}

TEST_F(DenseQpTest, FixedSizeInputsBindAndSolveAllocatesNothing) {
  std::mt19937_64 rng(7);
  const OwnedQp dynamic = RandomSeikoQp(rng);
  // SEIKO will hold fixed-size matrices; they bind to the Ref members without a copy
  const Eigen::Matrix<double, kSeikoN, kSeikoN> H = dynamic.H;
  const Eigen::Matrix<double, kSeikoN, 1> c = dynamic.c;
  const Eigen::Matrix<double, kSeikoEq, kSeikoN> A_eq = dynamic.A_eq;
  const Eigen::Matrix<double, kSeikoEq, 1> b_eq = dynamic.b_eq;
  const Eigen::Matrix<double, kSeikoIn, kSeikoN> A_in = dynamic.A_in;
  const Eigen::Matrix<double, kSeikoIn, 1> b_in = dynamic.b_in;
  Eigen::Matrix<double, kSeikoN, 1> x;
  Eigen::VectorXd x_dynamic(kSeikoN);
  const QpProblem p{H, c, A_eq, b_eq, A_in, b_in};
  const QpProblem p_dynamic = dynamic.problem();
  Status s1, s2;
  {
    testing::AllocationCounter counter;
    s1 = solver_.Solve(p, x);
    s2 = solver_.Solve(p_dynamic, x_dynamic);
    EXPECT_EQ(counter.count(), 0u);
  }
  ASSERT_TRUE(s1.ok());
  ASSERT_TRUE(s2.ok());
  EXPECT_GT(solver_.active_inequalities().size(), 0);
  EXPECT_EQ(Eigen::VectorXd(x), x_dynamic);
}

TEST(DenseQpPropertyTest, KktResidualsOnRandomSeikoSizedQps) {
  DenseQpSolver solver(kSeikoN, kSeikoEq, kSeikoIn);
  std::mt19937_64 rng(20240611);
  Eigen::VectorXd x(kSeikoN);
  double worst = 0.0;
  int total_active = 0;
  int total_drops = 0;
  int max_iterations = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const OwnedQp qp = RandomSeikoQp(rng);
    ASSERT_TRUE(solver.Solve(qp.problem(), x).ok()) << "trial " << trial;
    const QpKktResidual kkt = Kkt(solver, qp.problem(), x);
    EXPECT_LT(kkt.stationarity, kKktTolerance) << trial;
    EXPECT_LT(kkt.primal_feasibility, kKktTolerance) << trial;
    EXPECT_LT(kkt.dual_feasibility, kKktTolerance) << trial;
    EXPECT_LT(kkt.complementarity, kKktTolerance) << trial;
    worst = std::max(worst, kkt.Max());
    const int active = static_cast<int>(solver.active_inequalities().size());
    total_active += active;
    // every step adds or drops one constraint: steps = m_eq + active + 2·drops
    total_drops += (solver.iterations() - kSeikoEq - active) / 2;
    max_iterations = std::max(max_iterations, solver.iterations());
    for (int k = 0; k < active; ++k) {
      EXPECT_TRUE(solver.inequality_active(solver.active_inequalities()(k)));
    }
  }
  // the set exercises the active-set logic: several active rows per problem, and drops
  EXPECT_GT(total_active, 2 * 1000);
  EXPECT_GT(total_drops, 0);
  char worst_text[32];
  std::snprintf(worst_text, sizeof worst_text, "%.3g", worst);
  RecordProperty("worst_kkt_residual", worst_text);
  RecordProperty("mean_active", std::to_string(total_active / 1000.0));
  RecordProperty("total_drops", std::to_string(total_drops));
  RecordProperty("max_iterations", std::to_string(max_iterations));
}

}  // namespace
}  // namespace teleop
