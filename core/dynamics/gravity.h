#pragma once
/// Gravity torques of a SerialChain: g(q), the joint torques that hold the chain still against
/// gravity — MuJoCo's qfrc_bias at zero velocity, the left-hand side of M·q̈ + c + g(q) = τ.
///
///   g_j(q) = −Σ_{i ≥ j} (z_j × (c_i − o_j)) · (m_i · g⃗)
///
/// with z_j, o_j the axis and origin of joint j, and m_i, c_i the lumped mass and centre of mass
/// moved by joint i (RevoluteJoint::mass_kg, p_JC), all in the base frame B. Allocation-free.

#include "core/kinematics/serial_chain.h"

namespace teleop {

/// Standard gravity along −Z of the base frame [m/s²].
inline const Eigen::Vector3d kGravity_B{0.0, 0.0, -9.81};

/// g(q) [N·m] for the gravity vector `gravity_B` expressed in B.
JointVector GravityTorques(const SerialChain& chain, const JointVector& q,
                           const Eigen::Vector3d& gravity_B = kGravity_B);
/// The same from frames already computed at q (SerialChain::ComputeFrames).
JointVector GravityTorques(const SerialChain& chain, const ChainFrames& frames,
                           const Eigen::Vector3d& gravity_B = kGravity_B);

}  // namespace teleop
