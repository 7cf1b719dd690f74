// `teleop run --backend hardware` end to end, against the emulated Dynamixel bus: the same outputs
// as a simulated run plus the bus's figures, goals on the bus, and clear errors for a missing
// port, a servo lost mid-run and a render request.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "app/cli/cli.h"
#include "app/hardware/dynamixel_control_table.h"
#include "app/model/urdf_chain_loader.h"
#include "app/run/rig_model.h"
#include "app/scenario/scenario_loader.h"
#include "tests/support/dynamixel_emulator.h"
#include "tests/support/run_cli.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

using testing::DynamixelEmulator;
using testing::DynamixelEmulatorOptions;
using testing::RunTeleop;

// a short free-space circle in front of the arm, no expectations
constexpr const char* kScenario = R"(name: dxl_emulated
duration_s: 0.3
robot:
  q_initial: [0, -0.543559, 0.935556, 0, -0.391997, 0]
  timeout_s: 0.05
master:
  source: synthetic
  synthetic: {kind: circle, radius_m: 0.03, frequency_hz: 0.25, axis: [0, 0, 1]}
ik: {k_t_per_s: 20, k_r_per_s: 20}
)";

DynamixelEmulatorOptions StartingWhereTheScenarioSays() {
  DynamixelEmulatorOptions o;
  o.q_initial << 0, -0.543559, 0.935556, 0, -0.391997, 0;
  return o;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string FirstLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

// every "key": of a JSON text, in order
std::vector<std::string> Keys(const std::string& json) {
  std::vector<std::string> keys;
  const std::regex key("\"([A-Za-z0-9_]+)\":");
  for (auto it = std::sregex_iterator(json.begin(), json.end(), key); it != std::sregex_iterator();
       ++it) {
    keys.push_back((*it)[1]);
  }
  return keys;
}

double Number(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\":");
  return at == std::string::npos ? -1.0 : std::stod(json.substr(at + key.size() + 3));
}

TEST(DynamixelRunTest, AHardwareRunOnTheEmulatedBusWritesWhatASimulatedRunWrites) {
  const std::string scenario = testing::WriteTempFile("dxl_emulated.yaml", kScenario);
  const std::string sim_out = ::testing::TempDir() + "/dxl_run_sim";
  const std::string hw_out = ::testing::TempDir() + "/dxl_run_hw";
  const testing::CliResult sim =
      RunTeleop({"run", scenario, "--out", sim_out, "--quiet", "--no-plots"});
  ASSERT_EQ(sim.code, kExitOk) << sim.err;

  DynamixelEmulator emulator(StartingWhereTheScenarioSays());
  const testing::CliResult hw =
      RunTeleop({"run", scenario, "--out", hw_out, "--quiet", "--no-plots", "--backend", "hardware",
                 "--set", "robot.port=" + emulator.port()});
  ASSERT_EQ(hw.code, kExitOk) << hw.err;
  for (const char* file : {"log.csv", "summary.json", "scenario.resolved.yaml"}) {
    EXPECT_TRUE(std::filesystem::exists(hw_out + "/" + file)) << file;
  }
  EXPECT_EQ(FirstLine(hw_out + "/log.csv"), FirstLine(sim_out + "/log.csv"));
  const std::string summary = Slurp(hw_out + "/summary.json");
  // the same figures, plus the bus's and the wall-clock pacer's groups that every live run has
  std::vector<std::string> live = Keys(Slurp(sim_out + "/summary.json"));
  live.insert(
      std::find(live.begin(), live.end(), "warnings"),
      {"dynamixel", "state_reads", "missed_reads", "retries", "bad_crc", "timeouts", "wrong_id",
       "malformed", "away", "restarts", "longest_away_s", "pacer", "overruns", "realtime"});
  EXPECT_EQ(Keys(summary), live);
  // a clean bus: 100 Hz state reads for 0.3 s, nothing failed
  EXPECT_GE(Number(summary, "state_reads"), 25.0);
  for (const char* figure :
       {"missed_reads", "retries", "bad_crc", "timeouts", "away", "restarts"}) {
    EXPECT_EQ(Number(summary, figure), 0.0) << figure;
  }
  EXPECT_EQ(Number(summary, "ticks"), 300.0);
  // paced on the wall clock: the run cannot be faster than real time
  EXPECT_LE(Number(summary, "real_time_factor"), 1.01);
  EXPECT_GT(Number(summary, "real_time_factor"), 0.0);
  // the goals went out as Sync Writes of 108..119 (40 Hz for 0.3 s, and Activate's)
  EXPECT_GE(emulator.goal_sync_writes(), 10);
  EXPECT_GE(emulator.Count(DxlInstruction::kSyncRead), 10);
  // the arm holds with torque on after the run
  for (int id = 1; id <= 9; ++id) EXPECT_EQ(emulator.Register(id, kDxlTorqueEnable), 1u) << id;
  EXPECT_NE(Slurp(hw_out + "/scenario.resolved.yaml").find("backend: hardware"), std::string::npos);
}

TEST(DynamixelRunTest, TheRealArmTakesItsServoModelFromTheMjcf) {
  const std::string path = testing::WriteTempFile("dxl_rig.yaml", kScenario);
  DynamixelEmulator emulator(StartingWhereTheScenarioSays());
  Scenario scenario =
      LoadScenario(path, {"robot.backend=hardware", "robot.port=" + emulator.port()});
  {
    // read from the scene's actuators and joints, never simulated
    const std::shared_ptr<const RigModel> rig = RigModel::Build(scenario);
    EXPECT_EQ(rig->mj_model(), nullptr);
    const RobotTable& table = rig->robot_table();
    EXPECT_EQ(table.servo_stiffness_n_m_per_rad, kVx300sServoStiffness_n_m_per_rad);
    EXPECT_EQ(table.servo_damping_n_m_s_per_rad, kVx300sServoDamping_n_m_s_per_rad);
    // models/vx300s/vx300s.xml: XM540-W270 48.80 N·m/rad, two on shoulder and elbow, XM430 18.88
    EXPECT_EQ(table.servo_stiffness_n_m_per_rad[1], 97.60);
    EXPECT_EQ(table.servo_damping_n_m_s_per_rad[5], 0.851);
    // the pipeline gets the same servo model
    EXPECT_EQ(rig->pipeline_config().servo_stiffness_n_m_per_rad,
              table.servo_stiffness_n_m_per_rad);
  }
  // without a model the same numbers come from the constants
  scenario.robot.model.clear();
  const std::shared_ptr<const RigModel> rig = RigModel::Build(scenario);
  EXPECT_EQ(rig->robot_table().servo_stiffness_n_m_per_rad, kVx300sServoStiffness_n_m_per_rad);
  EXPECT_EQ(rig->robot_table().servo_damping_n_m_s_per_rad, kVx300sServoDamping_n_m_s_per_rad);
}

TEST(DynamixelRunTest, AMissingPortExitsThreeNamingThePath) {
  const std::string scenario = testing::WriteTempFile("dxl_missing.yaml", kScenario);
  const std::string port = testing::TestTempDir() + "/ttyUSB7";  // nothing is there
  const testing::CliResult r =
      RunTeleop({"run", scenario, "--out", ::testing::TempDir() + "/dxl_missing", "--quiet",
                 "--backend", "hardware", "--set", "robot.port=" + port});
  EXPECT_EQ(r.code, kExitDeviceError);
  EXPECT_NE(r.err.find(port), std::string::npos) << r.err;
}

TEST(DynamixelRunTest, AServoLostMidRunStopsItWithTheServoNamed) {
  const std::string scenario = testing::WriteTempFile("dxl_lost.yaml", kScenario);
  const std::string out = ::testing::TempDir() + "/dxl_lost";
  DynamixelEmulator emulator(StartingWhereTheScenarioSays());
  emulator.MakeAbsentAfterSyncReads(4, 5);  // Activate's and four state reads, then the elbow goes
  const testing::CliResult r =
      RunTeleop({"run", scenario, "--out", out, "--quiet", "--no-plots", "--backend", "hardware",
                 "--set", "robot.port=" + emulator.port()});
  EXPECT_EQ(r.code, kExitDeviceError);
  EXPECT_NE(r.err.find("servo ID 4 (elbow)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Sync Read"), std::string::npos) << r.err;
  // after holding for servo_lost_s (2 s by default) without a state
  EXPECT_NE(r.err.find("servo_lost_s"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out + "/summary.json"));
  EXPECT_FALSE(std::filesystem::exists(out + "/log.csv"));
  // it holds: the goals stay where the arm was last read, torque on
  for (int id : {1, 2, 6}) EXPECT_EQ(emulator.Register(id, kDxlTorqueEnable), 1u) << id;
}

TEST(DynamixelRunTest, RenderingNeedsTheSimulation) {
  const std::string scenario = testing::WriteTempFile("dxl_render.yaml", kScenario);
  // a port in this test's own folder: were the check ever late, nothing real would be opened
  testing::CliResult r = RunTeleop({"run", scenario, "--out", ::testing::TempDir() + "/dxl_render",
                                    "--render", "--backend", "hardware", "--set",
                                    "robot.port=" + testing::TestTempDir() + "/tty"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("--render: rendering needs the simulation"), std::string::npos) << r.err;
  r = RunTeleop(
      {"validate", scenario, "--set", "robot.backend=hardware", "--set", "render.enabled=true"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("render.enabled: rendering needs the simulation"), std::string::npos)
      << r.err;
}

TEST(DynamixelRunTest, BusSettingsAreValidatedInTheScenario) {
  const std::string scenario = testing::WriteTempFile("dxl_settings.yaml", kScenario);
  testing::CliResult r = RunTeleop({"validate", scenario, "--set", "robot.baud=12345"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("robot.baud: expected one of 9600"), std::string::npos) << r.err;
  r = RunTeleop({"validate", scenario, "--set", "robot.timeout_s=0"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("robot.timeout_s"), std::string::npos) << r.err;
  r = RunTeleop({"validate", scenario, "--set", "robot.max_retries=11"});
  EXPECT_NE(r.err.find("robot.max_retries"), std::string::npos) << r.err;
  r = RunTeleop(
      {"validate", scenario, "--set", "robot.backend=hardware", "--set", "robot.port=\"\""});
  EXPECT_NE(r.err.find("robot.port: expected the serial device"), std::string::npos) << r.err;
  EXPECT_EQ(RunTeleop({"validate", scenario, "--set", "robot.state_period_s=0.02", "--set",
                       "robot.stale_command_s=1", "--set", "robot.torque_off_on_deactivate=true"})
                .code,
            kExitOk);
}

}  // namespace
}  // namespace teleop::app
