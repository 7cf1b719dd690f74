#include "app/cli/fk_command.h"

#include <cmath>
#include <cstdio>

#include "app/cli/cli.h"
#include "app/cli/report_exception.h"
#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/sim/mujoco_handles.h"

namespace teleop::app {
namespace {

// ee_gripper_link in base_link, computed by MuJoCo's own kinematics on the MJCF.
Eigen::Isometry3d MujocoForward(const std::string& model_path, const SerialChain& chain,
                                const JointVector& q) {
  const MjModelPtr model = LoadMjcf(model_path);
  const MjDataPtr data = MakeData(*model);
  for (int i = 0; i < kNumArmJoints; ++i) {
    const int joint = RequireId(*model, mjOBJ_JOINT, chain.joint(i).name, "joint");
    data->qpos[model->jnt_qposadr[joint]] = q[i];
  }
  mj_kinematics(model.get(), data.get());
  const int site = RequireId(*model, mjOBJ_SITE, "ee_gripper", "site");
  const int base = RequireId(*model, mjOBJ_BODY, chain.base_frame(), "body");
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity(), X_WB = Eigen::Isometry3d::Identity();
  X_WS.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data->site_xmat + 9 * site);
  X_WS.translation() = Eigen::Map<const Eigen::Vector3d>(data->site_xpos + 3 * site);
  X_WB.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data->xmat + 9 * base);
  X_WB.translation() = Eigen::Map<const Eigen::Vector3d>(data->xpos + 3 * base);
  return X_WB.inverse() * X_WS;
}

}  // namespace

CLI::App* AddFkCommand(CLI::App* root, FkOptions* options) {
  CLI::App* fk = root->add_subcommand(
      "fk", "Print the pose of ee_gripper_link in base_link: x y z qw qx qy qz (m)");
  fk->add_option("q", options->q_rad,
                 "six joint angles [rad]: waist shoulder elbow forearm_roll wrist_angle "
                 "wrist_rotate")
      ->expected(kNumArmJoints)
      ->required();
  fk->add_option("--urdf", options->urdf_path, "URDF of the arm (default: the shipped model)");
  fk->add_option("--model", options->model_path,
                 "compute with MuJoCo on this MJCF instead (site 'ee_gripper')");
  return fk;
}

int RunFk(const FkOptions& options, std::ostream& out, std::ostream& err) {
  const std::string urdf = options.urdf_path.empty() ? DefaultUrdfPath() : options.urdf_path;
  try {
    const SerialChain chain = LoadUrdfChain(urdf);
    JointVector q;
    for (int i = 0; i < kNumArmJoints; ++i) {
      const RevoluteJoint& j = chain.joint(i);
      q[i] = options.q_rad[i];
      if (!std::isfinite(q[i]) || q[i] < j.lower_rad || q[i] > j.upper_rad) {
        char message[200];
        std::snprintf(message, sizeof(message),
                      "teleop fk: Q%d (%s) = %g is outside the joint range [%.6f, %.6f] rad\n",
                      i + 1, j.name.c_str(), q[i], j.lower_rad, j.upper_rad);
        err << message;
        return kExitBadInput;
      }
    }
    const Eigen::Isometry3d X_BE =
        options.model_path.empty() ? chain.Forward(q) : MujocoForward(options.model_path, chain, q);
    Eigen::Quaterniond quat(X_BE.linear());
    quat.normalize();
    if (quat.w() < 0.0) quat.coeffs() = -quat.coeffs();
    const Eigen::Vector3d& p = X_BE.translation();
    char line[200];
    std::snprintf(line, sizeof(line), "%.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.x(), p.y(), p.z(),
                  quat.w(), quat.x(), quat.y(), quat.z());
    out << line;
    return kExitOk;
  } catch (...) {
    return ReportException("teleop fk", err);
  }
}

}  // namespace teleop::app
