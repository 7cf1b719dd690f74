// RunMcap: log rows (any values, NaN and infinities too) → run.mcap → the same rows back, decoded
// here by hand from the CDR; the topics, frames, QoS metadata and the summary record.
#include "app/run/run_mcap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>

#include "app/build_info.h"
#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/report/ros2_messages.h"
#include "app/run/scenario_runner.h"
#include "app/run/tick_log.h"
#include "app/scenario/scenario_loader.h"
#include "tests/app/mcap_test_reader.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

// reads CDR as @foxglove/cdr does: alignment from after the 4-byte header
class CdrReader {
 public:
  explicit CdrReader(const std::vector<std::uint8_t>& b) : b_(b) {
    EXPECT_EQ(std::vector<std::uint8_t>(b.begin(), b.begin() + 4),
              (std::vector<std::uint8_t>{0, 1, 0, 0}));
  }
  template <typename T>
  T Get() {
    at_ += (sizeof(T) - at_ % sizeof(T)) % sizeof(T);
    T v;
    std::memcpy(&v, b_.data() + 4 + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::string String() {
    const auto n = Get<std::uint32_t>();
    std::string s(reinterpret_cast<const char*>(b_.data() + 4 + at_), n - 1);
    EXPECT_EQ(b_[4 + at_ + n - 1], 0);
    at_ += n;
    return s;
  }
  bool AtEnd() const { return 4 + at_ == b_.size(); }

 private:
  const std::vector<std::uint8_t>& b_;
  std::size_t at_{0};
};

bool Same(double a, double b) { return std::memcmp(&a, &b, 8) == 0; }

struct Fixture {
  SerialChain chain = LoadUrdfChain(SourceTreeRoot() + "/models/vx300s/vx300s.urdf");
  TickLog log{chain};
  std::vector<std::string> columns = log.columns();
  std::size_t Col(const std::string& name) const {
    return std::find(columns.begin(), columns.end(), name) - columns.begin();
  }
};

TEST(RunMcap, AnyRowsReadBackExactly) {
  Fixture f;
  const std::string dir = ::testing::TempDir() + "/run_mcap_test/rows";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string path = dir + "/run.mcap";
  RunMcapConfig config;
  config.robot_description = "<robot name=\"x\"/>";
  config.link_frames = {"l1", "l2", "l3", "l4", "l5", "l6"};
  config.writer.library = "teleop test";
  config.writer.chunk_bytes = 16 * 1024;  // many chunks
  const std::size_t n = f.columns.size();
  std::vector<std::vector<double>> rows(700, std::vector<double>(n));
  std::mt19937 random(3);
  std::uniform_real_distribution<double> uniform(-4.0, 4.0);
  const double specials[] = {std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::infinity(), -0.0, 1e-310};
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (std::size_t c = 0; c < n; ++c) {
      rows[r][c] = (r * n + c) % 37 == 0 ? specials[(r + c) % 4] : uniform(random);
    }
    rows[r][f.Col("t")] = 0.001 * r;
    // the command changes every 25th row
    for (const RevoluteJoint& j : f.chain.joints()) {
      rows[r][f.Col("q_cmd/" + j.name)] = std::floor(r / 25.0) * 0.01;
    }
  }
  {
    RunMcap mcap(path, f.chain, f.columns, config);
    mcap.WriteInBackground();
    for (const auto& row : rows) mcap.WriteRow(row.data(), row.size());
    EXPECT_THROW(mcap.WriteRow(rows[0].data(), n - 1), std::invalid_argument);
    mcap.Commit({{"tracking.rmse_m", "0.25"}});
  }
  const test::McapContents m = test::ReadMcapFile(path);
  EXPECT_EQ(m.profile, "ros2");
  EXPECT_EQ(m.metadata.at("teleop.summary").at("tracking.rmse_m"), "0.25");
  EXPECT_EQ(m.metadata.at("rosbag2").at("ROS_DISTRO"), "humble");
  std::map<std::string, std::uint16_t> channel;
  for (const auto& [id, topic] : m.channel_topics) {
    channel[topic] = id;
    const std::string& qos = m.channel_metadata.at(id).at("offered_qos_profiles");
    EXPECT_NE(qos.find(topic == "/robot_description" ? "durability: 1\n" : "durability: 2\n"),
              std::string::npos)
        << topic;
  }
  EXPECT_EQ(channel.size(), 9u);
  EXPECT_GT(m.chunk_compressions.size(), 20u);
  std::map<std::uint16_t, std::vector<const test::McapMessage*>> by;
  for (const test::McapMessage& msg : m.messages) by[msg.channel].push_back(&msg);
  ASSERT_EQ(by[channel["/robot_description"]].size(), 1u);
  {
    CdrReader cdr(by[channel["/robot_description"]][0]->data);
    EXPECT_EQ(cdr.String(), config.robot_description);
  }
  ASSERT_EQ(by[channel["/joint_commands"]].size(), 28u);  // 700 / 25
  for (const char* topic : {"/joint_states", "/stylus/pose", "/target/pose", "/ee/pose",
                            "/contact/wrench", "/feedback/wrench", "/tf"}) {
    ASSERT_EQ(by[channel[topic]].size(), rows.size()) << topic;
  }

  auto header = [](CdrReader* cdr, std::uint64_t ns) {
    const Ros2Time stamp = Ros2TimeFromNanoseconds(ns);
    EXPECT_EQ(cdr->Get<std::int32_t>(), stamp.sec);
    EXPECT_EQ(cdr->Get<std::uint32_t>(), stamp.nanosec);
    return cdr->String();
  };
  auto doubles = [](CdrReader* cdr, const double* want, int count, const char* what) {
    for (int k = 0; k < count; ++k) {
      const double v = cdr->Get<double>();
      EXPECT_TRUE(Same(v, want[k])) << what << " " << k << ": " << v << " != " << want[k];
    }
  };
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const double* row = rows[r].data();
    const std::uint64_t ns = NanosecondsFromSeconds(row[f.Col("t")]);
    {
      const test::McapMessage& msg = *by[channel["/joint_states"]][r];
      EXPECT_EQ(msg.log_time, ns);
      EXPECT_EQ(msg.sequence, r);
      CdrReader cdr(msg.data);
      EXPECT_EQ(header(&cdr, ns), "");
      ASSERT_EQ(cdr.Get<std::uint32_t>(), 6u);
      for (const RevoluteJoint& j : f.chain.joints()) EXPECT_EQ(cdr.String(), j.name);
      for (const char* group : {"q/", "qd/", "effort/"}) {
        ASSERT_EQ(cdr.Get<std::uint32_t>(), 6u);
        for (const RevoluteJoint& j : f.chain.joints()) {
          doubles(&cdr, row + f.Col(group + j.name), 1, group);
        }
      }
      EXPECT_TRUE(cdr.AtEnd());
    }
    for (const auto& [topic, column, frame] :
         {std::tuple{"/stylus/pose", "stylus/x", "haptic_device"},
          std::tuple{"/target/pose", "target/x", "base_link"},
          std::tuple{"/ee/pose", "ee/x", "base_link"}}) {
      CdrReader cdr(by[channel[topic]][r]->data);
      EXPECT_EQ(header(&cdr, ns), frame);
      doubles(&cdr, row + f.Col(column), 3, topic);
      double q[4];
      for (double& v : q) v = cdr.Get<double>();
      if (std::string(topic) != "/ee/pose") {
        const double identity[4] = {0, 0, 0, 1};
        for (int k = 0; k < 4; ++k) EXPECT_EQ(q[k], identity[k]);
      }
    }
    for (const auto& [topic, column, frame] :
         {std::tuple{"/contact/wrench", "contact/fx", "base_link"},
          std::tuple{"/feedback/wrench", "feedback/x", "haptic_device"}}) {
      CdrReader cdr(by[channel[topic]][r]->data);
      EXPECT_EQ(header(&cdr, ns), frame);
      doubles(&cdr, row + f.Col(column), 3, topic);
      const double zero[3] = {0, 0, 0};
      doubles(&cdr, zero, 3, topic);
    }
    {
      CdrReader cdr(by[channel["/tf"]][r]->data);
      ASSERT_EQ(cdr.Get<std::uint32_t>(), 7u);
      const std::vector<std::string> frames = {"base_link", "l1", "l2", "l3",
                                               "l4",        "l5", "l6", "ee_gripper_link"};
      for (int k = 0; k < 7; ++k) {
        EXPECT_EQ(header(&cdr, ns), frames[k]);
        EXPECT_EQ(cdr.String(), frames[k + 1]);
        for (int v = 0; v < 7; ++v) cdr.Get<double>();
      }
      EXPECT_TRUE(cdr.AtEnd());
    }
  }
  // the command in force at each row is that row's
  const auto& commands = by[channel["/joint_commands"]];
  for (std::size_t k = 0; k < commands.size(); ++k) {
    EXPECT_EQ(commands[k]->log_time, NanosecondsFromSeconds(0.001 * 25 * k));
    CdrReader cdr(commands[k]->data);
    header(&cdr, commands[k]->log_time);
    ASSERT_EQ(cdr.Get<std::uint32_t>(), 6u);
    for (int j = 0; j < 6; ++j) cdr.String();
    ASSERT_EQ(cdr.Get<std::uint32_t>(), 6u);
    const double* row = rows[25 * k].data();
    for (const RevoluteJoint& j : f.chain.joints()) {
      doubles(&cdr, row + f.Col("q_cmd/" + j.name), 1, "q_cmd");
    }
    EXPECT_EQ(cdr.Get<std::uint32_t>(), 0u);  // no velocity
    EXPECT_EQ(cdr.Get<std::uint32_t>(), 0u);  // no effort
  }
}

TEST(RunMcap, TfComposesToTheChainsForwardKinematics) {
  Fixture f;
  const std::string dir = ::testing::TempDir() + "/run_mcap_test/tf";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<double> row(f.columns.size(), 0.0);
  JointVector q;
  q << 0.3, -0.4, 0.5, 0.6, -0.7, 0.8;
  for (int i = 0; i < kNumArmJoints; ++i) row[f.Col("q/" + f.chain.joint(i).name)] = q[i];
  {
    RunMcap mcap(dir + "/run.mcap", f.chain, f.columns, RunMcapConfig{});
    mcap.WriteRow(row.data(), row.size());
    mcap.Commit({});
  }
  const test::McapContents m = test::ReadMcapFile(dir + "/run.mcap");
  std::uint16_t tf = 0, ee = 0;
  for (const auto& [id, topic] : m.channel_topics) {
    if (topic == "/tf") tf = id;
    if (topic == "/ee/pose") ee = id;
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Eigen::Quaterniond q_ee = Eigen::Quaterniond::Identity();
  for (const test::McapMessage& msg : m.messages) {
    CdrReader cdr(msg.data);
    if (msg.channel == tf) {
      const auto n = cdr.Get<std::uint32_t>();
      for (std::uint32_t k = 0; k < n; ++k) {
        cdr.Get<std::int32_t>();
        cdr.Get<std::uint32_t>();
        cdr.String();
        cdr.String();
        Eigen::Vector3d p;
        for (int i = 0; i < 3; ++i) p[i] = cdr.Get<double>();
        double r[4];
        for (double& v : r) v = cdr.Get<double>();
        X = X * (Eigen::Translation3d(p) * Eigen::Quaterniond(r[3], r[0], r[1], r[2]));
      }
    } else if (msg.channel == ee) {
      cdr.Get<std::int32_t>();
      cdr.Get<std::uint32_t>();
      cdr.String();
      for (int i = 0; i < 3; ++i) cdr.Get<double>();
      double r[4];
      for (double& v : r) v = cdr.Get<double>();
      q_ee = Eigen::Quaterniond(r[3], r[0], r[1], r[2]);
    }
  }
  const Eigen::Isometry3d X_BE = f.chain.Forward(q);
  EXPECT_LT((X.translation() - X_BE.translation()).norm(), 1e-9);
  EXPECT_LT((X.linear() - X_BE.linear()).norm(), 1e-9);
  EXPECT_LT((q_ee.toRotationMatrix() - X_BE.linear()).norm(), 1e-9);
}

TEST(RunMcap, AMissingColumnIsNamed) {
  Fixture f;
  std::vector<std::string> columns = f.columns;
  columns.erase(columns.begin() + static_cast<long>(f.Col("qd/elbow")));
  try {
    RunMcap mcap(::testing::TempDir() + "/run_mcap_missing.mcap", f.chain, columns, {});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("qd/elbow"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(::testing::TempDir() + "/run_mcap_missing.mcap.partial"));
}

TEST(RunMcap, TheChildLinksComeFromTheUrdf) {
  Fixture f;
  std::ifstream in(SourceTreeRoot() + "/models/vx300s/vx300s.urdf");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(UrdfChildLinks(text, f.chain),
            (std::vector<std::string>{"shoulder_link", "upper_arm_link", "upper_forearm_link",
                                      "lower_forearm_link", "wrist_link", "gripper_link"}));
}

}  // namespace
}  // namespace teleop::app

namespace teleop::app {
namespace {

TEST(RunMcap, ARunWritesItBesideTheLogAndNoMcapRemovesAnEarlierOne) {
  const std::string dir = ::testing::TempDir() + "/run_mcap_test/run";
  fs::remove_all(dir);
  const Scenario scenario =
      LoadScenario(SourceTreeRoot() + "/scenarios/box_press.yaml", {"duration_s=0.05"});
  RunOptions options;
  options.out_dir = dir;
  options.plots = false;
  options.mcap_compression = McapCompression::kLz4;
  const RunResult result = RunScenario(scenario, options);
  const test::McapContents m = test::ReadMcapFile(dir + "/run.mcap");
  EXPECT_EQ(m.chunk_compressions.front(), "lz4");
  EXPECT_EQ(m.library, std::string("teleop ") + BuildVersion());
  // 50 rows of 7 topics, the commands, the URDF
  std::size_t joint_states = 0;
  for (const test::McapMessage& msg : m.messages) joint_states += msg.channel == 0;
  EXPECT_EQ(joint_states, 50u);
  const std::map<std::string, std::string>& summary = m.metadata.at("teleop.summary");
  EXPECT_EQ(summary.at("scenario"), "box_press");
  EXPECT_EQ(summary.at("ticks"), "50");
  EXPECT_EQ(summary.at("interrupted"), "false");
  EXPECT_EQ(std::stod(summary.at("tracking.rmse_m")),
            FigureValue(result.figures, "tracking.rmse_m"));

  options.mcap = false;
  RunScenario(scenario, options);
  EXPECT_TRUE(fs::exists(dir + "/log.csv"));
  EXPECT_FALSE(fs::exists(dir + "/run.mcap"));
}

}  // namespace
}  // namespace teleop::app
