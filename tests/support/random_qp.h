#pragma once
/// Seeded random strictly convex QPs for the QP solver's tests and benchmarks, in
/// core/ik/qp/dense_qp.h's convention (min ½xᵀHx + cᵀx s.t. A_eq·x = b_eq, A_in·x ≥ b_in).

#include <Eigen/Core>
#include <random>

#include "core/ik/qp/dense_qp.h"

namespace teleop::testing {

/// SEIKO's point-contact QP sizes (core/ik/seiko_ik.h): 9 variables, 3 equalities,
/// 36 inequalities.
inline constexpr int kSeikoQpN = 9;
inline constexpr int kSeikoQpEq = 3;
inline constexpr int kSeikoQpIn = 36;

/// A QP that owns its data; problem() views it (valid while this object lives).
struct OwnedQp {
  Eigen::MatrixXd H;
  Eigen::VectorXd c;
  Eigen::MatrixXd A_eq;
  Eigen::VectorXd b_eq;
  Eigen::MatrixXd A_in;
  Eigen::VectorXd b_in;

  explicit OwnedQp(int n) : H(n, n), c(n), A_eq(0, n), b_eq(0), A_in(0, n), b_in(0) {}
  QpProblem problem() const { return {H, c, A_eq, b_eq, A_in, b_in}; }
};

/// A random QP of SEIKO's size, strictly convex (H = MᵀM + 0.1·I, M 12×9 standard normal)
/// and feasible by construction: a random x0 satisfies every constraint, b_eq = A_eq·x0,
/// b_in = A_in·x0 − slack with slack 0 for about a third of the rows and uniform in [0, 1)
/// otherwise. c ~ 10·N(0, 1) puts the unconstrained minimum well outside, so several
/// inequalities end up active (about 6 on average).
inline OwnedQp RandomSeikoQp(std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int n = kSeikoQpN;
  OwnedQp qp(n);
  const Eigen::MatrixXd M = Eigen::MatrixXd::NullaryExpr(12, n, [&] { return normal(rng); });
  qp.H = M.transpose() * M + 0.1 * Eigen::MatrixXd::Identity(n, n);
  qp.c = Eigen::VectorXd::NullaryExpr(n, [&] { return 10.0 * normal(rng); });
  qp.A_eq = Eigen::MatrixXd::NullaryExpr(kSeikoQpEq, n, [&] { return normal(rng); });
  qp.A_in = Eigen::MatrixXd::NullaryExpr(kSeikoQpIn, n, [&] { return normal(rng); });
  const Eigen::VectorXd x0 = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
  Eigen::VectorXd slack(kSeikoQpIn);
  for (int i = 0; i < kSeikoQpIn; ++i) slack(i) = uniform(rng) < 1.0 / 3.0 ? 0.0 : uniform(rng);
  qp.b_eq = qp.A_eq * x0;
  qp.b_in = qp.A_in * x0 - slack;
  return qp;
}

}  // namespace teleop::testing
