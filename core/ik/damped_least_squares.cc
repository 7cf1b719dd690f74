#include "core/ik/damped_least_squares.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

namespace teleop {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

template <int N>
using Vector = Eigen::Matrix<double, N, 1>;
template <int N>
using SquareMatrix = Eigen::Matrix<double, N, N>;

// G = Q·T·Qᵀ: T symmetric tridiagonal with diagonal d and off-diagonal e (e[i] couples rows i and
// i+1; e[N−1] = 0), Q = H₀·H₁·…·H_{N−3} with reflections Hₖ = I − βₖ·uₖ·uₖᵀ (βₖ = 0: none).
template <int N>
struct Tridiagonal {
  Vector<N> d;
  Vector<N> e;
  SquareMatrix<N> u;  // column k holds uₖ, zero in rows 0..k
  Vector<N> beta;

  void ApplyQTranspose(Vector<N>* x) const {
    for (int k = 0; k < N - 2; ++k) *x -= (beta(k) * u.col(k).dot(*x)) * u.col(k);
  }
  void ApplyQ(Vector<N>* x) const {
    for (int k = N - 3; k >= 0; --k) *x -= (beta(k) * u.col(k).dot(*x)) * u.col(k);
  }
};

template <int N>
void Tridiagonalize(SquareMatrix<N> a, Tridiagonal<N>* t) {
  for (int k = 0; k < N - 2; ++k) {
    // reflect the column below the diagonal, x = a(k+1.., k), onto (α, 0, …, 0) with
    // u = x − α·e₁ and β = 2/‖u‖² = 1/(‖x‖·(‖x‖ + |x₀|))
    double below = 0.0;
    for (int i = k + 2; i < N; ++i) below += a(i, k) * a(i, k);
    if (below == 0.0) {  // this column is tridiagonal already
      t->u.col(k).setZero();
      t->beta(k) = 0.0;
      continue;
    }
    const double x0 = a(k + 1, k);
    const double norm = std::sqrt(x0 * x0 + below);
    const double alpha = x0 >= 0.0 ? -norm : norm;
    Vector<N> u = Vector<N>::Zero();
    u(k + 1) = x0 - alpha;
    for (int i = k + 2; i < N; ++i) u(i) = a(i, k);
    const double beta = 1.0 / (norm * (norm + std::abs(x0)));
    // the trailing block S = a(k+1.., k+1..) becomes H·S·H = S − u·wᵀ − w·uᵀ with p = β·S·u and
    // w = p − (β/2)·(uᵀp)·u; the column k becomes (α, 0, …, 0)
    Vector<N> w = Vector<N>::Zero();
    double half_k = 0.0;
    for (int i = k + 1; i < N; ++i) {
      double sum = 0.0;
      for (int j = k + 1; j < N; ++j) sum += a(i, j) * u(j);
      w(i) = beta * sum;
      half_k += u(i) * w(i);
    }
    half_k *= 0.5 * beta;
    for (int i = k + 1; i < N; ++i) w(i) -= half_k * u(i);
    for (int j = k + 1; j < N; ++j) {
      for (int i = j; i < N; ++i) {
        a(i, j) -= u(i) * w(j) + w(i) * u(j);
        a(j, i) = a(i, j);
      }
    }
    a(k + 1, k) = alpha;
    t->u.col(k) = u;
    t->beta(k) = beta;
  }
  t->d = a.diagonal();
  for (int i = 0; i < N - 1; ++i) t->e(i) = a(i + 1, i);
  t->e(N - 1) = 0.0;
}

// p(μ) = det(T − μI) and its first two derivatives, by the three-term recurrence of the leading
// minors.
template <int N>
void CharacteristicPolynomial(const Tridiagonal<N>& t, double mu, double* p, double* dp,
                              double* ddp) {
  double p_prev = 1.0, dp_prev = 0.0, ddp_prev = 0.0;
  double p_cur = t.d(0) - mu, dp_cur = -1.0, ddp_cur = 0.0;
  for (int i = 1; i < N; ++i) {
    const double e2 = t.e(i - 1) * t.e(i - 1);
    const double a = t.d(i) - mu;
    const double p_next = a * p_cur - e2 * p_prev;
    const double dp_next = -p_cur + a * dp_cur - e2 * dp_prev;
    const double ddp_next = -2.0 * dp_cur + a * ddp_cur - e2 * ddp_prev;
    p_prev = p_cur;
    dp_prev = dp_cur;
    ddp_prev = ddp_cur;
    p_cur = p_next;
    dp_cur = dp_next;
    ddp_cur = ddp_next;
  }
  *p = p_cur;
  *dp = dp_cur;
  *ddp = ddp_cur;
}

// The smallest eigenvalue of the positive semi-definite T, and det T, by Laguerre's method: on a
// polynomial whose roots are all real, started left of the smallest root, it rises monotonically
// onto that root, cubically near it. G ⪰ 0 makes μ = 0 such a start unless λ_min is zero to
// working precision. The eigenvalues of G are only defined to about ε·tr G, so steps below that
// end the search.
template <int N>
double SmallestEigenvalue(const Tridiagonal<N>& t, double* det) {
  double p = 0.0, dp = 0.0, ddp = 0.0;
  CharacteristicPolynomial(t, 0.0, &p, &dp, &ddp);
  *det = p;
  if (!(p > 0.0 && dp < 0.0)) return 0.0;
  const double resolution = kEpsilon * t.d.sum();
  double mu = 0.0;
  for (int iteration = 0; iteration < 100; ++iteration) {
    // g = p′/p = −Σ 1/(λᵢ − μ) < 0 and h = g² − p″/p = Σ 1/(λᵢ − μ)²
    const double g = dp / p;
    const double h = g * g - ddp / p;
    const double spread = std::sqrt(std::max((N - 1) * (N * h - g * g), 0.0));
    const double step = N / (spread - g);
    mu += step;
    if (!(step > 2.0 * kEpsilon * mu + resolution)) break;
    CharacteristicPolynomial(t, mu, &p, &dp, &ddp);
    if (!(p > 0.0 && dp < 0.0)) break;  // on the root within rounding
  }
  return mu;
}

// The number of eigenvalues of T below x (Sturm count from the pivots of T − x·I).
template <int N>
int CountEigenvaluesBelow(const Tridiagonal<N>& t, double x) {
  int count = 0;
  double pivot = 1.0;
  for (int i = 0; i < N; ++i) {
    pivot = t.d(i) - x - (i > 0 ? t.e(i - 1) * t.e(i - 1) / pivot : 0.0);
    if (pivot == 0.0) pivot = -std::numeric_limits<double>::min();
    if (pivot < 0.0) ++count;
  }
  return count;
}

// x ← (T + shift·I)⁻¹·x for a positive definite T + shift·I (LDLᵀ without pivoting, stable there);
// false if a pivot is not positive.
template <int N>
bool SolveShifted(const Tridiagonal<N>& t, double shift, Vector<N>* x) {
  Vector<N> c;  // c[i] = e[i]/pivot[i], the multipliers of the forward sweep
  for (int i = 0; i < N; ++i) {
    const double coupling = i > 0 ? t.e(i - 1) : 0.0;
    const double pivot = t.d(i) + shift - (i > 0 ? coupling * c(i - 1) : 0.0);
    if (!(pivot > 0.0)) return false;
    (*x)(i) = ((*x)(i) - (i > 0 ? coupling * (*x)(i - 1) : 0.0)) / pivot;
    c(i) = t.e(i) / pivot;
  }
  for (int i = N - 2; i >= 0; --i) (*x)(i) -= c(i) * (*x)(i + 1);
  return true;
}

// The unit eigenvector of T for its smallest eigenvalue mu, isolated from the others (the next
// one is at least ε² here), by inverse iteration with a shift just below mu: each solve shrinks
// the other components relative to it by 1e-10·tr T/(λ₂ − mu).
template <int N>
bool SmallestEigenvector(const Tridiagonal<N>& t, double mu, Vector<N>* z) {
  const double shift = 1e-10 * t.d.sum() - mu;  // T + shift·I is positive definite
  // a start vector with a component along any eigenvector of a generic T
  for (int i = 0; i < N; ++i) (*z)(i) = 1.0 + 0.1 * i;
  for (int iteration = 0; iteration < 3; ++iteration) {
    if (!SolveShifted(t, shift, z)) return false;
  }
  z->normalize();
  return z->allFinite();
}

// x ← M⁻¹·x for a symmetric positive definite M (LDLᵀ without pivoting); false if a pivot is not
// positive.
template <int N>
bool SolveSymmetricPositiveDefinite(SquareMatrix<N> M, Vector<N>* x) {
  // M's lower triangle becomes L (unit diagonal implied) and its diagonal D
  for (int j = 0; j < N; ++j) {
    for (int k = 0; k < j; ++k) M(j, j) -= M(j, k) * M(j, k) * M(k, k);
    if (!(M(j, j) > 0.0)) return false;
    const double inverse = 1.0 / M(j, j);
    for (int i = j + 1; i < N; ++i) {
      for (int k = 0; k < j; ++k) M(i, j) -= M(i, k) * M(j, k) * M(k, k);
      M(i, j) *= inverse;
    }
  }
  for (int i = 0; i < N; ++i) {
    for (int k = 0; k < i; ++k) (*x)(i) -= M(i, k) * (*x)(k);
  }
  for (int i = 0; i < N; ++i) (*x)(i) /= M(i, i);
  for (int i = N - 1; i >= 0; --i) {
    for (int k = i + 1; k < N; ++k) (*x)(i) -= M(k, i) * (*x)(k);
  }
  return true;
}

}  // namespace

template <int R>
bool DampedLeastSquares(const Eigen::Matrix<double, R, kNumArmJoints>& A,
                        const Eigen::Matrix<double, R, 1>& b, const DampingSchedule& schedule,
                        JointVector* qdot, DampedLeastSquaresInfo* info) noexcept {
  SquareMatrix<R> G;
  G.noalias() = A * A.transpose();
  Tridiagonal<R> t;
  Tridiagonalize<R>(G, &t);
  double det = 0.0;
  const double sigma_min_squared = SmallestEigenvalue(t, &det);
  const double eps_squared = schedule.sigma_threshold * schedule.sigma_threshold;

  DampedLeastSquaresInfo found;
  found.sigma_min = std::sqrt(sigma_min_squared);
  found.manipulability = std::sqrt(std::max(det, 0.0));

  // y = (AAᵀ + damping)⁻¹·b, then q̇ = Aᵀ·y: the λ-term sits where σ² does, so tiny σ never
  // divide anything
  Vector<R> y = b;
  double lambda_squared = 0.0;
  if (sigma_min_squared < eps_squared) {
    lambda_squared =
        (1.0 - sigma_min_squared / eps_squared) * schedule.max_damping * schedule.max_damping;
  }
  int num_below = 0;
  if (lambda_squared > 0.0 && schedule.scope == DampingScope::kBelowThreshold) {
    num_below = CountEigenvaluesBelow(t, eps_squared);
    if (num_below == 0) lambda_squared = 0.0;  // σ_min at ε to within rounding
  }

  if (num_below == 0) {
    // the same λ² on every σᵢ² (or none): one tridiagonal solve in the Householder basis
    t.ApplyQTranspose(&y);
    if (!SolveShifted(t, lambda_squared, &y)) return false;
    t.ApplyQ(&y);
    found.num_damped = lambda_squared > 0.0 ? R : 0;
  } else if (num_below == 1) {
    // λ² on the one eigenvector w of G below ε²: (G + λ²·w·wᵀ)·y = b
    Vector<R> z;
    if (!SmallestEigenvector(t, sigma_min_squared, &z)) return false;
    t.ApplyQ(&z);
    SquareMatrix<R> M = G;
    M.noalias() += lambda_squared * z * z.transpose();
    if (!SolveSymmetricPositiveDefinite(M, &y)) return false;
    found.num_damped = 1;
  } else {
    // two or more below ε²: diagonalise T and damp each of them
    Eigen::SelfAdjointEigenSolver<SquareMatrix<R>> eigen;
    const Vector<R - 1> subdiagonal = t.e.template head<R - 1>();
    eigen.computeFromTridiagonal(t.d, subdiagonal, Eigen::ComputeEigenvectors);
    if (eigen.info() != Eigen::Success) return false;
    t.ApplyQTranspose(&y);
    Vector<R> coefficients = eigen.eigenvectors().transpose() * y;
    found.num_damped = 0;
    for (int i = 0; i < R; ++i) {
      const double mu = eigen.eigenvalues()(i);
      const bool damped = mu < eps_squared;
      const double denominator = damped ? mu + lambda_squared : mu;
      if (!(denominator > 0.0)) return false;
      coefficients(i) /= denominator;
      if (damped) ++found.num_damped;
    }
    y = eigen.eigenvectors() * coefficients;
    t.ApplyQ(&y);
  }

  found.damping = std::sqrt(lambda_squared);
  qdot->noalias() = A.transpose() * y;
  *info = found;
  return true;
}

template bool DampedLeastSquares<3>(const Eigen::Matrix<double, 3, kNumArmJoints>&,
                                    const Eigen::Matrix<double, 3, 1>&, const DampingSchedule&,
                                    JointVector*, DampedLeastSquaresInfo*) noexcept;
template bool DampedLeastSquares<6>(const Eigen::Matrix<double, 6, kNumArmJoints>&,
                                    const Eigen::Matrix<double, 6, 1>&, const DampingSchedule&,
                                    JointVector*, DampedLeastSquaresInfo*) noexcept;

}  // namespace teleop
