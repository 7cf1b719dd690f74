#include "core/kinematics/serial_chain.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace teleop {
namespace {

constexpr double kUnitTolerance = 1e-12;

// R ← R·Rot(axis, θ) for a principal axis, done as column operations (no 3×3 product).
void RotateAboutX(double c, double s, Eigen::Matrix3d* R) {
  const Eigen::Vector3d c1 = R->col(1);
  R->col(1) = c * c1 + s * R->col(2);
  R->col(2) = -s * c1 + c * R->col(2);
}
void RotateAboutY(double c, double s, Eigen::Matrix3d* R) {
  const Eigen::Vector3d c0 = R->col(0);
  R->col(0) = c * c0 - s * R->col(2);
  R->col(2) = s * c0 + c * R->col(2);
}
void RotateAboutZ(double c, double s, Eigen::Matrix3d* R) {
  const Eigen::Vector3d c0 = R->col(0);
  R->col(0) = c * c0 + s * R->col(1);
  R->col(1) = -s * c0 + c * R->col(1);
}

}  // namespace

SerialChain::SerialChain(std::array<RevoluteJoint, kNumArmJoints> joints,
                         const Eigen::Isometry3d& X_LE, std::string base_frame,
                         std::string tip_frame)
    : joints_(std::move(joints)),
      X_LE_(X_LE),
      base_frame_(std::move(base_frame)),
      tip_frame_(std::move(tip_frame)) {
  for (int i = 0; i < kNumArmJoints; ++i) {
    const RevoluteJoint& j = joints_[i];
    if (std::abs(j.axis_J.norm() - 1.0) > kUnitTolerance) {
      throw std::invalid_argument("joint '" + j.name + "': axis is not a unit vector");
    }
    if (!(j.lower_rad <= j.upper_rad)) {
      throw std::invalid_argument("joint '" + j.name + "': lower limit above upper limit");
    }
    // principal axes get the cheap column-rotation path
    const Eigen::Vector3d& a = j.axis_J;
    if (a == Eigen::Vector3d::UnitX()) {
      axis_kind_[i] = AxisKind::kX;
    } else if (a == Eigen::Vector3d::UnitY()) {
      axis_kind_[i] = AxisKind::kY;
    } else if (a == Eigen::Vector3d::UnitZ()) {
      axis_kind_[i] = AxisKind::kZ;
    } else {
      axis_kind_[i] = AxisKind::kGeneral;
    }
    offset_rotation_is_identity_[i] = j.X_PJ.linear() == Eigen::Matrix3d::Identity();
    lower_rad_[i] = j.lower_rad;
    upper_rad_[i] = j.upper_rad;
    velocity_limit_rad_per_s_[i] = j.velocity_limit_rad_per_s;
    effort_limit_n_m_[i] = j.effort_limit_n_m;
  }
}

void SerialChain::ComputeFrames(const JointVector& q, ChainFrames* frames) const {
  // walk base to tip: X_BJi = X_BJ(i-1) · X_PJi · Rot(axis_i, q_i)
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < kNumArmJoints; ++i) {
    const RevoluteJoint& j = joints_[i];
    p += R * j.X_PJ.translation();
    if (!offset_rotation_is_identity_[i]) R = R * j.X_PJ.linear();
    const double c = std::cos(q[i]);
    const double s = std::sin(q[i]);
    switch (axis_kind_[i]) {
      case AxisKind::kX:
        RotateAboutX(c, s, &R);
        break;
      case AxisKind::kY:
        RotateAboutY(c, s, &R);
        break;
      case AxisKind::kZ:
        RotateAboutZ(c, s, &R);
        break;
      case AxisKind::kGeneral:
        R = R * Eigen::AngleAxisd(q[i], j.axis_J).toRotationMatrix();
        break;
    }
    frames->X_BJ[i].linear() = R;
    frames->X_BJ[i].translation() = p;
    frames->X_BJ[i].makeAffine();
  }
  // the tip is welded to the last joint's body
  frames->X_BE.linear().noalias() = R * X_LE_.linear();
  frames->X_BE.translation() = p + R * X_LE_.translation();
  frames->X_BE.makeAffine();
}

Eigen::Isometry3d SerialChain::Forward(const JointVector& q) const {
  ChainFrames frames;
  ComputeFrames(q, &frames);
  return frames.X_BE;
}

Jacobian6d SerialChain::Jacobian(const ChainFrames& frames) const {
  const Eigen::Vector3d p_BE = frames.X_BE.translation();
  // column i: [z_i × (p_BE − o_i); z_i] with z_i the joint axis and o_i a point on it, in B
  Jacobian6d J;
  for (int i = 0; i < kNumArmJoints; ++i) {
    const Eigen::Vector3d z = frames.X_BJ[i].linear() * joints_[i].axis_J;
    const Eigen::Vector3d r = p_BE - frames.X_BJ[i].translation();
    J.block<3, 1>(0, i) = z.cross(r);
    J.block<3, 1>(3, i) = z;
  }
  return J;
}

void SerialChain::ForwardAndJacobian(const JointVector& q, Eigen::Isometry3d* X_BE,
                                     Jacobian6d* J) const {
  ChainFrames frames;
  ComputeFrames(q, &frames);
  *J = Jacobian(frames);
  *X_BE = frames.X_BE;
}

Jacobian6d SerialChain::Jacobian(const JointVector& q) const {
  Eigen::Isometry3d X_BE;
  Jacobian6d J;
  ForwardAndJacobian(q, &X_BE, &J);
  return J;
}

bool SerialChain::WithinLimits(const JointVector& q) const {
  // written so that NaN is outside
  return ((q.array() >= lower_rad_.array()) && (q.array() <= upper_rad_.array())).all();
}

}  // namespace teleop
