#include "app/sources/recorded_trace.h"

#include <gtest/gtest.h>

#include <fstream>

#include "tests/support/allocation_counter.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    RecordedTrace trace(testing::WriteTempFile("bad.csv", text));
  } catch (const TraceError& e) {
    return e.what();
  }
  return "no error";
}

TEST(RecordedTraceTest, ReplaysRowsWithZeroOrderHold) {
  RecordedTrace trace(testing::WriteTempFile(
      "a.csv", "t,x,y,z,clutch\n0,0.01,0,0,0\n0.001,0.02,0,0,1\n0.002,0.03,0,0,0\n"));
  ASSERT_EQ(trace.size(), 3u);
  StylusSample s;
  EXPECT_TRUE(trace.Read(0.0, &s));
  EXPECT_EQ(s.p_DS.x(), 0.01);
  EXPECT_TRUE(trace.Read(0.0015, &s));  // between rows: the earlier one
  EXPECT_EQ(s.p_DS.x(), 0.02);
  EXPECT_TRUE(s.clutch);
  EXPECT_TRUE(trace.Read(0.002, &s));
  EXPECT_EQ(s.p_DS.x(), 0.03);
  EXPECT_FALSE(s.clutch);
  EXPECT_TRUE(s.R_DS.isIdentity());
  EXPECT_FALSE(trace.Read(0.0021, &s));  // ended
  EXPECT_FALSE(s.valid);
  EXPECT_FALSE(trace.Read(-0.001, &s));  // not started
  EXPECT_TRUE(trace.Read(0.0005, &s));   // time went back: rewinds
  EXPECT_EQ(s.p_DS.x(), 0.01);
}

TEST(RecordedTraceTest, JointAnglesGoThroughTouchKinematics) {
  RecordedTrace trace(
      testing::WriteTempFile("b.csv", "theta1,theta2,theta3,t\n0,1.5707963267948966,0,0\n"));
  StylusSample s;
  ASSERT_TRUE(trace.Read(0.0, &s));
  // upper arm vertical: (0, l1, −l1) with l1 = 0.134 (touch_kinematics_test)
  EXPECT_NEAR(s.p_DS.y(), 0.134, 1e-12);
  EXPECT_NEAR(s.p_DS.z(), -0.134, 1e-12);
  EXPECT_TRUE(s.has_joint_angles);
}

TEST(RecordedTraceTest, OrientationFromQuaternion) {
  RecordedTrace trace(testing::WriteTempFile(
      "c.csv", "t,x,y,z,qw,qx,qy,qz\n0,0,0,0,0.7071067811865476,0,0.7071067811865476,0\n"));
  StylusSample s;
  trace.Read(0, &s);
  EXPECT_TRUE(s.R_DS.isApprox(
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix(), 1e-12));
}

TEST(RecordedTraceTest, BadFilesNameTheLineAndColumn) {
  EXPECT_EQ(ErrorOf("t,a,b\n0,1,2\n").rfind("expected columns x, y, z", std::string::npos) !=
                std::string::npos,
            true);
  EXPECT_NE(ErrorOf("t,x,y,z\n0,0,0,0\n0.1,0,abc,0\n").find("bad.csv:3: column 'y'"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf("t,x,y,z,clutch\n0,0,0,0,2\n").find("bad.csv:2: column 'clutch': expected 0 or 1"),
      std::string::npos);
  EXPECT_NE(ErrorOf("t,x,y,z,qw,qx,qy,qz\n0,0,0,0,2,0,0,0\n").find("bad.csv:2: columns qw"),
            std::string::npos);
  EXPECT_NE(ErrorOf("t,x,y,z,qw\n0,0,0,0,1\n").find("needs all of qw"), std::string::npos);
  EXPECT_NE(ErrorOf("t,x,y,z\n").find("no rows"), std::string::npos);
  EXPECT_NE(ErrorOf("t,x,y,z\n0,0,0,0\n0,0,0,0\n").find("bad.csv:3: column 't'"),
            std::string::npos);
  EXPECT_THROW(RecordedTrace("/nonexistent/trace.csv"), TraceError);
}

TEST(RecordedTraceTest, ReadDoesNotAllocate) {
  RecordedTrace trace(testing::WriteTempFile("d.csv", "t,x,y,z\n0,0,0,0\n0.5,1,1,1\n1,2,2,2\n"));
  StylusSample s;
  testing::AllocationCounter counter;
  for (int k = 0; k <= 1000; ++k) trace.Read(1e-3 * k, &s);
  EXPECT_EQ(counter.count(), 0u);
}

}  // namespace
}  // namespace teleop::app
