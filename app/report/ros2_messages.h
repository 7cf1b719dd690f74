#pragma once
/// The ROS 2 messages a run's MCAP carries: their schemas as rosbag2 stores them (MCAP schema
/// encoding "ros2msg", https://mcap.dev/spec/registry "ros2msg": the type's .msg text, then for
/// each type it uses, once, a line of 80 '=', a line "MSG: pkg/msg/Type" and that type's .msg
/// text; ros2/rosbag2 docs/message_definition_encoding.md) and their CDR serialisation
/// (app/report/cdr_writer.h). The .msg texts are those of the ROS 2 interface packages
/// (ros2/common_interfaces sensor_msgs, geometry_msgs, std_msgs; ros2/geometry2 tf2_msgs;
/// ros2/rcl_interfaces builtin_interfaces) without their comments, a field of another package's
/// type naming it in full (std_msgs/msg/Header), as its MSG: line does.
///
/// Every serialiser appends one message (with its encapsulation header) to `out`; they allocate
/// nothing once `out` has grown.

#include <cstdint>
#include <string>
#include <vector>

namespace teleop::app {

enum class Ros2Type { kJointState, kPoseStamped, kWrenchStamped, kTfMessage, kString };

/// "sensor_msgs/msg/JointState", "geometry_msgs/msg/PoseStamped",
/// "geometry_msgs/msg/WrenchStamped", "tf2_msgs/msg/TFMessage", "std_msgs/msg/String".
const char* Ros2TypeName(Ros2Type type);
/// The ros2msg schema text of `type` with its dependencies.
std::string Ros2SchemaText(Ros2Type type);

/// builtin_interfaces/msg/Time.
struct Ros2Time {
  std::int32_t sec{0};
  std::uint32_t nanosec{0};
};
/// `t_s` rounded to the nanosecond; negative or non-finite → 0, beyond int32 seconds → the
/// largest time.
std::uint64_t NanosecondsFromSeconds(double t_s);
Ros2Time Ros2TimeFromNanoseconds(std::uint64_t ns);

/// sensor_msgs/msg/JointState: `n` names and positions; velocity and effort: n values or null
/// (an empty sequence).
void WriteJointState(Ros2Time stamp, const std::string& frame_id,
                     const std::vector<std::string>& names, const double* position,
                     const double* velocity, const double* effort, std::vector<std::uint8_t>* out);
/// geometry_msgs/msg/PoseStamped; `q_xyzw` the orientation quaternion (x, y, z, w).
void WritePoseStamped(Ros2Time stamp, const std::string& frame_id, const double p[3],
                      const double q_xyzw[4], std::vector<std::uint8_t>* out);
/// geometry_msgs/msg/WrenchStamped.
void WriteWrenchStamped(Ros2Time stamp, const std::string& frame_id, const double force[3],
                        const double torque[3], std::vector<std::uint8_t>* out);

/// One geometry_msgs/msg/TransformStamped of a tf2_msgs/msg/TFMessage.
struct Ros2Transform {
  const std::string* parent_frame{nullptr};
  const std::string* child_frame{nullptr};
  double translation[3]{0, 0, 0};
  double rotation_xyzw[4]{0, 0, 0, 1};
};
/// tf2_msgs/msg/TFMessage: `n` transforms, all stamped `stamp`.
void WriteTfMessage(Ros2Time stamp, const Ros2Transform* transforms, std::size_t n,
                    std::vector<std::uint8_t>* out);
/// std_msgs/msg/String.
void WriteStringMessage(const std::string& data, std::vector<std::uint8_t>* out);

}  // namespace teleop::app
