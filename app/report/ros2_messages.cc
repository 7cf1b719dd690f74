#include "app/report/ros2_messages.h"

#include <cmath>

#include "app/report/cdr_writer.h"

namespace teleop::app {
namespace {

// the .msg texts (comments dropped); a type of another package is named in full, pkg/msg/Type,
// as the "MSG:" lines name it, so that a reader resolves it by exact match (@foxglove/rosmsg's
// parse does; a type of the same package keeps its short name, as in the .msg files)
constexpr const char* kTime = "int32 sec\nuint32 nanosec\n";
constexpr const char* kHeader = "builtin_interfaces/msg/Time stamp\nstring frame_id\n";
constexpr const char* kJointState =
    "std_msgs/msg/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\n"
    "float64[] effort\n";
constexpr const char* kPoint = "float64 x\nfloat64 y\nfloat64 z\n";
constexpr const char* kQuaternion = "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n";
constexpr const char* kVector3 = "float64 x\nfloat64 y\nfloat64 z\n";
constexpr const char* kPose = "Point position\nQuaternion orientation\n";
constexpr const char* kPoseStamped = "std_msgs/msg/Header header\nPose pose\n";
constexpr const char* kWrench = "Vector3 force\nVector3 torque\n";
constexpr const char* kWrenchStamped = "std_msgs/msg/Header header\nWrench wrench\n";
constexpr const char* kTransform = "Vector3 translation\nQuaternion rotation\n";
constexpr const char* kTransformStamped =
    "std_msgs/msg/Header header\nstring child_frame_id\nTransform transform\n";
constexpr const char* kTfMessage = "geometry_msgs/msg/TransformStamped[] transforms\n";
constexpr const char* kString = "string data\n";

struct Dependency {
  const char* name;
  const char* text;
};

std::string WithDependencies(const char* text, std::initializer_list<Dependency> deps) {
  std::string s = text;
  for (const Dependency& d : deps) {
    s += std::string(80, '=') + "\nMSG: " + d.name + "\n" + d.text;
  }
  return s;
}

void WriteHeader(Ros2Time stamp, const std::string& frame_id, CdrWriter* cdr) {
  cdr->Int32(stamp.sec);
  cdr->Uint32(stamp.nanosec);
  cdr->String(frame_id);
}

void WriteDoubles(const double* v, int n, CdrWriter* cdr) {
  for (int i = 0; i < n; ++i) cdr->Float64(v[i]);
}

}  // namespace

const char* Ros2TypeName(Ros2Type type) {
  switch (type) {
    case Ros2Type::kJointState:
      return "sensor_msgs/msg/JointState";
    case Ros2Type::kPoseStamped:
      return "geometry_msgs/msg/PoseStamped";
    case Ros2Type::kWrenchStamped:
      return "geometry_msgs/msg/WrenchStamped";
    case Ros2Type::kTfMessage:
      return "tf2_msgs/msg/TFMessage";
    case Ros2Type::kString:
      break;
  }
  return "std_msgs/msg/String";
}

std::string Ros2SchemaText(Ros2Type type) {
  const Dependency header{"std_msgs/msg/Header", kHeader};
  const Dependency time{"builtin_interfaces/msg/Time", kTime};
  const Dependency quaternion{"geometry_msgs/msg/Quaternion", kQuaternion};
  const Dependency vector3{"geometry_msgs/msg/Vector3", kVector3};
  switch (type) {
    case Ros2Type::kJointState:
      return WithDependencies(kJointState, {header, time});
    case Ros2Type::kPoseStamped:
      return WithDependencies(kPoseStamped, {header,
                                             time,
                                             {"geometry_msgs/msg/Pose", kPose},
                                             {"geometry_msgs/msg/Point", kPoint},
                                             quaternion});
    case Ros2Type::kWrenchStamped:
      return WithDependencies(kWrenchStamped,
                              {header, time, {"geometry_msgs/msg/Wrench", kWrench}, vector3});
    case Ros2Type::kTfMessage:
      return WithDependencies(kTfMessage,
                              {{"geometry_msgs/msg/TransformStamped", kTransformStamped},
                               header,
                               time,
                               {"geometry_msgs/msg/Transform", kTransform},
                               vector3,
                               quaternion});
    case Ros2Type::kString:
      break;
  }
  return kString;
}

std::uint64_t NanosecondsFromSeconds(double t_s) {
  constexpr double kMaxS = 2147483647.0;
  if (!(t_s > 0.0)) return 0;  // also NaN
  if (t_s >= kMaxS) return static_cast<std::uint64_t>(kMaxS) * 1000000000ull + 999999999ull;
  return static_cast<std::uint64_t>(std::llround(t_s * 1e9));
}

Ros2Time Ros2TimeFromNanoseconds(std::uint64_t ns) {
  Ros2Time t;
  t.sec = static_cast<std::int32_t>(ns / 1000000000ull);
  t.nanosec = static_cast<std::uint32_t>(ns % 1000000000ull);
  return t;
}

void WriteJointState(Ros2Time stamp, const std::string& frame_id,
                     const std::vector<std::string>& names, const double* position,
                     const double* velocity, const double* effort, std::vector<std::uint8_t>* out) {
  CdrWriter cdr(out);
  WriteHeader(stamp, frame_id, &cdr);
  const int n = static_cast<int>(names.size());
  cdr.SequenceLength(names.size());
  for (const std::string& name : names) cdr.String(name);
  for (const double* v : {position, velocity, effort}) {
    cdr.SequenceLength(v != nullptr ? names.size() : 0);
    if (v != nullptr) WriteDoubles(v, n, &cdr);
  }
}

void WritePoseStamped(Ros2Time stamp, const std::string& frame_id, const double p[3],
                      const double q_xyzw[4], std::vector<std::uint8_t>* out) {
  CdrWriter cdr(out);
  WriteHeader(stamp, frame_id, &cdr);
  WriteDoubles(p, 3, &cdr);
  WriteDoubles(q_xyzw, 4, &cdr);
}

void WriteWrenchStamped(Ros2Time stamp, const std::string& frame_id, const double force[3],
                        const double torque[3], std::vector<std::uint8_t>* out) {
  CdrWriter cdr(out);
  WriteHeader(stamp, frame_id, &cdr);
  WriteDoubles(force, 3, &cdr);
  WriteDoubles(torque, 3, &cdr);
}

void WriteTfMessage(Ros2Time stamp, const Ros2Transform* transforms, std::size_t n,
                    std::vector<std::uint8_t>* out) {
  CdrWriter cdr(out);
  cdr.SequenceLength(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Ros2Transform& x = transforms[i];
    WriteHeader(stamp, *x.parent_frame, &cdr);
    cdr.String(*x.child_frame);
    WriteDoubles(x.translation, 3, &cdr);
    WriteDoubles(x.rotation_xyzw, 4, &cdr);
  }
}

void WriteStringMessage(const std::string& data, std::vector<std::uint8_t>* out) {
  CdrWriter cdr(out);
  cdr.String(data);
}

}  // namespace teleop::app
