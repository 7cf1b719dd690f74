#pragma once
/// The reference implementation our kinematics is measured against: a KDL chain built from the
/// same URDF with urdfdom, independently of our own loader.

#include <kdl/chain.hpp>
#include <string>

namespace teleop::testing {

/// base_link -> ee_gripper_link of `urdf_path` as a KDL chain; throws std::runtime_error.
KDL::Chain KdlChainFromUrdf(const std::string& urdf_path,
                            const std::string& base_link = "base_link",
                            const std::string& tip_link = "ee_gripper_link");

}  // namespace teleop::testing
