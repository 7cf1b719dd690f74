#include "core/ik/rotation_log.h"

#include <cmath>

namespace teleop {

Eigen::Vector3d RotationLog(const Eigen::Matrix3d& R) noexcept {
  // skew part: l = 2·sin θ·a;  trace: tr R = 1 + 2·cos θ
  const Eigen::Vector3d l(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const double sin_theta = 0.5 * l.norm();
  const double cos_theta = 0.5 * (R.trace() - 1.0);
  const double theta = std::atan2(sin_theta, cos_theta);

  if (cos_theta < 0.0) {
    // beyond π/2 the skew part loses the axis to cancellation; the symmetric part
    // (R + Rᵀ)/2 − cos θ·I = (1 − cos θ)·a·aᵀ keeps it, and l only decides the sign
    Eigen::Matrix3d B = 0.5 * (R + R.transpose());
    B.diagonal().array() -= cos_theta;
    int k = 0;
    B.diagonal().maxCoeff(&k);
    const double scale = B(k, k) * (1.0 - cos_theta);
    if (scale > 0.0) {
      Eigen::Vector3d axis = B.col(k) / std::sqrt(scale);
      axis.normalize();
      if (axis.dot(l) < 0.0) axis = -axis;
      return theta * axis;
    }
  }
  // θ/sin θ → 1 at the identity, where l = 0 gives the zero vector
  if (sin_theta > 0.0) return (0.5 * theta / sin_theta) * l;
  return Eigen::Vector3d::Zero();
}

}  // namespace teleop
