#pragma once
/// `teleop seiko`: one static SEIKO problem from the command line — the gripper (tool down)
/// pressing a horizontal surface at a contact point with a given normal force. SEIKO first brings
/// the tool to the point in free mode, then holds it there while the force ramps to the target,
/// and prints the joint configuration q, the joint torques τ and the contact force λ.

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace teleop::app {

struct SeikoOptions {
  std::vector<double> contact_m{0.40, 0.0, 0.10};  ///< the contact point in base_link [m]
  double force_n{5.0};                             ///< target normal force [N]
  std::string urdf_path;                           ///< default: the shipped URDF
};

CLI::App* AddSeikoCommand(CLI::App* root, SeikoOptions* options);

/// Prints `q`, `tau`, `lambda` and `residual` lines. Returns an ExitCode (1 if SEIKO cannot
/// reach the point or the force within the limits).
int RunSeiko(const SeikoOptions& options, std::ostream& out, std::ostream& err);

}  // namespace teleop::app
