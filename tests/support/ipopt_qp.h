#pragma once
/// The oracle for DenseQpSolver: the same QP (core/ik/qp/dense_qp.h's convention,
/// min ½xᵀHx + cᵀx s.t. A_eq·x = b_eq, A_in·x ≥ b_in) solved by Ipopt 3.11 (Debian
/// coinor-libipopt-dev, interior point) through its C++ TNLP interface, with tight tolerances:
/// tol 1e-10, mu_strategy adaptive, constant Hessian and Jacobians, no output or banner.
/// Test-only: allocates, and is thousands of times slower than DenseQpSolver.

#include <Eigen/Core>
#include <memory>

#include "core/ik/qp/dense_qp.h"

namespace teleop::testing {

struct IpoptQpResult {
  bool solved{false};  ///< Ipopt reported Solve_Succeeded
  int status{0};       ///< Ipopt's ApplicationReturnStatus
  int iterations{0};   ///< Ipopt's iteration count
  Eigen::VectorXd x;
  Eigen::VectorXd mu;      ///< equality multipliers, dense_qp.h's sign convention
  Eigen::VectorXd lambda;  ///< inequality multipliers, ≥ 0 (Ipopt's, negated)
};

class IpoptQpSolver {
 public:
  IpoptQpSolver();  ///< one IpoptApplication, reused for every Solve
  ~IpoptQpSolver();
  IpoptQpSolver(const IpoptQpSolver&) = delete;
  IpoptQpSolver& operator=(const IpoptQpSolver&) = delete;

  /// Solves p from x = 0.
  IpoptQpResult Solve(const QpProblem& p);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace teleop::testing
