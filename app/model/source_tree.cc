#include "app/model/source_tree.h"

namespace teleop::app {

std::string SourceTreeRoot() { return TELEOP_SOURCE_DIR; }
std::string DefaultUrdfPath() { return SourceTreeRoot() + "/models/vx300s/vx300s.urdf"; }
std::string DefaultSceneModelPath() { return SourceTreeRoot() + "/models/scene_box.xml"; }

}  // namespace teleop::app
