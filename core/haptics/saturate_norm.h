#pragma once
/// Norm-preserving saturation of a force: the direction is kept and the length capped, the step
/// shared by the virtual coupling (virtual_coupling.h) and the passivity controller
/// (passivity_observer.h).

#include <Eigen/Core>
#include <limits>

namespace teleop {

/// Scales *v down to length max_norm if it is longer, keeping its direction; returns true if it
/// did. Requires a finite *v and max_norm > 0. Exact to rounding, and afterwards v->norm() ≤
/// max_norm holds as computed, even for vectors whose squared norm overflows. RT-safe.
inline bool SaturateNorm(double max_norm, Eigen::Vector3d* v) noexcept {
  if (v->norm() <= max_norm) return false;
  // divide by the largest component first so the norm cannot overflow
  const Eigen::Vector3d u = *v / v->cwiseAbs().maxCoeff();
  *v = u * (max_norm / u.norm());
  // rounding can leave the computed norm an ulp or two above the cap
  if (v->norm() > max_norm) *v *= 1.0 - 4.0 * std::numeric_limits<double>::epsilon();
  return true;
}

}  // namespace teleop
