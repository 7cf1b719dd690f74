// Our SerialChain against KDL (the reference the benchmark compares speed with): same URDF, same
// poses and Jacobians.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "tests/support/kdl_chain_from_urdf.h"
#include "tests/support/vx300s_reference.h"

namespace teleop::app {
namespace {

TEST(KdlAgreementTest, PoseAndJacobianAgreeWithKdl) {
  const SerialChain chain = LoadUrdfChain(DefaultUrdfPath());
  const KDL::Chain kdl = testing::KdlChainFromUrdf(DefaultUrdfPath());
  ASSERT_EQ(kdl.getNrOfJoints(), 6u);
  KDL::ChainFkSolverPos_recursive fk(kdl);
  KDL::ChainJntToJacSolver jac(kdl);
  KDL::JntArray q_kdl(6);
  KDL::Frame X;
  KDL::Jacobian J_kdl(6);
  testing::RandomConfigurations configurations(chain, 5);
  for (int k = 0; k < 200; ++k) {
    const JointVector q = configurations.Next();
    q_kdl.data = q;
    ASSERT_GE(fk.JntToCart(q_kdl, X), 0);
    ASSERT_GE(jac.JntToJac(q_kdl, J_kdl), 0);
    const Eigen::Isometry3d X_BE = chain.Forward(q);
    for (int r = 0; r < 3; ++r) {
      ASSERT_NEAR(X_BE.translation()[r], X.p(r), 1e-12);
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(X_BE.linear()(r, c), X.M(r, c), 1e-12);
    }
    ASSERT_LT((chain.Jacobian(q) - J_kdl.data).cwiseAbs().maxCoeff(), 1e-12);
  }
}

}  // namespace
}  // namespace teleop::app
