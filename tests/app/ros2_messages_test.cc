// CDR (little-endian, alignment from after the encapsulation header) and the ROS 2 messages,
// byte for byte; the schema texts in rosbag2's ros2msg layout.
#include "app/report/ros2_messages.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "app/report/cdr_writer.h"

namespace teleop::app {
namespace {

std::vector<std::uint8_t> DoubleBytes(double v) {
  std::vector<std::uint8_t> b(8);
  std::memcpy(b.data(), &v, 8);
  return b;
}

TEST(CdrWriter, AlignsFromAfterTheEncapsulationHeader) {
  std::vector<std::uint8_t> out = {0xAA};  // a record's bytes before the message
  std::size_t size = 0;
  {
    CdrWriter cdr(&out);
    cdr.Uint32(7);
    cdr.Float64(1.0);  // at offset 4 after the header: 4 bytes of padding first
    cdr.String("ab");
    cdr.Float64(-2.0);  // after the string (offset 16 + 4 + 3 = 23): 1 byte of padding
    size = cdr.size();
  }  // the writer's slack is cut off as it goes
  std::vector<std::uint8_t> want = {0xAA, 0x00, 0x01, 0x00, 0x00, 7, 0, 0, 0, 0, 0, 0, 0};
  for (std::uint8_t b : DoubleBytes(1.0)) want.push_back(b);
  for (std::uint8_t b : std::initializer_list<std::uint8_t>{3, 0, 0, 0, 'a', 'b', 0, 0}) {
    want.push_back(b);
  }
  for (std::uint8_t b : DoubleBytes(-2.0)) want.push_back(b);
  EXPECT_EQ(out, want);
  EXPECT_EQ(size, want.size() - 5);
}

TEST(Ros2Messages, JointStateIsByteExact) {
  std::vector<std::uint8_t> out;
  const double position[2] = {0.5, -1.25};
  const double velocity[2] = {std::numeric_limits<double>::quiet_NaN(), 3.0};
  WriteJointState({12, 345}, "", {"ab", "c"}, position, velocity, nullptr, &out);
  std::vector<std::uint8_t> want = {0,  1, 0, 0,                  // encapsulation
                                    12, 0, 0, 0, 89,  1,   0, 0,  // stamp: sec, nanosec
                                    1,  0, 0, 0, 0,               // frame_id "" (its NUL)
                                    0,  0, 0,                     // pad to 4
                                    2,  0, 0, 0,                  // 2 names
                                    3,  0, 0, 0, 'a', 'b', 0,     // "ab"
                                    0,                            // pad
                                    2,  0, 0, 0, 'c', 0,          // "c"
                                    0,  0,                        // pad
                                    2,  0, 0, 0};                 // 2 positions at offset 40
  for (double v : position) {
    for (std::uint8_t b : DoubleBytes(v)) want.push_back(b);
  }
  for (std::uint8_t b : {2, 0, 0, 0, 0, 0, 0, 0}) want.push_back(b);  // 2 velocities, pad
  for (double v : velocity) {
    for (std::uint8_t b : DoubleBytes(v)) want.push_back(b);
  }
  for (std::uint8_t b : {0, 0, 0, 0}) want.push_back(b);  // no effort
  EXPECT_EQ(out, want);
}

TEST(Ros2Messages, PoseWrenchTfAndStringLayouts) {
  std::vector<std::uint8_t> out;
  const double p[3] = {1, 2, 3}, q[4] = {0, 0, 0, 1};
  WritePoseStamped({1, 2}, "base", p, q, &out);
  // header 8 + "base" (4 + 5) = 17 → pad to 24, then 7 doubles
  EXPECT_EQ(out.size(), 4u + 24u + 56u);
  double x;
  std::memcpy(&x, out.data() + 4 + 24, 8);
  EXPECT_EQ(x, 1.0);
  std::memcpy(&x, out.data() + 4 + 24 + 48, 8);
  EXPECT_EQ(x, 1.0);  // w

  out.clear();
  WriteWrenchStamped({0, 0}, "abc", p, p, &out);  // 8 + 4 + 4 = 16: no pad
  EXPECT_EQ(out.size(), 4u + 16u + 48u);

  out.clear();
  const std::string parent = "a", child = "bb";
  Ros2Transform t;
  t.parent_frame = &parent;
  t.child_frame = &child;
  WriteTfMessage({0, 0}, &t, 1, &out);
  // count 4, stamp 8, "a" 4 + 2 = 18, "bb" at 20: 4 + 3 = 27 → pad to 32, 7 doubles
  EXPECT_EQ(out.size(), 4u + 32u + 56u);

  out.clear();
  WriteStringMessage("<robot/>", &out);
  const std::vector<std::uint8_t> want = {0,   1,   0,   0,   9,   0,   0,   0, '<',
                                          'r', 'o', 'b', 'o', 't', '/', '>', 0};
  EXPECT_EQ(out, want);
}

TEST(Ros2Messages, SchemasListEachDependencyOnceAfterADelimiter) {
  const std::string delimiter = std::string(80, '=') + "\nMSG: ";
  const std::string pose = Ros2SchemaText(Ros2Type::kPoseStamped);
  EXPECT_EQ(pose.rfind("std_msgs/msg/Header header\nPose pose\n", 0), 0u) << pose;
  for (const char* dep :
       {"std_msgs/msg/Header", "builtin_interfaces/msg/Time", "geometry_msgs/msg/Pose",
        "geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion"}) {
    const std::string line = delimiter + dep + "\n";
    EXPECT_NE(pose.find(line), std::string::npos) << dep;
    EXPECT_EQ(pose.find(line), pose.rfind(line)) << dep;
  }
  EXPECT_EQ(Ros2SchemaText(Ros2Type::kString), "string data\n");
  EXPECT_STREQ(Ros2TypeName(Ros2Type::kTfMessage), "tf2_msgs/msg/TFMessage");
}

TEST(Ros2Messages, TimesRoundToTheNanosecondAndClamp) {
  EXPECT_EQ(NanosecondsFromSeconds(0.001), 1000000u);
  EXPECT_EQ(NanosecondsFromSeconds(1.5), 1500000000u);
  EXPECT_EQ(NanosecondsFromSeconds(-1.0), 0u);
  EXPECT_EQ(NanosecondsFromSeconds(std::nan("")), 0u);
  const Ros2Time t = Ros2TimeFromNanoseconds(NanosecondsFromSeconds(3.000000007));
  EXPECT_EQ(t.sec, 3);
  EXPECT_EQ(t.nanosec, 7u);
  EXPECT_EQ(Ros2TimeFromNanoseconds(NanosecondsFromSeconds(1e12)).sec, 2147483647);
}

}  // namespace
}  // namespace teleop::app
