#include "app/model/urdf_chain_loader.h"

#include <gtest/gtest.h>

#include <fstream>

#include "app/model/source_tree.h"
#include "tests/support/vx300s_reference.h"

namespace teleop::app {
namespace {

TEST(UrdfChainLoaderTest, ShippedUrdfIsThePublishedChain) {
  const SerialChain chain = LoadUrdfChain(DefaultUrdfPath());
  const SerialChain reference = testing::Vx300sReferenceChain();
  for (int i = 0; i < kNumArmJoints; ++i) {
    SCOPED_TRACE(reference.joint(i).name);
    EXPECT_EQ(chain.joint(i).name, reference.joint(i).name);
    EXPECT_TRUE(chain.joint(i).X_PJ.isApprox(reference.joint(i).X_PJ, 1e-15));
    EXPECT_EQ(chain.joint(i).axis_J, reference.joint(i).axis_J);
    EXPECT_NEAR(chain.joint(i).lower_rad, reference.joint(i).lower_rad, 1e-15);
    EXPECT_NEAR(chain.joint(i).upper_rad, reference.joint(i).upper_rad, 1e-15);
    EXPECT_NEAR(chain.joint(i).velocity_limit_rad_per_s, M_PI, 1e-15);
    EXPECT_EQ(chain.joint(i).effort_limit_n_m, reference.joint(i).effort_limit_n_m);
  }
  EXPECT_TRUE(chain.X_LE().isApprox(reference.X_LE(), 1e-15));
}

TEST(UrdfChainLoaderTest, LumpedMassesAddUpToTheMovingLinks) {
  // URDF link masses (Interbotix vx300s.urdf.xacro, as models/vx300s/vx300s.urdf): everything but
  // base_link moves with the arm.
  const double moving_mass = 0.798614 + 0.792592 + 0.322228 + 0.414823 + 0.115395 + 0.097666 +
                             0.008009 + 0.150986 + 2 * 0.034796 + 3 * 0.001;
  const SerialChain chain = LoadUrdfChain(DefaultUrdfPath());
  double total = 0.0;
  for (const RevoluteJoint& j : chain.joints()) total += j.mass_kg;
  EXPECT_NEAR(total, moving_mass, 1e-12);
  // the waist moves only shoulder_link: its COM is the URDF inertial origin
  EXPECT_NEAR(chain.joint(0).mass_kg, 0.798614, 1e-15);
  EXPECT_TRUE(chain.joint(0).p_JC.isApprox(Eigen::Vector3d(0.000259233, -3.3552e-6, 0.0116129)));
}

TEST(UrdfChainLoaderTest, MissingFileNamesThePath) {
  try {
    LoadUrdfChain("/nonexistent/robot.urdf");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos);
  }
}

TEST(UrdfChainLoaderTest, UnknownTipAndShortChainAreRejected) {
  EXPECT_THROW(LoadUrdfChain(DefaultUrdfPath(), "base_link", "no_such_link"), ModelError);
  try {
    LoadUrdfChain(DefaultUrdfPath(), "base_link", "wrist_link");  // waist..wrist_angle
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("5 moving joints"), std::string::npos) << e.what();
  }
}

TEST(UrdfChainLoaderTest, MalformedXmlIsRejected) {
  const std::string path = ::testing::TempDir() + "/broken.urdf";
  std::ofstream(path) << "<robot name='x'><link name='a'></robot>";
  EXPECT_THROW(LoadUrdfChain(path), ModelError);
}

}  // namespace
}  // namespace teleop::app
