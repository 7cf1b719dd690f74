#include "app/sim/mujoco_world.h"

namespace teleop::app {

MujocoWorld::MujocoWorld(const std::string& mjcf_path)
    : MujocoWorld(std::shared_ptr<const mjModel>(LoadMjcf(mjcf_path))) {}

MujocoWorld::MujocoWorld(std::shared_ptr<const mjModel> model)
    : model_(std::move(model)), data_(MakeData(*model_)) {
  mj_forward(model_.get(), data_.get());
}

void MujocoWorld::Step(int steps) {
  for (int i = 0; i < steps; ++i) mj_step(model_.get(), data_.get());
}

Eigen::Vector3d MujocoWorld::ContactForceOnTree(int root_body, int other_body,
                                                int* contacts) const {
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  int count = 0;
  for (int i = 0; i < data_->ncon; ++i) {
    const mjContact& contact = data_->contact[i];
    const int body1 = model_->geom_bodyid[contact.geom1];
    const int body2 = model_->geom_bodyid[contact.geom2];
    // the contact frame's first row is the normal, pointing from geom1 to geom2, and
    // mj_contactForce gives the force geom1 exerts on geom2 in that frame
    double sign;
    if (model_->body_rootid[body2] == root_body && body1 == other_body) {
      sign = 1.0;
    } else if (model_->body_rootid[body1] == root_body && body2 == other_body) {
      sign = -1.0;
    } else {
      continue;
    }
    mjtNum f_contact[6];
    mj_contactForce(model_.get(), data_.get(), i, f_contact);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> frame(contact.frame);
    total += sign * frame.transpose() * Eigen::Vector3d(f_contact[0], f_contact[1], f_contact[2]);
    ++count;
  }
  if (contacts != nullptr) *contacts = count;
  return total;
}

}  // namespace teleop::app
