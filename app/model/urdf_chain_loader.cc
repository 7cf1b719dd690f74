#include "app/model/urdf_chain_loader.h"

#include <urdf_parser/urdf_parser.h>

#include <fstream>
#include <sstream>
#include <vector>

namespace teleop::app {
namespace {

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

bool IsRevolute(const urdf::Joint& joint) {
  return joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS;
}

// Adds the mass of `link` and of every link hanging from it (except through `stop_joint`) to the
// running sums, positions measured in the frame in which `link` sits at X_JL.
void AccumulateMass(const urdf::Link& link, const Eigen::Isometry3d& X_JL,
                    const urdf::Joint* stop_joint, double* mass, Eigen::Vector3d* moment) {
  if (link.inertial) {
    const Eigen::Vector3d p_LC = ToIsometry(link.inertial->origin).translation();
    *mass += link.inertial->mass;
    *moment += link.inertial->mass * (X_JL * p_LC);
  }
  for (const auto& child_joint : link.child_joints) {
    if (child_joint.get() == stop_joint) continue;
    const urdf::Link* child = nullptr;
    for (const auto& c : link.child_links) {
      if (c->name == child_joint->child_link_name) child = c.get();
    }
    if (child == nullptr) continue;
    // side branches are lumped at zero joint travel
    AccumulateMass(*child, X_JL * ToIsometry(child_joint->parent_to_joint_origin_transform),
                   stop_joint, mass, moment);
  }
}

}  // namespace

SerialChain LoadUrdfChain(const std::string& urdf_path, const std::string& base_link,
                          const std::string& tip_link) {
  std::ifstream file(urdf_path);
  if (!file) throw ModelError(urdf_path + ": cannot open the URDF file");
  std::stringstream text;
  text << file.rdbuf();
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text.str());
  if (!model) throw ModelError(urdf_path + ": not a valid URDF (see the parser message above)");

  const urdf::LinkConstSharedPtr tip = model->getLink(tip_link);
  if (!tip) throw ModelError(urdf_path + ": no link named '" + tip_link + "'");
  if (!model->getLink(base_link)) {
    throw ModelError(urdf_path + ": no link named '" + base_link + "'");
  }

  // walk tip -> base, collecting the joints on the path
  std::vector<const urdf::Joint*> path;
  for (urdf::LinkConstSharedPtr link = tip; link->name != base_link; link = link->getParent()) {
    if (!link->parent_joint) {
      throw ModelError(urdf_path + ": link '" + tip_link + "' does not descend from '" + base_link +
                       "'");
    }
    path.insert(path.begin(), link->parent_joint.get());
  }

  std::vector<const urdf::Joint*> moving;
  for (const urdf::Joint* j : path) {
    if (IsRevolute(*j)) {
      moving.push_back(j);
    } else if (j->type != urdf::Joint::FIXED) {
      throw ModelError(urdf_path + ": joint '" + j->name +
                       "' on the chain is neither revolute nor fixed");
    }
  }
  if (moving.size() != kNumArmJoints) {
    throw ModelError(urdf_path + ": the chain " + base_link + " -> " + tip_link + " has " +
                     std::to_string(moving.size()) + " moving joints, expected " +
                     std::to_string(kNumArmJoints));
  }

  // fold fixed offsets into the next moving joint, or into the tip offset
  std::array<RevoluteJoint, kNumArmJoints> joints;
  Eigen::Isometry3d X_pending = Eigen::Isometry3d::Identity();
  int next = 0;
  for (const urdf::Joint* j : path) {
    X_pending = X_pending * ToIsometry(j->parent_to_joint_origin_transform);
    if (!IsRevolute(*j)) continue;
    RevoluteJoint& out = joints[next++];
    out.name = j->name;
    out.X_PJ = X_pending;
    out.axis_J = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z).normalized();
    if (!j->limits) throw ModelError(urdf_path + ": joint '" + j->name + "' has no <limit>");
    const bool continuous = j->type == urdf::Joint::CONTINUOUS;
    out.lower_rad = continuous ? -M_PI : j->limits->lower;
    out.upper_rad = continuous ? M_PI : j->limits->upper;
    out.velocity_limit_rad_per_s = j->limits->velocity;
    out.effort_limit_n_m = j->limits->effort;
    X_pending = Eigen::Isometry3d::Identity();
  }
  const Eigen::Isometry3d X_LE = X_pending;

  // lump the masses moved by each joint, up to the next moving joint
  for (int i = 0; i < kNumArmJoints; ++i) {
    const urdf::Joint* stop = i + 1 < kNumArmJoints ? moving[i + 1] : nullptr;
    double mass = 0.0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    AccumulateMass(*model->getLink(moving[i]->child_link_name), Eigen::Isometry3d::Identity(), stop,
                   &mass, &moment);
    joints[i].mass_kg = mass;
    joints[i].p_JC = mass > 0.0 ? Eigen::Vector3d(moment / mass) : Eigen::Vector3d::Zero();
  }

  try {
    return SerialChain(std::move(joints), X_LE, base_link, tip_link);
  } catch (const std::invalid_argument& e) {
    throw ModelError(urdf_path + ": " + e.what());
  }
}

std::vector<std::string> UrdfChildLinks(const std::string& urdf_text, const SerialChain& chain) {
  std::vector<std::string> links;
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(urdf_text);
  for (const RevoluteJoint& j : chain.joints()) {
    const urdf::JointConstSharedPtr joint = model ? model->getJoint(j.name) : nullptr;
    links.push_back(joint ? joint->child_link_name : j.name);
  }
  return links;
}

}  // namespace teleop::app
