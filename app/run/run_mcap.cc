#include "app/run/run_mcap.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include "app/report/ros2_messages.h"

namespace teleop::app {
namespace {

// a QoS profile in the integer form rosbag2's Rosbag2QoS YAML encoder writes (ros2/rosbag2,
// rosbag2_storage/src/rosbag2_storage/qos.cpp); durations of zero are the rmw default
std::string QosProfiles(int depth, int durability) {
  const std::string zero = "\n    sec: 0\n    nsec: 0";
  return "- history: 1\n  depth: " + std::to_string(depth) +
         "\n  reliability: 1\n  durability: " + std::to_string(durability) +
         "\n  deadline:" + zero + "\n  lifespan:" + zero +
         "\n  liveliness: 1\n  liveliness_lease_duration:" + zero +
         "\n  avoid_ros_namespace_conventions: false";
}
constexpr int kTransientLocal = 1;
constexpr int kVolatile = 2;

// `v` rounded to the nearest double with kDerivedMantissaBits significant bits: the values the
// file derives from the chain's FK (not log columns) carry no more than that, so their low bytes
// are zeros that compress (2^-37 relative: 1e-11 m over a metre, far below the FK's own error)
constexpr int kDerivedMantissaBits = 37;
double RoundDerived(double v) {
  if (!std::isfinite(v)) return v;
  std::uint64_t bits;
  std::memcpy(&bits, &v, 8);
  constexpr int kDrop = 52 - (kDerivedMantissaBits - 1);
  bits += std::uint64_t{1} << (kDrop - 1);
  bits &= ~((std::uint64_t{1} << kDrop) - 1);
  std::memcpy(&v, &bits, 8);
  return v;
}

void Quaternion(const Eigen::Matrix3d& R, double q_xyzw[4]) {
  const Eigen::Quaterniond q(R);
  q_xyzw[0] = RoundDerived(q.x());
  q_xyzw[1] = RoundDerived(q.y());
  q_xyzw[2] = RoundDerived(q.z());
  q_xyzw[3] = RoundDerived(q.w());
}

}  // namespace

// the column of each value of each topic, found once
struct RunMcap::Layout {
  std::size_t t;
  std::size_t stylus, target, ee, contact, feedback;  // the first of three (x, y, z)
  std::array<std::size_t, kNumArmJoints> q, qd, effort, q_cmd;
  std::uint16_t joint_states, joint_commands, stylus_pose, target_pose, ee_pose, contact_wrench,
      feedback_wrench, tf, robot_description;
  std::vector<std::string> joint_names;
  std::vector<std::string> frames;  // base, the six links, the tip
  std::array<Ros2Transform, kNumArmJoints + 1> transforms;
  std::array<Eigen::Quaterniond, kNumArmJoints> q_PJ;  // each joint's fixed offset rotation
  Eigen::Quaterniond q_LE;
  double position[kNumArmJoints], velocity[kNumArmJoints], effort_n_m[kNumArmJoints],
      command[kNumArmJoints], last_command[kNumArmJoints];
};

RunMcap::RunMcap(const std::string& path, const SerialChain& chain,
                 const std::vector<std::string>& columns, RunMcapConfig config)
    : chain_(chain),
      config_(std::move(config)),
      layout_(std::make_unique<Layout>()),
      num_columns_(columns.size()) {
  auto column = [&columns](const std::string& name) {
    for (std::size_t i = 0; i < columns.size(); ++i) {
      if (columns[i] == name) return i;
    }
    throw std::invalid_argument("run.mcap: the log has no column " + name);
  };
  Layout& l = *layout_;
  l.t = column("t");
  l.stylus = column("stylus/x");
  l.target = column("target/x");
  l.ee = column("ee/x");
  l.contact = column("contact/fx");
  l.feedback = column("feedback/x");
  for (std::size_t base : {l.stylus, l.target, l.ee, l.feedback}) {
    const std::string group = columns[base].substr(0, columns[base].size() - 1);
    if (column(group + "y") != base + 1 || column(group + "z") != base + 2) {
      throw std::invalid_argument("run.mcap: expected " + group + "x|y|z in a row");
    }
  }
  if (column("contact/fy") != l.contact + 1 || column("contact/fz") != l.contact + 2) {
    throw std::invalid_argument("run.mcap: expected contact/fx|fy|fz in a row");
  }
  for (int i = 0; i < kNumArmJoints; ++i) {
    const std::string& name = chain.joint(i).name;
    l.joint_names.push_back(name);
    l.q[i] = column("q/" + name);
    l.qd[i] = column("qd/" + name);
    l.effort[i] = column("effort/" + name);
    l.q_cmd[i] = column("q_cmd/" + name);
  }
  l.frames.push_back(chain.base_frame());
  for (int i = 0; i < kNumArmJoints; ++i) {
    l.frames.push_back(config_.link_frames.size() == kNumArmJoints ? config_.link_frames[i]
                                                                   : chain.joint(i).name);
  }
  l.frames.push_back(chain.tip_frame());
  for (int i = 0; i <= kNumArmJoints; ++i) {
    l.transforms[i].parent_frame = &l.frames[i];
    l.transforms[i].child_frame = &l.frames[i + 1];
  }
  for (int i = 0; i < kNumArmJoints; ++i) {
    const RevoluteJoint& j = chain.joint(i);
    l.q_PJ[i] = Eigen::Quaterniond(j.X_PJ.linear());
    for (int k = 0; k < 3; ++k)
      l.transforms[i].translation[k] = RoundDerived(j.X_PJ.translation()[k]);
  }
  // the tip is welded to the last link
  const Eigen::Isometry3d& X_LE = chain.X_LE();
  l.q_LE = Eigen::Quaterniond(X_LE.linear());
  for (int k = 0; k < 3; ++k) {
    l.transforms[kNumArmJoints].translation[k] = RoundDerived(X_LE.translation()[k]);
  }
  Quaternion(X_LE.linear(), l.transforms[kNumArmJoints].rotation_xyzw);

  writer_ = std::make_unique<McapWriter>(path, config_.writer);
  McapWriter& w = *writer_;
  std::uint16_t schema[5];
  for (Ros2Type type : {Ros2Type::kJointState, Ros2Type::kPoseStamped, Ros2Type::kWrenchStamped,
                        Ros2Type::kTfMessage, Ros2Type::kString}) {
    schema[static_cast<int>(type)] =
        w.AddSchema(Ros2TypeName(type), "ros2msg", Ros2SchemaText(type));
  }
  const McapMetadata stream = {{"offered_qos_profiles", QosProfiles(10, kVolatile)}};
  auto channel = [&](Ros2Type type, const char* topic) {
    return w.AddChannel(schema[static_cast<int>(type)], topic, "cdr", stream);
  };
  l.joint_states = channel(Ros2Type::kJointState, "/joint_states");
  l.joint_commands = channel(Ros2Type::kJointState, "/joint_commands");
  l.stylus_pose = channel(Ros2Type::kPoseStamped, "/stylus/pose");
  l.target_pose = channel(Ros2Type::kPoseStamped, "/target/pose");
  l.ee_pose = channel(Ros2Type::kPoseStamped, "/ee/pose");
  l.contact_wrench = channel(Ros2Type::kWrenchStamped, "/contact/wrench");
  l.feedback_wrench = channel(Ros2Type::kWrenchStamped, "/feedback/wrench");
  l.tf = channel(Ros2Type::kTfMessage, "/tf");
  l.robot_description =
      w.AddChannel(schema[static_cast<int>(Ros2Type::kString)], "/robot_description", "cdr",
                   {{"offered_qos_profiles", QosProfiles(1, kTransientLocal)}});
  w.AddMetadata("rosbag2", {{"ROS_DISTRO", config_.ros_distro}});
  WriteStringMessage(config_.robot_description, w.BeginMessage(l.robot_description, 0, 0));
  w.EndMessage();
}

RunMcap::~RunMcap() = default;

void RunMcap::WriteInBackground() { writer_->WriteInBackground(); }

void RunMcap::WriteRow(const double* row, std::size_t count) {
  if (count != num_columns_) {
    throw std::invalid_argument("run.mcap: a row of " + std::to_string(count) +
                                " values; expected " + std::to_string(num_columns_));
  }
  Layout& l = *layout_;
  McapWriter& w = *writer_;
  const std::uint64_t ns = NanosecondsFromSeconds(row[l.t]);
  const Ros2Time stamp = Ros2TimeFromNanoseconds(ns);
  const std::string& base = l.frames.front();
  const std::string none;
  double q[kNumArmJoints];
  for (int i = 0; i < kNumArmJoints; ++i) {
    q[i] = l.position[i] = row[l.q[i]];
    l.velocity[i] = row[l.qd[i]];
    l.effort_n_m[i] = row[l.effort[i]];
    l.command[i] = row[l.q_cmd[i]];
  }
  WriteJointState(stamp, none, l.joint_names, l.position, l.velocity, l.effort_n_m,
                  w.BeginMessage(l.joint_states, ns, ns));
  w.EndMessage();
  // the command stream runs at command_hz: a command is published when it changes (bit for bit)
  if (rows_ == 0 || std::memcmp(l.command, l.last_command, sizeof(l.command)) != 0) {
    WriteJointState(stamp, none, l.joint_names, l.command, nullptr, nullptr,
                    w.BeginMessage(l.joint_commands, ns, ns));
    w.EndMessage();
    std::memcpy(l.last_command, l.command, sizeof(l.command));
  }

  const double identity[4] = {0.0, 0.0, 0.0, 1.0};
  WritePoseStamped(stamp, config_.device_frame, row + l.stylus, identity,
                   w.BeginMessage(l.stylus_pose, ns, ns));
  w.EndMessage();
  WritePoseStamped(stamp, base, row + l.target, identity, w.BeginMessage(l.target_pose, ns, ns));
  w.EndMessage();
  // FK as quaternions: each link in its parent is X_PJ · Rot(axis, q) (SerialChain's
  // convention, core/kinematics/serial_chain.h), its translation the fixed X_PJ's
  Eigen::Quaterniond q_BL = Eigen::Quaterniond::Identity();
  for (int i = 0; i < kNumArmJoints; ++i) {
    const Eigen::Quaterniond q_PL =
        l.q_PJ[i] * Eigen::Quaterniond(Eigen::AngleAxisd(q[i], chain_.joint(i).axis_J));
    q_BL = q_BL * q_PL;
    double* r = l.transforms[i].rotation_xyzw;
    r[0] = RoundDerived(q_PL.x());
    r[1] = RoundDerived(q_PL.y());
    r[2] = RoundDerived(q_PL.z());
    r[3] = RoundDerived(q_PL.w());
  }
  const Eigen::Quaterniond q_BE_ = (q_BL * l.q_LE).normalized();
  const double q_BE[4] = {RoundDerived(q_BE_.x()), RoundDerived(q_BE_.y()), RoundDerived(q_BE_.z()),
                          RoundDerived(q_BE_.w())};
  WritePoseStamped(stamp, base, row + l.ee, q_BE, w.BeginMessage(l.ee_pose, ns, ns));
  w.EndMessage();

  const double zero[3] = {0.0, 0.0, 0.0};
  WriteWrenchStamped(stamp, base, row + l.contact, zero, w.BeginMessage(l.contact_wrench, ns, ns));
  w.EndMessage();
  WriteWrenchStamped(stamp, config_.device_frame, row + l.feedback, zero,
                     w.BeginMessage(l.feedback_wrench, ns, ns));
  w.EndMessage();

  WriteTfMessage(stamp, l.transforms.data(), l.transforms.size(), w.BeginMessage(l.tf, ns, ns));
  w.EndMessage();
  ++rows_;
}

void RunMcap::Commit(const McapMetadata& summary) {
  writer_->AddMetadata("teleop.summary", summary);
  writer_->Commit();
}

}  // namespace teleop::app
