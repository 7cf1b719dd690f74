#pragma once
/// Where the shipped models live. The defaults point into the source tree this binary was built
/// from, so `teleop` works from any working directory without flags.

#include <string>

namespace teleop::app {

/// Root of the source tree the binary was configured from.
std::string SourceTreeRoot();
/// models/vx300s/vx300s.urdf in the source tree.
std::string DefaultUrdfPath();
/// models/scene_box.xml in the source tree (the arm, the floor and the box).
std::string DefaultSceneModelPath();

}  // namespace teleop::app
