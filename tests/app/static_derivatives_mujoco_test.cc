// G = ∂g/∂q and the contact torques J_pᵀF of the URDF chain against MuJoCo on the shipped MJCF:
// central differences of mj_rne at zero velocity, and mj_applyFT at the ee_gripper site.
#include <gtest/gtest.h>

#include <random>
#include <sstream>
#include <vector>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/sim/mujoco_handles.h"
#include "core/dynamics/static_derivatives.h"
#include "tests/support/mujoco_warning_guard.h"
#include "tests/support/vx300s_reference.h"

namespace teleop::app {
namespace {

constexpr double kStep = 1e-6;  // central-difference step [rad]

class StaticDerivativesMujocoTest : public ::testing::Test {
 protected:
  StaticDerivativesMujocoTest()
      : chain_(LoadUrdfChain(DefaultUrdfPath())),
        model_(LoadMjcf(SourceTreeRoot() + "/models/vx300s/vx300s.xml")),
        data_(MakeData(*model_)),
        site_(RequireId(*model_, mjOBJ_SITE, "ee_gripper", "site")),
        qfrc_(model_->nv) {
    for (int i = 0; i < kNumArmJoints; ++i) {
      const int joint = RequireId(*model_, mjOBJ_JOINT, chain_.joint(i).name, "joint");
      qpos_adr_[i] = model_->jnt_qposadr[joint];
      dof_adr_[i] = model_->jnt_dofadr[joint];
    }
  }

  // positions-only forward pass at q, zero velocity; base_link is the MJCF world origin (world = B)
  void SetPose(const JointVector& q) {
    mj_resetData(model_.get(), data_.get());
    for (int i = 0; i < kNumArmJoints; ++i) data_->qpos[qpos_adr_[i]] = q[i];
    data_->qpos[6] = 0.035;  // fingers anywhere: their pair's weight acts at a fixed point
    data_->qpos[7] = -0.035;
    mj_fwdPosition(model_.get(), data_.get());
  }

  JointVector ArmDofs(const std::vector<mjtNum>& v) const {
    JointVector out;
    for (int i = 0; i < kNumArmJoints; ++i) out[i] = v[dof_adr_[i]];
    return out;
  }

  // MuJoCo's g(q): inverse dynamics without acceleration at zero velocity
  JointVector MujocoGravity(const JointVector& q) {
    SetPose(q);
    mj_rne(model_.get(), data_.get(), 0, qfrc_.data());
    return ArmDofs(qfrc_);
  }

  // MuJoCo's J_pᵀF for F_B applied at p_EP in the ee_gripper site frame (= E)
  JointVector MujocoContactTorques(const JointVector& q, const Eigen::Vector3d& p_EP,
                                   const Eigen::Vector3d& F_B) {
    SetPose(q);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_BS(data_->site_xmat +
                                                                              9 * site_);
    const Eigen::Map<const Eigen::Vector3d> p_BS(data_->site_xpos + 3 * site_);
    Eigen::Vector3d p_BP = p_BS + R_BS * p_EP;
    Eigen::Vector3d force = F_B;
    Eigen::Vector3d torque = Eigen::Vector3d::Zero();
    std::fill(qfrc_.begin(), qfrc_.end(), 0.0);
    mj_applyFT(model_.get(), data_.get(), force.data(), torque.data(), p_BP.data(),
               model_->site_bodyid[site_], qfrc_.data());
    return ArmDofs(qfrc_);
  }

  template <typename F>
  Matrix6d CentralDifference(const F& f, const JointVector& q) {
    Matrix6d D;
    for (int k = 0; k < kNumArmJoints; ++k) {
      JointVector qp = q, qm = q;
      qp[k] += kStep;
      qm[k] -= kStep;
      D.col(k) = (f(qp) - f(qm)) / (2 * kStep);
    }
    return D;
  }

  testing::MujocoWarningGuard guard_;
  SerialChain chain_;
  MjModelPtr model_;
  MjDataPtr data_;
  int site_;
  std::vector<mjtNum> qfrc_;
  std::array<int, kNumArmJoints> qpos_adr_{}, dof_adr_{};
};

TEST_F(StaticDerivativesMujocoTest, GravityJacobianMatchesDifferencesOfMujocoRne) {
  const Eigen::Vector3d gravity_B = Eigen::Map<const Eigen::Vector3d>(model_->opt.gravity);
  testing::RandomConfigurations configurations(chain_, 41);
  double worst = 0.0;
  for (int n = 0; n < 50; ++n) {
    const JointVector q = configurations.Next();
    const Matrix6d numeric =
        CentralDifference([&](const JointVector& qq) { return MujocoGravity(qq); }, q);
    const Matrix6d G = GravityJacobian(chain_, q, gravity_B);
    worst = std::max(worst, (G - numeric).cwiseAbs().maxCoeff());
    ASSERT_LT((G - numeric).cwiseAbs().maxCoeff(), 1e-6) << "configuration " << n << "\n"
                                                         << G << "\n\n"
                                                         << numeric;
  }
  std::ostringstream worst_text;
  worst_text << std::scientific << worst;
  RecordProperty("worst_abs_error_n_m_per_rad", worst_text.str());
  EXPECT_TRUE(guard_.Warnings(data_.get()).empty());
}

TEST_F(StaticDerivativesMujocoTest, ContactTorquesAndTheirJacobianMatchMujocoApplyFT) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> offset(-0.05, 0.05), force(-20.0, 20.0);
  testing::RandomConfigurations configurations(chain_, 43);
  for (int n = 0; n < 50; ++n) {
    const JointVector q = configurations.Next();
    const Eigen::Vector3d p_EP(offset(rng), offset(rng), offset(rng));
    const Eigen::Vector3d F_B(force(rng), force(rng), force(rng));
    const JointVector tau = ContactTorques(chain_, q, p_EP, F_B);
    ASSERT_LT((tau - MujocoContactTorques(q, p_EP, F_B)).cwiseAbs().maxCoeff(), 1e-9)
        << "configuration " << n;
    // K_F against differences of MuJoCo's J_pᵀF at the point carried by the tip body
    const Matrix6d numeric = CentralDifference(
        [&](const JointVector& qq) { return MujocoContactTorques(qq, p_EP, F_B); }, q);
    ASSERT_LT((ContactForceJacobian(chain_, q, p_EP, F_B) - numeric).cwiseAbs().maxCoeff(), 1e-6)
        << "configuration " << n;
  }
  EXPECT_TRUE(guard_.Warnings(data_.get()).empty());
}

}  // namespace
}  // namespace teleop::app
