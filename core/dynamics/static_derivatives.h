#pragma once
/// Static-equilibrium terms of a SerialChain and their derivatives in q, the linearisation SEIKO
/// needs (Rouxel, Ivaldi & Mouret, IEEE RA-L 2024, eq. 2 and supplementary eqs. 19–21): the
/// translational Jacobian J_p of a point P fixed in the tip body, the contact torques J_pᵀF, the
/// gravity Jacobian G = ∂g/∂q and the contact stiffness K_F = ∂(J_pᵀF)/∂q.
///
/// Conventions:
///   - Sign: M·q̈ + c + g(q) = τ + J_pᵀF, with F the world-fixed force applied ON the robot at P
///     (for the box contact F = R_c·λ, the force the box exerts on the arm). g is the torque
///     that holds the chain (core/dynamics/gravity.h); J_pᵀF is the torque F produces.
///   - The contact point is given as p_EP: the position of P in the tip frame E (SerialChain's
///     tip, ee_gripper_link for the ViperX), so p_EP = 0 is the tip origin and the point MuJoCo's
///     ee_gripper site marks. F and all results are expressed in the base frame B.
///   - Rows and columns of G and K_F are joints, base to tip: G(j, k) = ∂g_j/∂q_k.
///
/// Analytic formulas (the manipulator-Hessian identity H_v,jk = J_ω,a × J_v,b of Haviland &
/// Corke, "Manipulator Differential Kinematics, Part II", IEEE RAM 2023, applied to F·p(q)), with
/// z_k, o_k the axis and origin of joint k in B:
///   J_v,k(p)  = z_k × (p − o_k)
///   K_F(j, k) = F · (z_a × J_v,b(p)),  a = min(j, k), b = max(j, k)
///   G         = Σ_bodies K_{F_b}(c_b),  F_b = −m_b·g⃗ (the support force that cancels the weight)
/// Both are symmetric: K_F is the Hessian of F·p(q), G the Hessian of the potential energy.
///
/// Every function is allocation-free and noexcept, hence real-time safe. They are pure maps:
/// non-finite input yields non-finite output, and the caller (the stateful RT stage) rejects it.
/// The overloads taking ChainFrames reuse one FK pass (SerialChain::ComputeFrames) at q.

#include "core/dynamics/gravity.h"
#include "core/kinematics/serial_chain.h"

namespace teleop {

/// Translational Jacobian of a point: rows x, y, z in B, one column per joint [m/rad].
using PointJacobian3d = Eigen::Matrix<double, 3, kNumArmJoints>;

/// J_p(q): ṗ_BP = J_p·q̇ for the point P at p_EP [m] in the tip frame E.
PointJacobian3d PointJacobian(const SerialChain& chain, const JointVector& q,
                              const Eigen::Vector3d& p_EP) noexcept;
PointJacobian3d PointJacobian(const SerialChain& chain, const ChainFrames& frames,
                              const Eigen::Vector3d& p_EP) noexcept;

/// J_pᵀF [N·m]: the joint torques of the force F_B [N] (in B) applied at p_EP (in E).
JointVector ContactTorques(const SerialChain& chain, const JointVector& q,
                           const Eigen::Vector3d& p_EP, const Eigen::Vector3d& F_B) noexcept;
JointVector ContactTorques(const SerialChain& chain, const ChainFrames& frames,
                           const Eigen::Vector3d& p_EP, const Eigen::Vector3d& F_B) noexcept;

/// K_F(q) = ∂(J_pᵀF)/∂q [N·m/rad] for the world-fixed force F_B at the tip-fixed point p_EP.
Matrix6d ContactForceJacobian(const SerialChain& chain, const JointVector& q,
                              const Eigen::Vector3d& p_EP, const Eigen::Vector3d& F_B) noexcept;
Matrix6d ContactForceJacobian(const SerialChain& chain, const ChainFrames& frames,
                              const Eigen::Vector3d& p_EP, const Eigen::Vector3d& F_B) noexcept;

/// G(q) = ∂g/∂q [N·m/rad] of GravityTorques for the gravity vector `gravity_B` [m/s²] in B.
Matrix6d GravityJacobian(const SerialChain& chain, const JointVector& q,
                         const Eigen::Vector3d& gravity_B = kGravity_B) noexcept;
Matrix6d GravityJacobian(const SerialChain& chain, const ChainFrames& frames,
                         const Eigen::Vector3d& gravity_B = kGravity_B) noexcept;

}  // namespace teleop
