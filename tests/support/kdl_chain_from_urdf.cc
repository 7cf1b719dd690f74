#include "tests/support/kdl_chain_from_urdf.h"

#include <urdf_parser/urdf_parser.h>

#include <stdexcept>
#include <vector>

namespace teleop::testing {
namespace {

KDL::Frame ToKdl(const urdf::Pose& pose) {
  return KDL::Frame(
      KDL::Rotation::Quaternion(pose.rotation.x, pose.rotation.y, pose.rotation.z, pose.rotation.w),
      KDL::Vector(pose.position.x, pose.position.y, pose.position.z));
}

}  // namespace

KDL::Chain KdlChainFromUrdf(const std::string& urdf_path, const std::string& base_link,
                            const std::string& tip_link) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(urdf_path);
  if (!model) throw std::runtime_error(urdf_path + ": cannot parse");
  std::vector<urdf::JointSharedPtr> path;
  for (urdf::LinkConstSharedPtr link = model->getLink(tip_link); link && link->name != base_link;
       link = link->getParent()) {
    path.insert(path.begin(), link->parent_joint);
  }
  // one KDL segment per URDF joint: the joint sits at the end of the parent's origin transform
  KDL::Chain chain;
  for (const urdf::JointSharedPtr& j : path) {
    const KDL::Frame origin = ToKdl(j->parent_to_joint_origin_transform);
    const KDL::Vector axis(j->axis.x, j->axis.y, j->axis.z);
    const bool revolute = j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS;
    const KDL::Joint joint =
        revolute ? KDL::Joint(j->name, origin.p, origin.M * axis, KDL::Joint::RotAxis)
                 : KDL::Joint(j->name, KDL::Joint::None);
    chain.addSegment(KDL::Segment(j->child_link_name, joint, origin));
  }
  return chain;
}

}  // namespace teleop::testing
