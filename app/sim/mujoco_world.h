#pragma once
/// MujocoWorld: a compiled MJCF with its simulation state (const model, mutable data, as MuJoCo
/// separates them), stepping, and the contact queries the testbed needs. The model may be shared:
/// many worlds (one per run) can simulate one const mjModel, each with its own mjData.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "app/sim/mujoco_handles.h"

namespace teleop::app {

class MujocoWorld {
 public:
  /// Loads and compiles `mjcf_path`, then runs mj_forward once so every derived quantity exists.
  /// Throws MujocoLoadError.
  explicit MujocoWorld(const std::string& mjcf_path);
  /// A world of its own mjData over `model`, which it keeps alive and never changes.
  explicit MujocoWorld(std::shared_ptr<const mjModel> model);

  const mjModel& model() const { return *model_; }
  const std::shared_ptr<const mjModel>& shared_model() const { return model_; }
  mjData& data() { return *data_; }
  const mjData& data() const { return *data_; }

  /// Advances by `steps` whole mj_steps of the model's timestep.
  void Step(int steps = 1);
  double time_s() const { return data_->time; }

  /// Id of the top-level body (a child of the world) that `body` belongs to.
  int RootBody(int body) const { return model_->body_rootid[body]; }

  /// Sum of the contact forces exerted ON every body of the tree rooted at `root_body` BY the geoms
  /// of body `other_body`, in the world frame [N]. Zero if they do not touch. `contacts` (optional)
  /// receives the number of contacts summed.
  Eigen::Vector3d ContactForceOnTree(int root_body, int other_body, int* contacts = nullptr) const;

 private:
  std::shared_ptr<const mjModel> model_;
  MjDataPtr data_;
};

}  // namespace teleop::app
