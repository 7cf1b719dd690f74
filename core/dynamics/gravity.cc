#include "core/dynamics/gravity.h"

namespace teleop {

JointVector GravityTorques(const SerialChain& chain, const JointVector& q,
                           const Eigen::Vector3d& gravity_B) {
  ChainFrames frames;
  chain.ComputeFrames(q, &frames);
  return GravityTorques(chain, frames, gravity_B);
}

JointVector GravityTorques(const SerialChain& chain, const ChainFrames& frames,
                           const Eigen::Vector3d& gravity_B) {
  // each body's weight and where it acts
  std::array<Eigen::Vector3d, kNumArmJoints> weight, p_BC;
  for (int i = 0; i < kNumArmJoints; ++i) {
    weight[i] = chain.joint(i).mass_kg * gravity_B;
    p_BC[i] = frames.X_BJ[i] * chain.joint(i).p_JC;
  }
  // joint j holds every body it carries: minus the torque of their weights about its axis
  JointVector g;
  for (int j = 0; j < kNumArmJoints; ++j) {
    const Eigen::Vector3d z = frames.X_BJ[j].linear() * chain.joint(j).axis_J;
    const Eigen::Vector3d& o = frames.X_BJ[j].translation();
    double torque = 0.0;
    for (int i = j; i < kNumArmJoints; ++i) torque -= z.cross(p_BC[i] - o).dot(weight[i]);
    g[j] = torque;
  }
  return g;
}

}  // namespace teleop
