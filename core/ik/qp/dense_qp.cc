#include "core/ik/qp/dense_qp.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace teleop {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// debug builds assert KKT residuals below this, relative to the size of the problem's numbers
constexpr double kDebugKktTolerance = 1e-6;

// (a, b) → (h, 0) by the rotation [c s; −s c]; the same rotation applied to the columns a, b of
// J keeps Jᵀ·n consistent
struct Givens {
  double c{1.0};
  double s{0.0};
};

Givens MakeGivens(double* a, double* b) {
  // nothing to zero: the identity. (Returning c = −1 here would flip a's sign while the callers,
  // which skip s = 0, leave the partner rows or columns unrotated: R and J would disagree.)
  if (*b == 0.0) return {};
  const double h = std::hypot(*a, *b);
  const Givens g{*a / h, *b / h};
  *a = h;
  *b = 0.0;
  return g;
}

void RotateColumns(const Givens& g, int n, Eigen::MatrixXd* m, int i, int j) {
  for (int k = 0; k < n; ++k) {
    const double a = (*m)(k, i);
    const double b = (*m)(k, j);
    (*m)(k, i) = g.c * a + g.s * b;
    (*m)(k, j) = -g.s * a + g.c * b;
  }
}

}  // namespace

std::string DenseQpConfig::Validate() const {
  if (!(feasibility_tolerance > 0.0 && feasibility_tolerance <= 1e-3)) {
    return "feasibility_tolerance must be in (0, 1e-3]";
  }
  if (!(dependence_tolerance > 0.0 && dependence_tolerance <= 1e-3)) {
    return "dependence_tolerance must be in (0, 1e-3]";
  }
  if (!(pivot_tolerance > 0.0 && pivot_tolerance <= 1e-3)) {
    return "pivot_tolerance must be in (0, 1e-3]";
  }
  if (max_iterations < 1) return "max_iterations must be > 0";
  return "";
}

double QpKktResidual::Max() const {
  return std::max({stationarity, primal_feasibility, dual_feasibility, complementarity});
}

QpKktResidual QpKktResiduals(const QpProblem& p, const Eigen::Ref<const Eigen::VectorXd>& x,
                             const Eigen::Ref<const Eigen::VectorXd>& mu,
                             const Eigen::Ref<const Eigen::VectorXd>& lambda) noexcept {
  QpKktResidual res;
  const Eigen::Index n = p.H.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    double g = p.H.row(i).dot(x) + p.c(i);
    for (Eigen::Index j = 0; j < p.A_eq.rows(); ++j) g -= p.A_eq(j, i) * mu(j);
    for (Eigen::Index j = 0; j < p.A_in.rows(); ++j) g -= p.A_in(j, i) * lambda(j);
    res.stationarity = std::max(res.stationarity, std::abs(g));
  }
  for (Eigen::Index j = 0; j < p.A_eq.rows(); ++j) {
    res.primal_feasibility =
        std::max(res.primal_feasibility, std::abs(p.A_eq.row(j).dot(x) - p.b_eq(j)));
  }
  for (Eigen::Index j = 0; j < p.A_in.rows(); ++j) {
    const double s = p.A_in.row(j).dot(x) - p.b_in(j);
    res.primal_feasibility = std::max(res.primal_feasibility, -s);
    res.dual_feasibility = std::max(res.dual_feasibility, -lambda(j));
    res.complementarity = std::max(res.complementarity, std::abs(lambda(j) * s));
  }
  return res;
}

DenseQpSolver::DenseQpSolver(int max_n, int max_eq, int max_in, const DenseQpConfig& config)
    : config_(config), max_n_(max_n), max_eq_(max_eq), max_in_(max_in) {
  if (max_n < 1) throw std::invalid_argument("DenseQpSolver: max_n must be >= 1");
  if (max_eq < 0) throw std::invalid_argument("DenseQpSolver: max_eq must be >= 0");
  if (max_in < 0) throw std::invalid_argument("DenseQpSolver: max_in must be >= 0");
  const std::string error = config.Validate();
  if (!error.empty()) throw std::invalid_argument("DenseQpConfig: " + error);
  L_.setZero(max_n, max_n);
  J_.setZero(max_n, max_n);
  R_.setZero(max_n, max_n);
  x_.setZero(max_n);
  d_.setZero(max_n);
  z_.setZero(max_n);
  r_.setZero(max_n);
  u_.setZero(max_n);
  active_.setZero(max_n);
  is_active_.setZero(max_in);
  mu_.setZero(max_eq);
  lambda_.setZero(max_in);
  active_in_.setZero(max_in);
}

Status DenseQpSolver::Factor(const QpProblem& p) noexcept {
  // H = L·Lᵀ from the lower triangle
  for (int j = 0; j < n_; ++j) {
    const double h_jj = p.H(j, j);
    double pivot = h_jj;
    for (int k = 0; k < j; ++k) pivot -= L_(j, k) * L_(j, k);
    if (!(h_jj > 0.0) || !(pivot > config_.pivot_tolerance * h_jj)) {
      return {StatusCode::kFailed, "H is not positive definite"};
    }
    const double l_jj = std::sqrt(pivot);
    L_(j, j) = l_jj;
    for (int i = j + 1; i < n_; ++i) {
      double sum = p.H(i, j);
      for (int k = 0; k < j; ++k) sum -= L_(i, k) * L_(j, k);
      L_(i, j) = sum / l_jj;
    }
  }
  // J = L⁻ᵀ (upper triangular), column by column from Lᵀ·J = I
  J_.topLeftCorner(n_, n_).setZero();
  for (int j = 0; j < n_; ++j) {
    J_(j, j) = 1.0 / L_(j, j);
    for (int i = j - 1; i >= 0; --i) {
      double sum = 0.0;
      for (int k = i + 1; k <= j; ++k) sum += L_(k, i) * J_(k, j);
      J_(i, j) = -sum / L_(i, i);
    }
  }
  return Status::Ok();
}

double DenseQpSolver::StepDirections(const Eigen::Ref<const Eigen::MatrixXd>& A, int row) noexcept {
  // d = Jᵀ·n with n = A.row(row)ᵀ (loops: a strided row must not become a temporary)
  auto d = d_.head(n_);
  for (int j = 0; j < n_; ++j) {
    double sum = 0.0;
    for (int i = 0; i < n_; ++i) sum += J_(i, j) * A(row, i);
    d(j) = sum;
  }
  // z = J₂·d₂: the primal step, in the null space of the active normals
  z_.head(n_).noalias() = J_.block(0, q_, n_, n_ - q_) * d.tail(n_ - q_);
  // r = R⁻¹·d₁: how the active multipliers change per unit of the new one
  for (int i = q_ - 1; i >= 0; --i) {
    double sum = d(i);
    for (int k = i + 1; k < q_; ++k) sum -= R_(i, k) * r_(k);
    r_(i) = sum / R_(i, i);
  }
  return d.tail(n_ - q_).squaredNorm();
}

bool DenseQpSolver::Dependent(double d2_squared) const noexcept {
  const double d_squared = d_.head(n_).squaredNorm();
  const double tol = config_.dependence_tolerance;
  return !(d2_squared > tol * tol * d_squared);
}

void DenseQpSolver::AddActive(int id, double u) noexcept {
  // rotate d₂ onto its first entry, carrying J's columns q.. along; J₁ and R are untouched
  for (int j = n_ - 1; j > q_; --j) {
    const Givens g = MakeGivens(&d_(j - 1), &d_(j));
    if (g.s != 0.0) RotateColumns(g, n_, &J_, j - 1, j);
  }
  for (int i = 0; i <= q_; ++i) R_(i, q_) = d_(i);
  for (int i = q_ + 1; i < n_; ++i) R_(i, q_) = 0.0;
  active_(q_) = id;
  u_(q_) = u;
  if (id >= m_eq_) is_active_(id - m_eq_) = 1;
  ++q_;
}

void DenseQpSolver::DropActive(int k) noexcept {
  const int id = active_(k);
  if (id >= m_eq_) is_active_(id - m_eq_) = 0;
  // remove column k of R; the columns after it move left and leave one subdiagonal entry each
  for (int j = k; j < q_ - 1; ++j) {
    for (int i = 0; i <= j + 1; ++i) R_(i, j) = R_(i, j + 1);
    active_(j) = active_(j + 1);
    u_(j) = u_(j + 1);
  }
  --q_;
  for (int i = 0; i < n_; ++i) R_(i, q_) = 0.0;
  // Givens on rows (j, j+1) restore the triangle; the same rotations on J's columns
  for (int j = k; j < q_; ++j) {
    const Givens g = MakeGivens(&R_(j, j), &R_(j + 1, j));
    if (g.s == 0.0) continue;
    for (int col = j + 1; col < q_; ++col) {
      const double a = R_(j, col);
      const double b = R_(j + 1, col);
      R_(j, col) = g.c * a + g.s * b;
      R_(j + 1, col) = -g.s * a + g.c * b;
    }
    RotateColumns(g, n_, &J_, j, j + 1);
  }
}

Status DenseQpSolver::Solve(const QpProblem& p, Eigen::Ref<Eigen::VectorXd> x) noexcept {
  const Eigen::Index n = p.H.rows();
  const Eigen::Index m_eq = p.A_eq.rows();
  const Eigen::Index m_in = p.A_in.rows();
  if (n < 1 || n > max_n_ || m_eq > max_eq_ || m_in > max_in_) {
    return {StatusCode::kFailed, "QP sizes exceed the solver's capacity"};
  }
  if (p.H.cols() != n || p.c.size() != n || x.size() != n || p.b_eq.size() != m_eq ||
      p.b_in.size() != m_in || (m_eq > 0 && p.A_eq.cols() != n) ||
      (m_in > 0 && p.A_in.cols() != n)) {
    return {StatusCode::kFailed, "QP sizes are inconsistent"};
  }
  if (!p.H.allFinite() || !p.c.allFinite() || !p.A_eq.allFinite() || !p.b_eq.allFinite() ||
      !p.A_in.allFinite() || !p.b_in.allFinite()) {
    return {StatusCode::kNonFiniteInput, "QP data holds NaN or inf"};
  }
  n_ = static_cast<int>(n);
  m_eq_ = static_cast<int>(m_eq);
  m_in_ = static_cast<int>(m_in);
  q_ = 0;
  iterations_ = 0;
  is_active_.head(m_in_).setZero();

  if (const Status s = Factor(p); !s.ok()) return s;

  // unconstrained minimum x = −H⁻¹·c = −J·Jᵀ·c (d_ as scratch)
  auto xs = x_.head(n_);
  const auto J = J_.topLeftCorner(n_, n_);
  d_.head(n_).noalias() = J.transpose() * p.c;
  xs.noalias() = -(J * d_.head(n_));

  const double feas_tol = config_.feasibility_tolerance;

  // equalities first: each is a full step onto its hyperplane, in either direction
  for (int e = 0; e < m_eq_; ++e) {
    ++iterations_;
    const double d2_squared = StepDirections(p.A_eq, e);
    const double s = p.A_eq.row(e).dot(xs) - p.b_eq(e);
    if (Dependent(d2_squared)) {
      if (std::abs(s) <= feas_tol) continue;  // redundant with earlier equalities
      return {StatusCode::kFailed, "equality constraints are inconsistent"};
    }
    const double t = -s / d2_squared;  // zᵀ·n = d₂ᵀ·d₂
    xs += t * z_.head(n_);
    u_.head(q_) -= t * r_.head(q_);
    AddActive(e, t);
  }

  // inequalities: add the most violated until none is
  while (true) {
    int p_in = -1;
    double s_min = -feas_tol;
    for (int i = 0; i < m_in_; ++i) {
      if (is_active_(i)) continue;
      const double s = p.A_in.row(i).dot(xs) - p.b_in(i);
      if (s < s_min) {
        s_min = s;
        p_in = i;
      }
    }
    if (p_in < 0) break;

    double u_new = 0.0;  // the multiplier of p, grown over partial steps
    while (true) {
      if (++iterations_ > config_.max_iterations) {
        return {StatusCode::kFailed, "QP iteration limit reached"};
      }
      const double d2_squared = StepDirections(p.A_in, p_in);
      // partial step: the largest t keeping every active inequality's multiplier ≥ 0
      double t1 = kInfinity;
      int k_block = -1;
      for (int k = 0; k < q_; ++k) {
        if (active_(k) < m_eq_ || !(r_(k) > 0.0)) continue;
        const double t = u_(k) / r_(k);
        if (t < t1) {
          t1 = t;
          k_block = k;
        }
      }
      // full step: the t making p active
      const bool dependent = Dependent(d2_squared);
      const double s = p.A_in.row(p_in).dot(xs) - p.b_in(p_in);
      const double t2 = dependent ? kInfinity : -s / d2_squared;
      if (t1 == kInfinity && t2 == kInfinity) {
        return {StatusCode::kFailed, "QP inequality constraints are infeasible"};
      }
      const double t = std::min(t1, t2);
      if (t2 < kInfinity) xs += t * z_.head(n_);
      u_.head(q_) -= t * r_.head(q_);
      u_new += t;
      if (t2 <= t1) {
        AddActive(m_eq_ + p_in, u_new);
        break;
      }
      DropActive(k_block);
    }
  }

  // results
  mu_.head(m_eq_).setZero();
  lambda_.head(m_in_).setZero();
  num_active_in_ = 0;
  for (int k = 0; k < q_; ++k) {
    const int id = active_(k);
    if (id < m_eq_) {
      mu_(id) = u_(k);
    } else {
      lambda_(id - m_eq_) = std::max(u_(k), 0.0);
      active_in_(num_active_in_++) = id - m_eq_;
    }
  }
  z_.head(n_).noalias() = p.H * xs;
  objective_ = 0.5 * xs.dot(z_.head(n_)) + p.c.dot(xs);

#ifndef NDEBUG
  {
    const double scale =
        1.0 + std::max({p.H.cwiseAbs().maxCoeff() * xs.cwiseAbs().maxCoeff(),
                        p.c.size() ? p.c.cwiseAbs().maxCoeff() : 0.0,
                        m_eq_ ? p.b_eq.cwiseAbs().maxCoeff() : 0.0,
                        m_in_ ? p.b_in.cwiseAbs().maxCoeff() : 0.0,
                        mu_.head(m_eq_).size() ? mu_.head(m_eq_).cwiseAbs().maxCoeff() : 0.0,
                        m_in_ ? lambda_.head(m_in_).maxCoeff() : 0.0});
    const QpKktResidual kkt = QpKktResiduals(p, xs, mu_.head(m_eq_), lambda_.head(m_in_));
    assert(kkt.Max() <= kDebugKktTolerance * scale * scale && "QP solution fails its KKT check");
    (void)kkt;
    (void)scale;
  }
#endif
  x = xs;
  return Status::Ok();
}

}  // namespace teleop
