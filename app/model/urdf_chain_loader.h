#pragma once
/// Builds the core SerialChain from a URDF file (the only code that includes urdfdom).
///
/// The chain runs from `base_link` to `tip_link` and must contain exactly six revolute (or
/// continuous) joints; fixed joints on the path are folded into the next joint's offset (or into
/// the tip offset). Each joint's mass and centre of mass lump every link it moves rigidly, up to
/// the next joint on the path, including side branches (gripper horn, fingers at zero travel).

#include <stdexcept>
#include <string>
#include <vector>

#include "app/teleop_error.h"
#include "core/kinematics/serial_chain.h"

namespace teleop::app {

/// A URDF that cannot be read or does not describe the expected chain. The message names the
/// file and, where it applies, the link or joint.
class ModelError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

/// The child link of each of `chain`'s joints in the URDF text `urdf_text` (the frames of
/// run.mcap's /tf); a joint the URDF does not name keeps its own name.
std::vector<std::string> UrdfChildLinks(const std::string& urdf_text, const SerialChain& chain);

/// Throws ModelError.
SerialChain LoadUrdfChain(const std::string& urdf_path, const std::string& base_link = "base_link",
                          const std::string& tip_link = "ee_gripper_link");

}  // namespace teleop::app
