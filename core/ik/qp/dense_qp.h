#pragma once
/// A small dense strictly convex QP solver: the dual active-set method of D. Goldfarb and
/// A. Idnani, "A numerically stable dual method for solving strictly convex quadratic programs",
/// Math. Programming 27:1–33, 1983. Sized for SEIKO's point-contact QP (core/ik/seiko_ik.h:
/// 9 variables, 3 equalities, 36 inequalities) but any size works.
///
/// Problem (constraints are given row-wise, one row per constraint):
///
///   min_x  ½·xᵀ·H·x + cᵀ·x   s.t.   A_eq·x = b_eq,   A_in·x ≥ b_in
///
/// H (n×n) must be symmetric positive definite; only its lower triangle is factored.
/// The multipliers follow the same signs: at the solution
///
///   H·x + c = A_eqᵀ·μ + A_inᵀ·λ,   λ ≥ 0,   λᵢ·(A_in·x − b_in)ᵢ = 0.
///
/// (eiquadprog's form CEᵀx + ce0 = 0, CIᵀx + ci0 ≥ 0 maps as A_eq = CEᵀ, b_eq = −ce0,
/// A_in = CIᵀ, b_in = −ci0.)
///
/// How: Cholesky H = L·Lᵀ, J = L⁻ᵀ, start from the unconstrained minimum −H⁻¹c with an empty
/// active set; add the equalities (never dropped), then repeatedly add the most violated
/// inequality, dropping active inequalities whose multiplier would turn negative (partial steps).
/// The active normals N are kept as Jᵀ·N = [R; 0] (R upper triangular), updated by Givens
/// rotations when a constraint is added or dropped. A violated constraint that no step can
/// satisfy proves the problem infeasible.
///
/// RT-safety: every buffer is sized in the constructor for the maximum sizes; Solve allocates
/// nothing, never throws, and takes any problem up to those sizes. Pass column-major,
/// inner-stride-1 matrices (any fixed or dynamic Eigen::Matrix, or blocks of one) so that the
/// Eigen::Ref members bind without a temporary copy.

#include <Eigen/Core>
#include <string>

#include "core/status.h"

namespace teleop {

/// One QP, by reference: the matrices are read during Solve, never stored. Empty constraint
/// blocks have zero rows (e.g. Eigen::MatrixXd(0, n) and Eigen::VectorXd(0), which allocate
/// nothing).
struct QpProblem {
  Eigen::Ref<const Eigen::MatrixXd> H;     ///< n×n, symmetric positive definite
  Eigen::Ref<const Eigen::VectorXd> c;     ///< n
  Eigen::Ref<const Eigen::MatrixXd> A_eq;  ///< m_eq×n
  Eigen::Ref<const Eigen::VectorXd> b_eq;  ///< m_eq
  Eigen::Ref<const Eigen::MatrixXd> A_in;  ///< m_in×n
  Eigen::Ref<const Eigen::VectorXd> b_in;  ///< m_in
};

struct DenseQpConfig {
  /// Absolute tolerance on constraint values: an inequality counts as violated when
  /// (A_in·x − b_in)ᵢ < −feasibility_tolerance; a dependent equality is accepted as redundant
  /// when its residual is within it. In (0, 1e-3].
  double feasibility_tolerance{1e-10};
  /// A new constraint normal counts as linearly dependent on the active ones when the part of
  /// L⁻¹·n outside their span is below dependence_tolerance·‖L⁻¹·n‖. In (0, 1e-3].
  double dependence_tolerance{1e-12};
  /// Cholesky rejects H when a pivot falls to pivot_tolerance times its diagonal entry or below
  /// (H not positive definite, or too close to singular). In (0, 1e-3].
  double pivot_tolerance{1e-14};
  /// Limit on add/drop steps per solve (> 0); a solve that needs more fails.
  int max_iterations{1000};

  std::string Validate() const;
};

/// The residuals of the KKT conditions of p at (x, μ, λ), all ≥ 0, in the problem's units.
struct QpKktResidual {
  double stationarity{0.0};        ///< ‖H·x + c − A_eqᵀ·μ − A_inᵀ·λ‖∞
  double primal_feasibility{0.0};  ///< max(‖A_eq·x − b_eq‖∞, maxᵢ (b_in − A_in·x)ᵢ, 0)
  double dual_feasibility{0.0};  ///< max(−minᵢ λᵢ, 0)
  double complementarity{0.0};   ///< maxᵢ |λᵢ·(A_in·x − b_in)ᵢ|
  double Max() const;
};

/// KKT residuals of any candidate solution (ours, Ipopt's, ...). Sizes must match p
/// (μ: m_eq, λ: m_in). Allocation-free.
QpKktResidual QpKktResiduals(const QpProblem& p, const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& mu,
                             const Eigen::Ref<const Eigen::VectorXd>& lambda) noexcept;

class DenseQpSolver {
 public:
  /// Capacity: at most max_n variables, max_eq equalities and max_in inequalities per problem.
  /// Throws std::invalid_argument if max_n < 1, max_eq < 0, max_in < 0 or config is invalid.
  DenseQpSolver(int max_n, int max_eq, int max_in, const DenseQpConfig& config = {});

  /// Solves p and writes the minimizer to x (size n). Returns
  /// - kOk: x, the multipliers, the active set and the objective describe the solution;
  /// - kNonFiniteInput: some entry of p is NaN or inf;
  /// - kFailed, with detail: sizes beyond capacity or inconsistent, H not positive definite,
  ///   equalities inconsistent, inequalities infeasible, or the iteration limit hit.
  /// On any status but kOk, x is left untouched (the accessors then describe nothing useful).
  /// In debug builds (NDEBUG undefined) a successful solve asserts small KKT residuals.
  /// Allocation-free, never throws.
  Status Solve(const QpProblem& p, Eigen::Ref<Eigen::VectorXd> x) noexcept;

  /// Multipliers of the last successful solve: μ (m_eq entries), λ (m_in entries, 0 when
  /// inactive). Sign convention in the file comment.
  Eigen::VectorXd::ConstSegmentReturnType equality_multipliers() const { return mu_.head(m_eq_); }
  Eigen::VectorXd::ConstSegmentReturnType inequality_multipliers() const {
    return lambda_.head(m_in_);
  }
  /// The inequalities active at the solution (indices into A_in's rows), in the order they
  /// were added. Redundant equalities are skipped; the others are always active.
  Eigen::VectorXi::ConstSegmentReturnType active_inequalities() const {
    return active_in_.head(num_active_in_);
  }
  bool inequality_active(int i) const { return is_active_(i) != 0; }
  /// Add/drop steps of the last solve (equalities included).
  int iterations() const { return iterations_; }
  /// ½·xᵀ·H·x + cᵀ·x at the solution.
  double objective() const { return objective_; }

  int max_n() const { return max_n_; }
  int max_eq() const { return max_eq_; }
  int max_in() const { return max_in_; }

 private:
  Status Factor(const QpProblem& p) noexcept;
  // for the normal n = A.row(row)ᵀ: d = Jᵀ·n, z = J₂·d₂, r = R⁻¹·d₁; returns ‖d₂‖²
  double StepDirections(const Eigen::Ref<const Eigen::MatrixXd>& A, int row) noexcept;
  bool Dependent(double d2_squared) const noexcept;
  // append constraint `id` (equality e: e, inequality i: m_eq + i) with multiplier `u`; uses d_
  void AddActive(int id, double u) noexcept;
  void DropActive(int k) noexcept;

  DenseQpConfig config_;
  int max_n_;
  int max_eq_;
  int max_in_;

  // sizes of the current problem
  int n_{0};
  int m_eq_{0};
  int m_in_{0};

  Eigen::MatrixXd L_;  // Cholesky factor (lower)
  Eigen::MatrixXd J_;  // L⁻ᵀ·Q: columns 0..q−1 span the active normals, q.. their complement
  Eigen::MatrixXd R_;  // q×q upper triangular, Jᵀ·N = [R; 0]
  Eigen::VectorXd x_;
  Eigen::VectorXd d_;
  Eigen::VectorXd z_;
  Eigen::VectorXd r_;
  Eigen::VectorXd u_;          // multipliers of the active constraints, by active position
  Eigen::VectorXi active_;     // constraint ids by active position
  int q_{0};                   // active set size
  Eigen::VectorXi is_active_;  // per inequality
  Eigen::VectorXd mu_;
  Eigen::VectorXd lambda_;
  Eigen::VectorXi active_in_;
  int num_active_in_{0};
  int iterations_{0};
  double objective_{0.0};
};

}  // namespace teleop
