#pragma once
/// RunMcap: a run's log rows as ROS 2 topics in an MCAP file (run.mcap beside log.csv), so that
/// Foxglove opens it and `ros2 bag play` replays it. Profile "ros2": schemas "ros2msg",
/// messages CDR (app/report/ros2_messages.h); channel metadata as rosbag2's MCAP storage plugin
/// writes it (ros2/rosbag2, rosbag2_storage_mcap/src/mcap_storage.cpp): offered_qos_profiles, a
/// YAML list of QoS profiles in the integer form of rosbag2's Rosbag2QoS encoder (history 1 =
/// keep_last, reliability 1 = reliable, durability 1 = transient_local / 2 = volatile,
/// liveliness 1 = automatic; zero durations = the default), plus a Metadata record "rosbag2"
/// with ROS_DISTRO.
///
/// Topics (stamps and log times = the row's t, simulated time; frames: B = the chain's base
/// frame, named after its URDF link; D = the haptic device's frame, `device_frame`):
///   /joint_states       sensor_msgs/msg/JointState  q/<joint>, qd/<joint>, effort/<joint>
///   /joint_commands     sensor_msgs/msg/JointState  q_cmd/<joint> (position only), with the
///                       first row and then when it changes (bit for bit): the command stream
///                       runs at command_hz, and each command holds until the next
///   /stylus/pose        geometry_msgs/msg/PoseStamped  stylus/x|y|z in D
///   /target/pose        geometry_msgs/msg/PoseStamped  target/x|y|z in B
///   /ee/pose            geometry_msgs/msg/PoseStamped  ee/x|y|z in B, orientation FK(q) in B
///   /contact/wrench     geometry_msgs/msg/WrenchStamped  contact/fx|fy|fz in B, torque 0
///   /feedback/wrench    geometry_msgs/msg/WrenchStamped  feedback/x|y|z in D, torque 0
///   /tf                 tf2_msgs/msg/TFMessage  base → link of joint 1 → ... → link of joint 6
///                       → tip: SerialChain's X_PJ·Rot(axis, q) per joint and X_LE
///   /robot_description  std_msgs/msg/String  the URDF, once at t = 0 (transient_local, as
///                       robot_state_publisher offers it)
/// The stylus and the target are positions only: their orientation is the identity quaternion.
/// What the file derives from FK (/tf, /ee/pose's orientation) is rounded to 37 significant bits
/// (2^-37 relative), which halves its compressed size; the log's columns are stored exact.
/// The summary goes into a Metadata record "teleop.summary" at Commit.
///
/// WriteRow takes any sequence of rows with the columns given at construction; each value is
/// stored as the same double (non-finite values too), so the file reads back to the rows
/// (stamps: NanosecondsFromSeconds(t); q_cmd: the last /joint_commands at or before the row).

#include <memory>
#include <string>
#include <vector>

#include "app/report/mcap_writer.h"
#include "core/kinematics/serial_chain.h"

namespace teleop::app {

struct RunMcapConfig {
  McapWriterOptions writer;
  /// /robot_description's text (the URDF)
  std::string robot_description;
  /// the frame of each joint's child link, base to tip (6 names; UrdfChildLinks,
  /// app/model/urdf_chain_loader.h); empty: the joint names
  std::vector<std::string> link_frames;
  std::string device_frame{"haptic_device"};
  std::string ros_distro{"humble"};
};

class RunMcap {
 public:
  /// Opens `path` (AtomicFile) and writes the schemas, channels, the "rosbag2" metadata and
  /// /robot_description. `columns`: the rows' columns (TickLog's); those named in the file
  /// comment must be there. Throws OutputError, or std::invalid_argument naming a missing column.
  RunMcap(const std::string& path, const SerialChain& chain,
          const std::vector<std::string>& columns, RunMcapConfig config);
  ~RunMcap();

  /// Compression and writing on a thread of their own (McapWriter::WriteInBackground).
  void WriteInBackground();
  /// One row: `count` must be columns().size() (std::invalid_argument otherwise). No
  /// allocation once the chunk buffers have grown.
  void WriteRow(const double* row, std::size_t count);
  /// Writes the metadata record "teleop.summary" (`summary`), and completes the file under its
  /// final name. Throws OutputError.
  void Commit(const McapMetadata& summary);

  std::size_t rows() const { return rows_; }

 private:
  struct Layout;
  const SerialChain& chain_;
  RunMcapConfig config_;
  std::unique_ptr<McapWriter> writer_;
  std::unique_ptr<Layout> layout_;
  std::size_t num_columns_;
  std::size_t rows_{0};
};

}  // namespace teleop::app
