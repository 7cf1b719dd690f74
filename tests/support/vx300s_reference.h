#pragma once
/// The ViperX 300s chain and test vectors as published: the joint table of Interbotix's
/// vx300s.urdf.xacro (interbotix_xsarm_descriptions), and FK vectors computed with MuJoCo 2.2.2 on
/// MuJoCo Menagerie's trossen_vx300s model and with an independent product-of-exponentials model
/// (Interbotix's M and Slist, interbotix_xs_modules mr_descriptions.py), which agree to 5e-10 m.
/// Tests compare the shipped models and our kinematics against these numbers, never against
/// themselves.

#include <array>
#include <cmath>
#include <random>

#include "core/kinematics/serial_chain.h"

namespace teleop::testing {

/// The chain base_link -> ee_gripper_link built from the published joint table.
inline SerialChain Vx300sReferenceChain() {
  const double kPi = M_PI;
  auto joint = [](const char* name, Eigen::Vector3d p, Eigen::Vector3d axis, double lo, double hi,
                  double effort) {
    RevoluteJoint j;
    j.name = name;
    j.X_PJ = Eigen::Isometry3d::Identity();
    j.X_PJ.translation() = p;
    j.axis_J = axis;
    j.lower_rad = lo;
    j.upper_rad = hi;
    j.velocity_limit_rad_per_s = M_PI;
    j.effort_limit_n_m = effort;
    return j;
  };
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  std::array<RevoluteJoint, kNumArmJoints> joints = {
      joint("waist", {0, 0, 0.079}, z, -kPi + 1e-5, kPi - 1e-5, 10),
      joint("shoulder", {0, 0, 0.04805}, y, -106 * kPi / 180, 72 * kPi / 180, 20),
      joint("elbow", {0.05955, 0, 0.3}, y, -101 * kPi / 180, 92 * kPi / 180, 15),
      joint("forearm_roll", {0.2, 0, 0}, x, -kPi + 1e-5, kPi - 1e-5, 2),
      joint("wrist_angle", {0.1, 0, 0}, y, -107 * kPi / 180, 128 * kPi / 180, 5),
      joint("wrist_rotate", {0.069744, 0, 0}, x, -kPi + 1e-5, kPi - 1e-5, 1),
  };
  // gripper_link -> ee_gripper_link: 0.042825 + 0.025875 + 0.0385 along x
  Eigen::Isometry3d X_LE = Eigen::Isometry3d::Identity();
  X_LE.translation() = Eigen::Vector3d(0.1072, 0, 0);
  return SerialChain(joints, X_LE, "base_link", "ee_gripper_link");
}

struct FkReference {
  const char* name;
  std::array<double, 6> q;
  Eigen::Vector3d p_BE;     ///< ee_gripper_link in base_link [m]
  Eigen::Quaterniond R_BE;  ///< (w, x, y, z), w ≥ 0
};

/// The five cases computed as above (positions to 9 decimals, quaternions to 6).
inline std::array<FkReference, 5> Vx300sFkReferences() {
  return {{
      {"home", {0, 0, 0, 0, 0, 0}, {0.536494000, 0, 0.427050000}, {1, 0, 0, 0}},
      {"sleep",
       {0, -1.85, 1.55, 0, 0.8, 0},
       {0.137089955, 0, 0.105441454},
       {0.968912, 0, 0.247404, 0}},
      {"menagerie_home",
       {0, -0.96, 1.16, 0, -0.3, 0},
       {0.258475635, 0, 0.305952979},
       {0.998750, 0, -0.049979, 0}},
      {"waist_only",
       {0.5, 0, 0, 0, 0, 0},
       {0.470817779, 0.257208925, 0.427050000},
       {0.968912, 0, 0, 0.247404}},
      {"tool_down",
       {0, 0, 0, 0, 1.5707963267948966, 0},
       {0.359550000, 0, 0.250106000},
       {0.707107, 0, 0.707107, 0}},
  }};
}

/// Seeded uniform configurations within the chain's limits.
class RandomConfigurations {
 public:
  RandomConfigurations(const SerialChain& chain, unsigned seed) : chain_(chain), rng_(seed) {}
  JointVector Next() {
    JointVector q;
    for (int i = 0; i < kNumArmJoints; ++i) {
      std::uniform_real_distribution<double> u(chain_.joint(i).lower_rad,
                                               chain_.joint(i).upper_rad);
      q[i] = u(rng_);
    }
    return q;
  }

 private:
  const SerialChain& chain_;
  std::mt19937_64 rng_;
};

/// Rotation angle between two orientations [rad].
inline double AngleBetween(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb) {
  return Eigen::AngleAxisd(Ra.transpose() * Rb).angle();
}

}  // namespace teleop::testing
