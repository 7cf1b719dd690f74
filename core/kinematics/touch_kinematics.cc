#include "core/kinematics/touch_kinematics.h"

#include <cmath>
#include <stdexcept>

namespace teleop {

std::string TouchKinematicsParams::Validate() const {
  if (!(upper_arm_m > 0.0 && upper_arm_m < 1.0)) return "upper_arm_m must be in (0, 1) m";
  if (!(lower_arm_m > 0.0 && lower_arm_m < 1.0)) return "lower_arm_m must be in (0, 1) m";
  return {};
}

TouchKinematics::TouchKinematics(const TouchKinematicsParams& params) : params_(params) {
  if (const std::string error = params_.Validate(); !error.empty()) {
    throw std::invalid_argument("TouchKinematicsParams: " + error);
  }
}

Eigen::Vector3d TouchKinematics::Forward(const Eigen::Vector3d& theta_rad) const {
  const double l1 = params_.upper_arm_m;
  const double l2 = params_.lower_arm_m;
  const double s1 = std::sin(theta_rad[0]), c1 = std::cos(theta_rad[0]);
  const double s2 = std::sin(theta_rad[1]), c2 = std::cos(theta_rad[1]);
  const double s3 = std::sin(theta_rad[2]), c3 = std::cos(theta_rad[2]);
  // r is the horizontal reach of the gimbal centre from the base axis
  const double r = l1 * c2 + l2 * s3;
  return {-r * s1, l1 * s2 - l2 * c3 + l2, r * c1 - l1};
}

Eigen::Matrix3d TouchKinematics::Jacobian(const Eigen::Vector3d& theta_rad) const {
  const double l1 = params_.upper_arm_m;
  const double l2 = params_.lower_arm_m;
  const double s1 = std::sin(theta_rad[0]), c1 = std::cos(theta_rad[0]);
  const double s2 = std::sin(theta_rad[1]), c2 = std::cos(theta_rad[1]);
  const double s3 = std::sin(theta_rad[2]), c3 = std::cos(theta_rad[2]);
  const double r = l1 * c2 + l2 * s3;
  Eigen::Matrix3d J;
  J << -r * c1, l1 * s2 * s1, -l2 * c3 * s1,  //
      0.0, l1 * c2, l2 * s3,                  //
      -r * s1, -l1 * s2 * c1, l2 * c3 * c1;
  return J;
}

Eigen::Vector3d TouchKinematics::MotorTorques(const Eigen::Vector3d& theta_rad,
                                              const Eigen::Vector3d& f_D) const {
  return Jacobian(theta_rad).transpose() * f_D;
}

}  // namespace teleop
