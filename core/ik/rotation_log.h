#pragma once
/// The logarithm of a rotation: the rotation vector θ·a (axis a, angle θ ∈ [0, π]) with
/// R = exp([θ·a]×). Orientation errors use it as e_R = RotationLog(R_target · Rᵀ), expressed in the
/// frame both rotations are measured in (the angle-axis error of Haviland & Corke, "Manipulator
/// Differential Kinematics, Part I", IEEE RAM 2023).
///
/// Accurate over the whole range: near the identity from the skew part of R, near θ = π from its
/// symmetric part (where the skew part vanishes and only gives the sign). At exactly θ = π both
/// θ·a and −θ·a are logarithms; either may be returned. Pure, allocation-free, RT-safe.

#include <Eigen/Core>

namespace teleop {

/// θ·a of the rotation matrix R [rad]. R must be a rotation (orthonormal, det +1); for any other
/// finite matrix the result is finite but meaningless.
Eigen::Vector3d RotationLog(const Eigen::Matrix3d& R) noexcept;

}  // namespace teleop
