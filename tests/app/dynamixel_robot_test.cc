// The real-arm backend against the emulated bus (manual clock): configuration checks and modes,
// goals along the servo profile, reverse joints, shadows, effort, limits, and holding on
// non-finite, stale and failed commands; holding while a servo is away, and setting up again a
// servo that restarted.
#include "app/hardware/dynamixel_robot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "app/hardware/device_error.h"
#include "app/hardware/dynamixel_control_table.h"
#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "core/command/time_profile.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/dynamixel_emulator.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

using testing::DynamixelEmulator;
using testing::DynamixelEmulatorOptions;

constexpr double kTick = 2.0 * M_PI / 4096.0;  // 4096 per turn: 0.00153398 rad per tick
// the primary servo of each joint and its shadow (Interbotix vx300s.yaml)
constexpr int kPrimary[6] = {1, 2, 4, 6, 7, 8};

// the 'home' keyframe of MuJoCo Menagerie's trossen_vx300s/vx300s.xml
JointVector Home() { return (JointVector() << 0.0, -0.96, 1.16, 0.0, -0.3, 0.0).finished(); }

std::int32_t Ticks(double q) { return static_cast<std::int32_t>(std::lround(q / kTick + 2048.0)); }

class DynamixelRobotTest : public ::testing::Test {
 protected:
  static DynamixelEmulatorOptions Options(std::uint8_t firmware = 46) {
    DynamixelEmulatorOptions o;
    o.manual_clock = true;
    o.q_initial = Home();
    o.firmware_version = firmware;
    return o;
  }

  DynamixelRobotTest() : chain_(LoadUrdfChain(DefaultUrdfPath())), emulator_(Options()) {}

  DynamixelRobotConfig Config() const {
    DynamixelRobotConfig c;
    c.port = emulator_.port();
    c.timeout_s = 0.05;
    c.profile.moving_time_s = 0.1;
    c.profile.accel_time_s = 0.05;
    c.stale_command_s = 0.2;
    return c;
  }

  static JointCommand Command(const JointVector& q, double moving_s = 0.1, double accel_s = 0.05) {
    JointCommand c;
    c.issued = true;
    c.q_goal = q;
    c.moving_time_s = moving_s;
    c.accel_time_s = accel_s;
    return c;
  }

  std::string ConfigureError(DynamixelRobot* robot) {
    try {
      robot->Configure();
    } catch (const DeviceError& e) {
      return e.what();
    }
    return "(no DeviceError)";
  }

  // the emulator's goal registers equal the present positions: the arm holds
  void ExpectHolding() {
    for (int id : kPrimary) {
      EXPECT_EQ(static_cast<std::int32_t>(emulator_.Register(id, kDxlGoalPosition)),
                emulator_.PresentPosition(id))
          << "servo " << id;
    }
  }

  SerialChain chain_;
  DynamixelEmulator emulator_;
};

TEST_F(DynamixelRobotTest, ConfigureSetsTimeBasedProfilesAndPositionMode) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  for (int id = 1; id <= 9; ++id) {
    // vx300s.yaml: reverse on shoulder (2), elbow (4), wrist_angle (7); + 4 time-based (ROBOTIS
    // e-Manual, Control Table: Drive Mode (10), bit 2)
    const bool reverse = id == 2 || id == 4 || id == 7;
    EXPECT_EQ(emulator_.Register(id, kDxlDriveMode), reverse ? 5u : 4u) << id;
    EXPECT_EQ(emulator_.Register(id, kDxlOperatingMode), 3u) << id;
    // as Interbotix's set_trajectory_time: Profile Acceleration / Velocity = accel / moving [ms]
    EXPECT_EQ(emulator_.Register(id, kDxlProfileAcceleration), 50u) << id;
    EXPECT_EQ(emulator_.Register(id, kDxlProfileVelocity), 100u) << id;
    // the modes had to change, so torque went off
    EXPECT_EQ(emulator_.Register(id, kDxlTorqueEnable), 0u) << id;
  }
  EXPECT_EQ(emulator_.Count(DxlInstruction::kPing), 9);
}

TEST_F(DynamixelRobotTest, AWrongModelIsADeviceErrorNamingTheServo) {
  emulator_.SetRegister(8, kDxlModelNumber, 1120);
  DynamixelRobot robot(chain_, Config());
  const std::string error = ConfigureError(&robot);
  EXPECT_NE(error.find("serial port " + emulator_.port() +
                       ", servo ID 8 (wrist_rotate): model "
                       "number 1120, expected 1020 (XM430-W350)"),
            std::string::npos)
      << error;
}

TEST_F(DynamixelRobotTest, AnAbsentServoIsADeviceErrorNamingTheServo) {
  emulator_.SetAbsent(5, true);
  DynamixelRobot robot(chain_, Config());
  const std::string error = ConfigureError(&robot);
  EXPECT_NE(error.find("servo ID 5 (elbow_shadow): no status packet within 50 ms in reply to Ping "
                       "(3 attempts)"),
            std::string::npos)
      << error;
}

TEST_F(DynamixelRobotTest, SecondaryIdsAreChecked) {
  emulator_.SetRegister(3, kDxlSecondaryId, 255);
  DynamixelRobot robot(chain_, Config());
  std::string error = ConfigureError(&robot);
  EXPECT_NE(error.find("servo ID 3 (shoulder_shadow): Secondary ID is 255, expected 2"),
            std::string::npos)
      << error;
  emulator_.SetRegister(3, kDxlSecondaryId, 2);
  emulator_.SetRegister(6, kDxlSecondaryId, 4);
  error = ConfigureError(&robot);
  EXPECT_NE(error.find("servo ID 6 (forearm_roll): Secondary ID is 4, expected off"),
            std::string::npos)
      << error;
}

TEST_F(DynamixelRobotTest, OldFirmwareAndAMissingPortAreDeviceErrors) {
  DynamixelEmulator old(Options(41));
  DynamixelRobotConfig config = Config();
  config.port = old.port();
  DynamixelRobot robot(chain_, config);
  const std::string error = ConfigureError(&robot);
  EXPECT_NE(error.find("servo ID 1 (waist): firmware version 41 has no time-based profile"),
            std::string::npos)
      << error;
  config.port = testing::TestTempDir() + "/ttyDXL";  // nothing is there
  DynamixelRobot missing(chain_, config);
  const std::string path = ConfigureError(&missing);
  EXPECT_NE(path.find(config.port), std::string::npos) << path;
}

TEST_F(DynamixelRobotTest, ConfiguringAnArmThatIsSetUpKeepsItsTorque) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  robot.Deactivate();
  robot.Configure();  // modes already right: no EEPROM write, so no torque off (the arm would fall)
  for (int id = 1; id <= 9; ++id) EXPECT_EQ(emulator_.Register(id, kDxlTorqueEnable), 1u) << id;
}

TEST_F(DynamixelRobotTest, ActivateStartsFromThePresentPosition) {
  emulator_.SetRegister(1, kDxlGoalPosition, 3000);  // a stale goal from an earlier session
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  for (int id = 1; id <= 9; ++id) {
    EXPECT_EQ(emulator_.Register(id, kDxlTorqueEnable), 1u) << id;
    EXPECT_EQ(static_cast<std::int32_t>(emulator_.Register(id, kDxlGoalPosition)),
              emulator_.PresentPosition(id))
        << id;
  }
  emulator_.AdvanceTime(1.0);
  EXPECT_EQ(emulator_.PresentPosition(1), 2048);  // no jump towards 3000
}

TEST_F(DynamixelRobotTest, ReadsJointsAndEndEffectorWithoutContactSensing) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  RobotState state;
  ASSERT_TRUE(robot.Read(0.0, &state).ok());
  EXPECT_TRUE(state.valid);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(state.q[j], Home()[j], 0.5 * kTick) << j;
  EXPECT_TRUE(state.X_BE.isApprox(chain_.Forward(state.q), 1e-15));
  EXPECT_EQ(state.qdot, JointVector::Zero());
  EXPECT_EQ(state.effort, JointVector::Zero());
  EXPECT_EQ(state.f_contact_B, Eigen::Vector3d::Zero());
  EXPECT_FALSE(state.in_contact);
}

TEST_F(DynamixelRobotTest, AGoalIsReachedAlongTheTimeProfile) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  RobotState state;
  ASSERT_TRUE(robot.Read(0.0, &state).ok());
  JointVector goal;
  goal << 0.4, -0.6, 0.8, 0.3, 0.2, -0.5;
  ASSERT_TRUE(robot.Write(0.0, Command(goal)).ok());
  JointVector goal_quantized;
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(static_cast<std::int32_t>(emulator_.Register(kPrimary[j], kDxlGoalPosition)),
              Ticks(goal[j]))
        << j;
    EXPECT_EQ(emulator_.Register(kPrimary[j], kDxlProfileVelocity), 100u);
    EXPECT_EQ(emulator_.Register(kPrimary[j], kDxlProfileAcceleration), 50u);
    goal_quantized[j] = (Ticks(goal[j]) - 2048) * kTick;
  }
  EXPECT_EQ(emulator_.goal_sync_writes(), 2);  // Activate's and this one
  // the servo's trapezoid (ROBOTIS e-Manual, Control Table: Profile Velocity (112)), as the core
  // models it
  TimeProfile profile({0.1, 0.05});
  profile.Reset(0.0, state.q);
  profile.SetGoal(0.0, goal_quantized);
  for (const double t : {0.02, 0.05, 0.08, 0.11}) {
    emulator_.AdvanceTime(t - emulator_.now_s());
    ASSERT_TRUE(robot.Read(t, &state).ok());
    JointVector q, qdot;
    profile.Evaluate(t, &q, &qdot);
    for (int j = 0; j < 6; ++j) {
      EXPECT_NEAR(state.q[j], q[j], kTick) << "t " << t << " joint " << j;
      EXPECT_NEAR(state.qdot[j], qdot[j], 0.0240) << "t " << t << " joint " << j;  // one unit
    }
  }
  EXPECT_EQ(state.t_s, 0.11);
  for (int j = 0; j < 6; ++j) EXPECT_NEAR(state.q[j], goal[j], 0.5 * kTick) << j;
}

TEST_F(DynamixelRobotTest, ReverseJointsAreInvertedByTheServoItself) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  const double waist_horn = emulator_.PhysicalTicks(1);
  const double shoulder_horn = emulator_.PhysicalTicks(2);
  JointVector goal = Home();
  goal[0] += 0.3;
  goal[1] += 0.3;
  ASSERT_TRUE(robot.Write(0.0, Command(goal)).ok());
  // the same tick arithmetic for both; the reverse bit turns the shoulder's horn the other way
  EXPECT_EQ(static_cast<std::int32_t>(emulator_.Register(1, kDxlGoalPosition)), Ticks(goal[0]));
  EXPECT_EQ(static_cast<std::int32_t>(emulator_.Register(2, kDxlGoalPosition)), Ticks(goal[1]));
  emulator_.AdvanceTime(0.2);
  EXPECT_NEAR(emulator_.PhysicalTicks(1) - waist_horn, 0.3 / kTick, 1.0);
  EXPECT_NEAR(emulator_.PhysicalTicks(2) - shoulder_horn, -0.3 / kTick, 1.0);
  RobotState state;
  ASSERT_TRUE(robot.Read(0.2, &state).ok());
  EXPECT_NEAR(state.q[0], goal[0], 0.5 * kTick);
  EXPECT_NEAR(state.q[1], goal[1], 0.5 * kTick);  // read back with the URDF sign
}

TEST_F(DynamixelRobotTest, TheShadowsFollowTheirMasters) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  JointVector goal = Home();
  goal[1] = -0.2;
  goal[2] = 0.4;
  ASSERT_TRUE(robot.Write(0.0, Command(goal)).ok());
  for (const double dt : {0.03, 0.03, 0.1}) {
    emulator_.AdvanceTime(dt);
    for (const auto& [master, shadow] : {std::pair{2, 3}, std::pair{4, 5}}) {
      EXPECT_EQ(emulator_.Register(shadow, kDxlGoalPosition),
                emulator_.Register(master, kDxlGoalPosition));
      EXPECT_EQ(emulator_.PresentPosition(shadow), emulator_.PresentPosition(master));
      // mounted mirrored: the horns turn opposite ways
      EXPECT_NEAR(emulator_.PhysicalTicks(shadow), 4096.0 - emulator_.PhysicalTicks(master), 1e-9);
    }
  }
  EXPECT_EQ(emulator_.PresentPosition(3), Ticks(-0.2));
  EXPECT_EQ(emulator_.PresentPosition(5), Ticks(0.4));
}

TEST_F(DynamixelRobotTest, EffortIsCurrentTimesTorqueConstantTwiceForDualJoints) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  emulator_.SetPhysicalCurrent(1, 20);
  emulator_.SetPhysicalCurrent(2, -100);  // a reverse servo reports it as +100
  emulator_.SetPhysicalCurrent(8, 50);
  RobotState state;
  ASSERT_TRUE(robot.Read(0.0, &state).ok());
  // ROBOTIS e-Manual, XM540-W270 / XM430-W350: 2.69 mA per unit; stall 10.6 N·m / 4.4 A
  // (XM540-W270), 4.1 / 2.3 (XM430) at 12 V
  EXPECT_NEAR(state.effort[0], 20 * 2.69e-3 * 10.6 / 4.4, 1e-12);
  EXPECT_NEAR(state.effort[1], 100 * 2.69e-3 * 2 * 10.6 / 4.4, 1e-12);
  EXPECT_NEAR(state.effort[5], 50 * 2.69e-3 * 4.1 / 2.3, 1e-12);
  EXPECT_EQ(state.effort[2], 0.0);
}

TEST_F(DynamixelRobotTest, TheStateIsRefreshedAtMostEveryStatePeriod) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  RobotState state;
  ASSERT_TRUE(robot.Read(0.0, &state).ok());
  const long reads = emulator_.Count(DxlInstruction::kSyncRead);
  ASSERT_TRUE(robot.Write(0.0, Command(Home() + JointVector::Constant(0.1))).ok());
  emulator_.AdvanceTime(0.005);
  ASSERT_TRUE(robot.Read(0.005, &state).ok());
  EXPECT_EQ(emulator_.Count(DxlInstruction::kSyncRead), reads);  // the latest state, unchanged
  EXPECT_EQ(state.t_s, 0.0);
  ASSERT_TRUE(robot.Read(0.01, &state).ok());
  EXPECT_EQ(emulator_.Count(DxlInstruction::kSyncRead), reads + 1);
  EXPECT_EQ(state.t_s, 0.01);
  EXPECT_GT(state.qdot[0], 0.0);
}

TEST_F(DynamixelRobotTest, GoalsAreClampedToTheJointLimitsAndTheServoLimits) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  JointVector goal = Home();
  goal[1] = -3.0;
  goal[2] = 2.0;
  const Status s = robot.Write(0.0, Command(goal));
  EXPECT_EQ(s.code, StatusCode::kLimited);
  // shoulder: URDF lower limit −1.850049 rad (models/vx300s/vx300s.urdf) → tick 842
  EXPECT_EQ(emulator_.Register(2, kDxlGoalPosition), 842u);
  // elbow: the URDF upper limit 1.605703 rad would round to 3095, past the servo's 3094 (its Max
  // Position Limit, vx300s.yaml)
  EXPECT_EQ(emulator_.Register(4, kDxlGoalPosition), 3094u);
}

TEST_F(DynamixelRobotTest, ANonFiniteGoalIsRefusedAndTheArmHolds) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  RobotState state;
  ASSERT_TRUE(robot.Write(0.0, Command(Home() + JointVector::Constant(0.3), 1.0, 0.2)).ok());
  emulator_.AdvanceTime(0.5);
  ASSERT_TRUE(robot.Read(0.5, &state).ok());  // mid-move
  JointVector bad = Home();
  bad[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(robot.Write(0.5, Command(bad)).code, StatusCode::kNonFiniteInput);
  ExpectHolding();
  JointCommand bad_time = Command(Home());
  bad_time.moving_time_s = std::numeric_limits<double>::infinity();
  EXPECT_EQ(robot.Write(0.5, bad_time).code, StatusCode::kNonFiniteInput);
  ExpectHolding();
}

TEST_F(DynamixelRobotTest, AStaleCommandHolds) {
  DynamixelRobot robot(chain_, Config());  // stale_command_s 0.2
  robot.Configure();
  robot.Activate();
  RobotState state;
  ASSERT_TRUE(robot.Write(0.0, Command(Home() + JointVector::Constant(0.3), 1.0, 0.2)).ok());
  JointCommand none;
  EXPECT_TRUE(robot.Write(0.15, none).ok());
  EXPECT_FALSE(robot.holding());
  emulator_.AdvanceTime(0.3);
  ASSERT_TRUE(robot.Read(0.3, &state).ok());
  const long writes = emulator_.goal_sync_writes();
  EXPECT_EQ(robot.Write(0.3, none).code, StatusCode::kStaleInput);
  EXPECT_TRUE(robot.holding());
  ExpectHolding();
  EXPECT_EQ(emulator_.goal_sync_writes(), writes + 1);
  EXPECT_EQ(robot.Write(0.31, none).code, StatusCode::kStaleInput);
  EXPECT_EQ(emulator_.goal_sync_writes(), writes + 1);  // one hold, not one per tick
  // the next command moves again
  EXPECT_TRUE(robot.Write(0.32, Command(Home())).ok());
  EXPECT_FALSE(robot.holding());
}

TEST_F(DynamixelRobotTest, AFatalErrorHoldsAndIsReported) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  RobotState state;
  ASSERT_TRUE(robot.Write(0.0, Command(Home() + JointVector::Constant(0.3), 1.0, 0.2)).ok());
  emulator_.AdvanceTime(0.5);
  ASSERT_TRUE(robot.Read(0.5, &state).ok());
  std::int32_t read_at_half[6];
  for (int j = 0; j < 6; ++j) read_at_half[j] = emulator_.PresentPosition(kPrimary[j]);
  emulator_.InjectHardwareError(4, 0x20);  // the elbow overloads
  emulator_.AdvanceTime(0.1);
  const Status s = robot.Read(0.6, &state);
  EXPECT_EQ(s.code, StatusCode::kFailed);
  EXPECT_FALSE(state.valid);
  EXPECT_TRUE(robot.faulted());
  const std::string what = robot.DescribeFailure();
  EXPECT_NE(what.find("servo ID 4 (elbow): the servo reports a hardware error"), std::string::npos)
      << what;
  EXPECT_NE(what.find("overload"), std::string::npos) << what;
  // the others hold where they were last read
  for (int j = 0; j < 6; ++j) {
    if (kPrimary[j] == 4) continue;
    EXPECT_EQ(static_cast<std::int32_t>(emulator_.Register(kPrimary[j], kDxlGoalPosition)),
              read_at_half[j])
        << j;
  }
  EXPECT_EQ(robot.Write(0.61, Command(Home())).code, StatusCode::kFailed);
  EXPECT_EQ(robot.Read(0.62, &state).code, StatusCode::kFailed);
}

TEST_F(DynamixelRobotTest, AStateReadLostOnEveryAttemptHoldsAndTheNextReadGoesOn) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  RobotState state;
  ASSERT_TRUE(robot.Write(0.0, Command(Home() + JointVector::Constant(0.3), 1.0, 0.2)).ok());
  emulator_.AdvanceTime(0.5);
  ASSERT_TRUE(robot.Read(0.5, &state).ok());
  emulator_.DropNextReplies(3 * 6);  // every reply of three attempts
  const Status s = robot.Read(0.51, &state);
  EXPECT_EQ(s.code, StatusCode::kStaleInput);
  EXPECT_STREQ(s.detail, "DynamixelRobot: a servo is away, holding");
  EXPECT_FALSE(state.valid);
  EXPECT_FALSE(robot.faulted());
  EXPECT_TRUE(robot.away());
  // held where last read, and no command goes out while away
  std::int32_t held[6];
  for (int j = 0; j < 6; ++j) {
    held[j] = static_cast<std::int32_t>(emulator_.Register(kPrimary[j], kDxlGoalPosition));
  }
  EXPECT_EQ(robot.Write(0.511, Command(Home())).code, StatusCode::kStaleInput);
  for (int j = 0; j < 6; ++j) {
    EXPECT_EQ(static_cast<std::int32_t>(emulator_.Register(kPrimary[j], kDxlGoalPosition)),
              held[j]);
  }
  // in between, the last state is not passed off as now's
  EXPECT_EQ(robot.Read(0.515, &state).code, StatusCode::kStaleInput);
  EXPECT_FALSE(state.valid);
  // the next read, a state period later, is good again; nothing had restarted
  EXPECT_TRUE(robot.Read(0.52, &state).ok());
  EXPECT_TRUE(state.valid);
  EXPECT_FALSE(robot.away());
  EXPECT_EQ(robot.counters().missed_reads, 1);
  EXPECT_EQ(robot.counters().away, 1);
  EXPECT_EQ(robot.counters().restarts, 0);
  EXPECT_TRUE(robot.warnings().empty());
  EXPECT_EQ(robot.bus()->counters().timeouts, 3);
  EXPECT_EQ(robot.bus()->retries(), 2);
  EXPECT_TRUE(robot.Write(0.53, Command(Home())).ok());
}

TEST_F(DynamixelRobotTest, ARestartedServoIsSetUpAgainWithoutAJumpAndTheRunGoesOn) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  RobotState state;
  ASSERT_TRUE(robot.Write(0.0, Command(Home() + JointVector::Constant(0.3), 1.0, 0.2)).ok());
  emulator_.AdvanceTime(0.5);
  ASSERT_TRUE(robot.Read(0.5, &state).ok());
  const std::int32_t elbow_at = emulator_.PresentPosition(4);
  emulator_.RebootServo(4, 1.0);  // a power blip: silent for 1 s, then torque off, RAM reset
  EXPECT_EQ(emulator_.Register(4, kDxlTorqueEnable), 0u);
  EXPECT_EQ(emulator_.Register(4, kDxlProfileVelocity), 0u);
  // its Goal Position is the stale one of power-on: torque on alone would jump there
  EXPECT_EQ(static_cast<std::int32_t>(emulator_.Register(4, kDxlGoalPosition)), Ticks(Home()[2]));
  {
    testing::AllocationCounter counter;
    EXPECT_EQ(robot.Read(0.51, &state).code, StatusCode::kStaleInput);
    EXPECT_EQ(robot.Read(0.52, &state).code, StatusCode::kStaleInput);
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_TRUE(robot.away());
  emulator_.AdvanceTime(1.1);
  {
    testing::AllocationCounter counter;
    EXPECT_TRUE(robot.Read(0.53, &state).ok());
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_FALSE(robot.away());
  // set up as Activate does: the goal where the horn is, the last command's profile, torque on
  EXPECT_EQ(emulator_.Register(4, kDxlTorqueEnable), 1u);
  EXPECT_EQ(static_cast<std::int32_t>(emulator_.Register(4, kDxlGoalPosition)), elbow_at);
  EXPECT_EQ(emulator_.PresentPosition(4), elbow_at);
  EXPECT_EQ(emulator_.Register(4, kDxlProfileVelocity), 1000u);
  EXPECT_EQ(emulator_.Register(4, kDxlProfileAcceleration), 200u);
  for (int id = 1; id <= 9; ++id) EXPECT_EQ(emulator_.Register(id, kDxlTorqueEnable), 1u) << id;
  EXPECT_EQ(robot.counters().restarts, 1);
  EXPECT_EQ(robot.counters().missed_reads, 2);
  const std::vector<std::string> warnings = robot.warnings();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0].rfind("robot: servo ID 4 (elbow) restarted (torque off) at t = 0.510 s", 0),
            0u)
      << warnings[0];
  EXPECT_TRUE(robot.Write(0.54, Command(Home())).ok());
}

TEST_F(DynamixelRobotTest, AServoAwayLongerThanServoLostSIsFatalAndNamed) {
  DynamixelRobotConfig config = Config();
  config.servo_lost_s = 0.2;  // each failed read waits 3 × 50 ms
  DynamixelRobot robot(chain_, config);
  robot.Configure();
  robot.Activate();
  RobotState state;
  emulator_.SetAbsent(6, true);
  Status s;
  int reads = 0;
  for (; reads < 20; ++reads) {
    s = robot.Read(0.01 * reads, &state);
    if (s.code != StatusCode::kStaleInput) break;
  }
  EXPECT_EQ(s.code, StatusCode::kFailed);
  EXPECT_GE(reads, 1);
  EXPECT_TRUE(robot.faulted());
  const std::string what = robot.DescribeFailure();
  EXPECT_NE(what.find("servo ID 6 (forearm_roll): the status packet came from ID 7 in reply to "
                      "Sync Read of 10 bytes at address 126 (3 attempts); no good state read for "
                      "more than 0.20 s (servo_lost_s)"),
            std::string::npos)
      << what;
}

TEST_F(DynamixelRobotTest, ABusThatNeverAnswersIsLostAndActivateRecovers) {
  DynamixelRobotConfig config = Config();
  config.servo_lost_s = 0.1;
  DynamixelRobot robot(chain_, config);
  robot.Configure();
  robot.Activate();
  RobotState state;
  emulator_.DropNextReplies(3 * 6 * 2);  // every reply of two reads' three attempts
  EXPECT_EQ(robot.Read(0.0, &state).code, StatusCode::kStaleInput);
  EXPECT_EQ(robot.Read(0.01, &state).code, StatusCode::kFailed);
  const std::string what = robot.DescribeFailure();
  EXPECT_NE(what.find("servo ID 1 (waist): no status packet within 50 ms in reply to Sync Read of "
                      "10 bytes at address 126 (3 attempts)"),
            std::string::npos)
      << what;
  robot.Activate();
  EXPECT_FALSE(robot.faulted());
  EXPECT_TRUE(robot.Read(0.0, &state).ok());
  EXPECT_EQ(robot.DescribeFailure(), "");
}

TEST_F(DynamixelRobotTest, DeactivateHoldsAndKeepsTorqueUnlessAskedOtherwise) {
  {
    DynamixelRobot robot(chain_, Config());
    robot.Configure();
    robot.Activate();
    ASSERT_TRUE(robot.Write(0.0, Command(Home() + JointVector::Constant(0.3), 1.0, 0.2)).ok());
    emulator_.AdvanceTime(0.5);
    RobotState state;
    ASSERT_TRUE(robot.Read(0.5, &state).ok());
    robot.Deactivate();
    ExpectHolding();
    for (int id = 1; id <= 9; ++id) EXPECT_EQ(emulator_.Register(id, kDxlTorqueEnable), 1u);
  }
  DynamixelRobotConfig config = Config();
  config.torque_off_on_deactivate = true;
  DynamixelRobot robot(chain_, config);
  robot.Configure();
  robot.Activate();
  robot.Deactivate();
  for (int id = 1; id <= 9; ++id) EXPECT_EQ(emulator_.Register(id, kDxlTorqueEnable), 0u);
}

TEST_F(DynamixelRobotTest, ReadAndWriteAllocateNothing) {
  DynamixelRobot robot(chain_, Config());
  robot.Configure();
  robot.Activate();
  RobotState state;
  JointCommand command = Command(Home());
  testing::AllocationCounter counter;
  for (int k = 0; k < 20; ++k) {
    const double t = 0.01 * k;
    ASSERT_TRUE(robot.Read(t, &state).ok());
    command.issued = k % 4 == 0;
    ASSERT_TRUE(robot.Write(t, command).ok());
  }
  EXPECT_EQ(counter.count(), 0u);
}

TEST(DynamixelRobotConfig, ValidateNamesTheField) {
  EXPECT_EQ(DynamixelRobotConfig{}.Validate(), "");
  DynamixelRobotConfig c;
  c.baud = 1234;
  EXPECT_EQ(c.Validate().rfind("baud must be one of 9600, ", 0), 0u) << c.Validate();
  c = {};
  c.state_period_s = -1;
  EXPECT_EQ(c.Validate(), "state_period_s must be in [0, 1] s");
  c = {};
  c.stale_command_s = 0;
  EXPECT_EQ(c.Validate(), "stale_command_s must be in (0, 3600] s");
  c = {};
  c.max_retries = 20;
  EXPECT_EQ(c.Validate(), "max_retries must be in [0, 10]");
  c = {};
  c.servo_lost_s = 0;
  EXPECT_EQ(c.Validate(), "servo_lost_s must be in (0, 60] s");
  c = {};
  c.port = "";
  EXPECT_EQ(c.Validate(), "port must name the serial device");
  const SerialChain chain = LoadUrdfChain(DefaultUrdfPath());
  EXPECT_THROW(DynamixelRobot robot(chain, c), std::invalid_argument);
}

}  // namespace
}  // namespace teleop::app
