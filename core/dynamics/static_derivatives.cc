#include "core/dynamics/static_derivatives.h"

namespace teleop {
namespace {

Eigen::Vector3d Axis_B(const SerialChain& chain, const ChainFrames& frames, int k) {
  return frames.X_BJ[k].linear() * chain.joint(k).axis_J;
}

// K(j, k) = z_j · w_k for j ≤ k, mirrored below the diagonal: the common shape of G and K_F
Matrix6d SymmetricFromUpper(const std::array<Eigen::Vector3d, kNumArmJoints>& z,
                            const std::array<Eigen::Vector3d, kNumArmJoints>& w) {
  Matrix6d K;
  for (int k = 0; k < kNumArmJoints; ++k) {
    for (int j = 0; j <= k; ++j) {
      K(j, k) = z[j].dot(w[k]);
      K(k, j) = K(j, k);
    }
  }
  return K;
}

}  // namespace

PointJacobian3d PointJacobian(const SerialChain& chain, const ChainFrames& frames,
                              const Eigen::Vector3d& p_EP) noexcept {
  const Eigen::Vector3d p_BP = frames.X_BE * p_EP;
  PointJacobian3d J;
  for (int k = 0; k < kNumArmJoints; ++k) {
    J.col(k) = Axis_B(chain, frames, k).cross(p_BP - frames.X_BJ[k].translation());
  }
  return J;
}

PointJacobian3d PointJacobian(const SerialChain& chain, const JointVector& q,
                              const Eigen::Vector3d& p_EP) noexcept {
  ChainFrames frames;
  chain.ComputeFrames(q, &frames);
  return PointJacobian(chain, frames, p_EP);
}

JointVector ContactTorques(const SerialChain& chain, const ChainFrames& frames,
                           const Eigen::Vector3d& p_EP, const Eigen::Vector3d& F_B) noexcept {
  return PointJacobian(chain, frames, p_EP).transpose() * F_B;
}

JointVector ContactTorques(const SerialChain& chain, const JointVector& q,
                           const Eigen::Vector3d& p_EP, const Eigen::Vector3d& F_B) noexcept {
  ChainFrames frames;
  chain.ComputeFrames(q, &frames);
  return ContactTorques(chain, frames, p_EP, F_B);
}

Matrix6d ContactForceJacobian(const SerialChain& chain, const ChainFrames& frames,
                              const Eigen::Vector3d& p_EP, const Eigen::Vector3d& F_B) noexcept {
  // F·(z_j × J_v,k) = z_j·(J_v,k × F): one vector per column k, dotted with each axis j ≤ k
  const Eigen::Vector3d p_BP = frames.X_BE * p_EP;
  std::array<Eigen::Vector3d, kNumArmJoints> z, w;
  for (int k = 0; k < kNumArmJoints; ++k) {
    z[k] = Axis_B(chain, frames, k);
    w[k] = z[k].cross(p_BP - frames.X_BJ[k].translation()).cross(F_B);
  }
  return SymmetricFromUpper(z, w);
}

Matrix6d ContactForceJacobian(const SerialChain& chain, const JointVector& q,
                              const Eigen::Vector3d& p_EP, const Eigen::Vector3d& F_B) noexcept {
  ChainFrames frames;
  chain.ComputeFrames(q, &frames);
  return ContactForceJacobian(chain, frames, p_EP, F_B);
}

Matrix6d GravityJacobian(const SerialChain& chain, const ChainFrames& frames,
                         const Eigen::Vector3d& gravity_B) noexcept {
  // every support force F_b = −m_b·g⃗ is parallel, so the bodies joint k carries sum into one
  // mass moment about its origin: s_k = Σ_{b ≥ k} m_b·(c_b − o_k), and
  // G(j, k) = z_j·((z_k × s_k) × (−g⃗)) for j ≤ k
  std::array<Eigen::Vector3d, kNumArmJoints> z, w;
  double mass_kg = 0.0;
  Eigen::Vector3d moment_kg_m = Eigen::Vector3d::Zero();  // Σ m_b·c_b, in B
  for (int k = kNumArmJoints - 1; k >= 0; --k) {
    const RevoluteJoint& joint = chain.joint(k);
    mass_kg += joint.mass_kg;
    moment_kg_m += joint.mass_kg * (frames.X_BJ[k] * joint.p_JC);
    const Eigen::Vector3d s = moment_kg_m - mass_kg * frames.X_BJ[k].translation();
    z[k] = Axis_B(chain, frames, k);
    w[k] = gravity_B.cross(z[k].cross(s));
  }
  return SymmetricFromUpper(z, w);
}

Matrix6d GravityJacobian(const SerialChain& chain, const JointVector& q,
                         const Eigen::Vector3d& gravity_B) noexcept {
  ChainFrames frames;
  chain.ComputeFrames(q, &frames);
  return GravityJacobian(chain, frames, gravity_B);
}

}  // namespace teleop
