// Our damped least-squares step against KDL's ChainIkSolverVel_wdls (the reference the IK
// benchmark compares speed with): same URDF, same λ and ε, our schedule set to KDL's rule.
#include <gtest/gtest.h>

#include <kdl/chainiksolvervel_wdls.hpp>
#include <random>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "core/ik/resolved_rate_ik.h"
#include "tests/support/kdl_chain_from_urdf.h"
#include "tests/support/vx300s_reference.h"

namespace teleop::app {
namespace {

void ExpectAgreement(double position_weight, double orientation_weight) {
  const SerialChain chain = LoadUrdfChain(DefaultUrdfPath());
  const KDL::Chain kdl_chain = testing::KdlChainFromUrdf(DefaultUrdfPath());
  ResolvedRateIkParams params;
  params.damping = 0.02;
  params.sigma_threshold = 0.05;
  params.damping_scope = DampingScope::kBelowThreshold;
  params.position_weight = position_weight;
  params.orientation_weight = orientation_weight;
  ResolvedRateIk ik(chain, params);

  KDL::ChainIkSolverVel_wdls kdl(kdl_chain);
  kdl.setLambda(0.02);
  kdl.setEps(0.05);
  // KDL weighs B = M_x·J, so M_x = W^½
  Eigen::MatrixXd M_x = Eigen::MatrixXd::Identity(6, 6);
  M_x.diagonal() << Eigen::Vector3d::Constant(std::sqrt(position_weight)),
      Eigen::Vector3d::Constant(std::sqrt(orientation_weight));
  ASSERT_EQ(kdl.setWeightTS(M_x), 0);

  testing::RandomConfigurations configurations(chain, 1);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> component(-1.0, 1.0);
  KDL::JntArray q_kdl(6), qdot_kdl(6);
  int near_singular = 0;
  for (int k = 0; k < 1024; ++k) {
    const JointVector q = configurations.Next();
    KDL::Twist twist;
    Vector6d nu;
    for (int i = 0; i < 6; ++i) twist(i) = nu(i) = component(rng);
    q_kdl.data = q;
    const int kdl_code = kdl.CartToJnt(q_kdl, twist, qdot_kdl);
    ASSERT_GE(kdl_code, 0) << "k = " << k;
    JointVector qdot;
    const Status status = ik.JointVelocity(q, nu, &qdot);
    ASSERT_LT((qdot - qdot_kdl.data).cwiseAbs().maxCoeff(), 1e-9) << "k = " << k;
    ASSERT_NEAR(ik.diagnostics().sigma_min, kdl.getSigmaMin(), 1e-8) << "k = " << k;
    ASSERT_NEAR(ik.diagnostics().damping, kdl.getLambdaScaled(), 1e-12) << "k = " << k;
    ASSERT_EQ(status.code == StatusCode::kNearSingular,
              kdl_code == KDL::ChainIkSolverVel_wdls::E_CONVERGE_PINV_SINGULAR)
        << "k = " << k;
    ASSERT_EQ(ik.diagnostics().num_damped, static_cast<int>(kdl.getNrZeroSigmas())) << "k = " << k;
    near_singular += status.code == StatusCode::kNearSingular;
  }
  // ε = 0.05 puts about half of the ViperX's configurations in the damped region
  EXPECT_GT(near_singular, 300);
  EXPECT_LT(near_singular, 700);
}

TEST(ResolvedRateIkKdlTest, KdlRuleGivesKdlsJointVelocity) { ExpectAgreement(1.0, 1.0); }

TEST(ResolvedRateIkKdlTest, KdlRuleGivesKdlsJointVelocityWithTaskWeights) {
  ExpectAgreement(4.0, 0.5);
}

}  // namespace
}  // namespace teleop::app
