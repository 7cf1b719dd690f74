#pragma once
/// `teleop fk Q1 … Q6`: the pose of ee_gripper_link in base_link.

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace teleop::app {

struct FkOptions {
  std::vector<double> q_rad;  ///< waist, shoulder, elbow, forearm_roll, wrist_angle, wrist_rotate
  std::string urdf_path;      ///< the URDF the chain is built from (default: the shipped one)
  std::string model_path;     ///< if set, FK is computed by MuJoCo on this MJCF instead
};

/// Declares the subcommand and its flags on `root`, storing values into `options`.
CLI::App* AddFkCommand(CLI::App* root, FkOptions* options);

/// Prints one line `x y z qw qx qy qz` (m; unit quaternion with qw ≥ 0). Returns an ExitCode.
int RunFk(const FkOptions& options, std::ostream& out, std::ostream& err);

}  // namespace teleop::app
