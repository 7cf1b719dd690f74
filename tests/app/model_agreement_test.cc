// The two shipped arm models (URDF for the core chain, MJCF for the simulation) describe the same
// robot: poses, Jacobians and masses agree.
#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <map>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/sim/mujoco_handles.h"
#include "tests/support/mujoco_warning_guard.h"
#include "tests/support/vx300s_reference.h"

namespace teleop::app {
namespace {

class ModelAgreementTest : public ::testing::Test {
 protected:
  ModelAgreementTest()
      : chain_(LoadUrdfChain(DefaultUrdfPath())),
        model_(LoadMjcf(SourceTreeRoot() + "/models/vx300s/vx300s.xml")),
        data_(MakeData(*model_)),
        site_(RequireId(*model_, mjOBJ_SITE, "ee_gripper", "site")) {
    for (int i = 0; i < kNumArmJoints; ++i) {
      const int joint = RequireId(*model_, mjOBJ_JOINT, chain_.joint(i).name, "joint");
      qpos_adr_[i] = model_->jnt_qposadr[joint];
      dof_adr_[i] = model_->jnt_dofadr[joint];
    }
  }

  // base_link sits at the MJCF world origin, so world = B
  Eigen::Isometry3d MujocoSitePose(const JointVector& q) {
    for (int i = 0; i < kNumArmJoints; ++i) data_->qpos[qpos_adr_[i]] = q[i];
    mj_kinematics(model_.get(), data_.get());
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data_->site_xmat +
                                                                                9 * site_);
    X.translation() = Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * site_);
    return X;
  }

  testing::MujocoWarningGuard guard_;
  SerialChain chain_;
  MjModelPtr model_;
  MjDataPtr data_;
  int site_;
  std::array<int, kNumArmJoints> qpos_adr_{}, dof_adr_{};
};

TEST_F(ModelAgreementTest, TipPoseAgreesOnRandomConfigurations) {
  testing::RandomConfigurations configurations(chain_, /*seed=*/2024);
  double worst_m = 0.0, worst_rad = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const JointVector q = configurations.Next();
    const Eigen::Isometry3d X_urdf = chain_.Forward(q);
    const Eigen::Isometry3d X_mjcf = MujocoSitePose(q);
    worst_m = std::max(worst_m, (X_urdf.translation() - X_mjcf.translation()).norm());
    worst_rad = std::max(worst_rad, testing::AngleBetween(X_urdf.linear(), X_mjcf.linear()));
  }
  EXPECT_LT(worst_m, 1e-9);
  EXPECT_LT(worst_rad, 1e-9);
  EXPECT_TRUE(guard_.Warnings(data_.get()).empty());
}

TEST_F(ModelAgreementTest, JacobianAgreesWithMujocoJacSite) {
  testing::RandomConfigurations configurations(chain_, /*seed=*/99);
  std::vector<mjtNum> jacp(3 * model_->nv), jacr(3 * model_->nv);
  for (int k = 0; k < 100; ++k) {
    const JointVector q = configurations.Next();
    MujocoSitePose(q);
    mj_comPos(model_.get(), data_.get());
    mj_jacSite(model_.get(), data_.get(), jacp.data(), jacr.data(), site_);
    const Jacobian6d J = chain_.Jacobian(q);
    for (int i = 0; i < kNumArmJoints; ++i) {
      for (int r = 0; r < 3; ++r) {
        ASSERT_NEAR(J(r, i), jacp[r * model_->nv + dof_adr_[i]], 1e-9);
        ASSERT_NEAR(J(3 + r, i), jacr[r * model_->nv + dof_adr_[i]], 1e-9);
      }
    }
  }
}

TEST_F(ModelAgreementTest, LinkMassesAgree) {
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(DefaultUrdfPath());
  ASSERT_TRUE(urdf);
  std::vector<urdf::LinkSharedPtr> links;
  urdf->getLinks(links);
  ASSERT_EQ(links.size(), 14u);
  for (const auto& link : links) {
    SCOPED_TRACE(link->name);
    const int body = mj_name2id(model_.get(), mjOBJ_BODY, link->name.c_str());
    ASSERT_GE(body, 0) << "the MJCF has no body for URDF link " << link->name;
    EXPECT_DOUBLE_EQ(model_->body_mass[body], link->inertial->mass);
  }
  EXPECT_EQ(model_->nbody, 15);  // the 14 links and the world
}

TEST_F(ModelAgreementTest, JointLimitsAgree) {
  for (int i = 0; i < kNumArmJoints; ++i) {
    const int joint = mj_name2id(model_.get(), mjOBJ_JOINT, chain_.joint(i).name.c_str());
    EXPECT_TRUE(model_->jnt_limited[joint]);
    EXPECT_DOUBLE_EQ(model_->jnt_range[2 * joint], chain_.joint(i).lower_rad);
    EXPECT_DOUBLE_EQ(model_->jnt_range[2 * joint + 1], chain_.joint(i).upper_rad);
  }
}

}  // namespace
}  // namespace teleop::app
