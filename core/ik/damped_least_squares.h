#pragma once
/// Damped least squares (DLS): the joint velocity q̇ that best produces a task velocity b = A·q̇
/// for an R×6 task matrix A (R = 6: full pose; R = 3: position only), kept bounded near
/// singularities (Wampler, IEEE TSMC 16(1), 1986; Nakamura & Hanafusa, ASME JDSMC 108(3), 1986).
/// With the SVD A = Σᵢ σᵢ·uᵢ·vᵢᵀ:
///
///   q̇ = Σᵢ fᵢ·vᵢ·uᵢᵀ·b,   fᵢ = σᵢ/(σᵢ² + λᵢ²)
///
/// and the numerical-filtering schedule (Maciejewski & Klein 1988; Chiaverini et al. 1994)
///
///   λ² = (1 − (σ_min/ε)²)·λ_max²  if σ_min < ε,  else 0.
///
/// DampingScope says which singular values λ acts on:
/// - kAllSingularValues: every σᵢ gets λᵢ = λ, so q̇ = Aᵀ(AAᵀ + λ²I)⁻¹b (Wampler; Nakamura &
///   Hanafusa);
/// - kBelowThreshold: only the σᵢ < ε get λᵢ = λ and the others are inverted exactly (fᵢ = 1/σᵢ):
///   the rule of KDL's ChainIkSolverVel_wdls, whose λ_s = λ·√(1 − (σ_min/ε)²) is this λ.
///
/// How it is computed: not by an SVD (Eigen's 6×6 JacobiSVD alone costs more than KDL's whole
/// step) but from the R×R Gram matrix G = AAᵀ = Σ σᵢ²·uᵢuᵢᵀ, reduced to a tridiagonal
/// T = QᵀGQ by Householder reflections. σ_min² is the smallest eigenvalue of T, found by
/// Laguerre's method on det(T − μI) from μ = 0 (it rises monotonically onto the smallest root,
/// cubically near it); then q̇ = Aᵀ·Q·(T + λ²I)⁻¹·Qᵀ·b is one tridiagonal solve. The λ-term sits
/// where σ² does, so no small σ ever divides anything. kBelowThreshold damps only the eigenvectors
/// of G below ε²: one of them (the usual case near a single singularity) is found by inverse
/// iteration on T and enters an R×R LDLᵀ solve of (G + λ²·w·wᵀ)·y = b; two or more take a full
/// eigen-decomposition of T. Accuracy on the ViperX: q̇ within 4e-11 rad/s of the SVD formula
/// over 200,000 Jacobians including exact singularities, and within 1.3e-11 of KDL on the 1,024
/// benchmark cases; σ_min within 1e-8 (it comes from σ², so its absolute error is about
/// √(1e-16·σ_max²)), which moves λ negligibly.
///
/// Fixed-size Eigen only: allocation-free, never throws, RT-safe.

#include <cstdint>

#include "core/types.h"

namespace teleop {

enum class DampingScope : std::uint8_t {
  kAllSingularValues,  ///< λ on every σᵢ: the classic DLS, Aᵀ(AAᵀ + λ²I)⁻¹
  kBelowThreshold,     ///< λ on σᵢ < ε only (KDL ChainIkSolverVel_wdls)
};

struct DampingSchedule {
  double max_damping{0.02};      ///< λ_max (> 0), reached at σ_min = 0; units of σ
  double sigma_threshold{0.05};  ///< ε (> 0): damping starts below it; units of σ
  DampingScope scope{DampingScope::kAllSingularValues};
};

/// What one DLS solve found, for logging.
struct DampedLeastSquaresInfo {
  double sigma_min{0.0};       ///< the smallest singular value of A
  double damping{0.0};         ///< the λ applied (0 when σ_min ≥ ε)
  int num_damped{0};           ///< how many singular values λ acted on
  double manipulability{0.0};  ///< √det(AAᵀ) = Πσᵢ (Yoshikawa)
};

/// q̇ = A#·b as in the file comment, written to *qdot (untouched if a step fails: see below).
/// Requires finite A and b, schedule.max_damping > 0 and schedule.sigma_threshold > 0 (not
/// checked here: callers validate their configuration once). Returns false, leaving *qdot as it
/// was, only if the arithmetic broke down (a non-positive pivot, impossible for valid input).
template <int R>
bool DampedLeastSquares(const Eigen::Matrix<double, R, kNumArmJoints>& A,
                        const Eigen::Matrix<double, R, 1>& b, const DampingSchedule& schedule,
                        JointVector* qdot, DampedLeastSquaresInfo* info) noexcept;

extern template bool DampedLeastSquares<3>(const Eigen::Matrix<double, 3, kNumArmJoints>&,
                                           const Eigen::Matrix<double, 3, 1>&,
                                           const DampingSchedule&, JointVector*,
                                           DampedLeastSquaresInfo*) noexcept;
extern template bool DampedLeastSquares<6>(const Eigen::Matrix<double, 6, kNumArmJoints>&,
                                           const Eigen::Matrix<double, 6, 1>&,
                                           const DampingSchedule&, JointVector*,
                                           DampedLeastSquaresInfo*) noexcept;

}  // namespace teleop
