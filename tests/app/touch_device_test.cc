// TouchDevice (app/hardware/touch_device.cc, the real backend code) against the OpenHaptics HD API
// emulator: the HD call sequence, units and frames at the boundary, the servo loop's force
// safety, failures and shutdown.
//
// The emulator's scheduler thread ticks at 1 kHz; tests wait for ticks, never for time. Staleness
// is driven by a fake clock the test sets, so no test depends on how fast the machine is.
#include "app/hardware/touch_device.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "app/hardware/device_error.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/openhaptics_emulator/hd_emulator.h"

namespace teleop::app {
namespace {

namespace hd = teleop::testing::hd_emulator;
using Calls = std::vector<std::string>;

class TouchDeviceTest : public ::testing::Test {
 protected:
  void SetUp() override { hd::Reset(script_); }
  void TearDown() override {
    // every HD call the backend made was one the API allows where it made it
    EXPECT_EQ(hd::Snapshot().contract_violations, 0);
    hd::Reset();
  }

  // a device on the fake clock
  std::unique_ptr<TouchDevice> Open(const TouchDeviceConfig& config = {}) {
    return std::make_unique<TouchDevice>(config, [this] { return now_s_.load(); });
  }
  // re-scripts the device before it is opened
  void Script(const hd::DeviceScript& script) { hd::Reset(script); }
  // a pose the next frames see, with two whole ticks run on it
  void Move(const hd::Pose& pose) {
    hd::SetPose(pose);
    ASSERT_TRUE(hd::WaitForTicks(2));
  }
  // the force rendered once two whole ticks have run
  Eigen::Vector3d Rendered() {
    EXPECT_TRUE(hd::WaitForTicks(2));
    const std::array<double, 3> f = hd::Snapshot().last_force_n;
    return {f[0], f[1], f[2]};
  }

  hd::DeviceScript script_;
  std::atomic<double> now_s_{100.0};
};

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const DeviceError& e) {
    return e.what();
  }
  return "(no DeviceError)";
}

// ---- opening: the HD sequence of omni_state.cpp (bharatm11/Geomagic_Touch_ROS_Drivers) ------

TEST_F(TouchDeviceTest, OpensInTheHdOrderAndTakesItsLimitsFromTheDevice) {
  hd::DeviceScript script;
  script.max_force_n = 2.5;  // not the 3.3 N default: the limit must come from the device
  script.max_continuous_force_n = 0.6;
  script.max_stiffness_n_per_mm = 1.02;
  script.workspace_mm = {-80, -60, -35, 80, 60, 35};
  script.update_rate_hz = 1000;
  Script(script);
  auto device = Open();

  const HapticDeviceSpec spec = device->spec();
  EXPECT_EQ(spec.max_force_n, 2.5);
  EXPECT_EQ(spec.max_continuous_force_n, 0.6);
  EXPECT_EQ(spec.max_stiffness_n_per_m, 1020.0);                   // N/mm → N/m
  EXPECT_EQ(spec.workspace_m, Eigen::Vector3d(0.16, 0.12, 0.07));  // max − min, mm → m
  EXPECT_EQ(spec.servo_rate_hz, 1000.0);

  const hd::Record r = hd::Snapshot();
  EXPECT_EQ(r.init_name, "<default>");  // empty name = HD_DEFAULT_DEVICE
  EXPECT_EQ(r.calls, (Calls{"hdInitDevice", "hdEnable", "hdStartScheduler", "hdScheduleSynchronous",
                            "hdCheckCalibration", "hdScheduleAsynchronous"}));
  EXPECT_TRUE(r.force_output_enabled);
  EXPECT_TRUE(r.scheduler_running);
  EXPECT_EQ(r.async_scheduled, 1);
  EXPECT_EQ(r.last_async_priority, 65535);  // HD_MAX_SCHEDULER_PRIORITY (OpenHaptics)
  ASSERT_TRUE(hd::WaitForTicks(5));
  EXPECT_GE(device->servo_ticks(), 5);
  EXPECT_EQ(device->servo_errors(), 0);
}

TEST_F(TouchDeviceTest, ANamedDeviceIsOpenedByItsName) {
  hd::DeviceScript script;
  script.name = "Left Touch";
  Script(script);
  TouchDeviceConfig config;
  config.device_name = "Left Touch";
  auto device = Open(config);
  EXPECT_EQ(hd::Snapshot().init_name, "Left Touch");
}

TEST_F(TouchDeviceTest, AnUnknownNameIsADeviceErrorNamingIt) {
  TouchDeviceConfig config;
  config.device_name = "Right Touch";
  const std::string message = MessageOf([&] { Open(config); });
  EXPECT_EQ(message,
            "Geomagic Touch \"Right Touch\": hdInitDevice failed: HD error 0x0100 (no device of "
            "that name), internal error 0");
}

TEST_F(TouchDeviceTest, InitFailureIsADeviceErrorWithTheHdCodeAndNothingElseIsCalled) {
  hd::DeviceScript script;
  script.init_error = 0x0201;
  script.init_internal_error = 5;
  script.init_error_text = "communication error";
  Script(script);
  EXPECT_THROW(Open(), DeviceError);
  EXPECT_EQ(MessageOf([&] { Open(); }),
            "Geomagic Touch (HD_DEFAULT_DEVICE): hdInitDevice failed: HD error 0x0201 "
            "(communication error), internal error 5");
  const hd::Record r = hd::Snapshot();
  EXPECT_EQ(r.calls, (Calls{"hdInitDevice", "hdInitDevice"}));  // the two attempts above
  EXPECT_EQ(r.scheduler_starts, 0);
}

TEST_F(TouchDeviceTest, LimitsOutOfRangeAreADeviceErrorAndTheDeviceIsClosedAgain) {
  hd::DeviceScript script;
  script.max_force_n = 0.0;
  Script(script);
  EXPECT_EQ(MessageOf([&] { Open(); }),
            "Geomagic Touch (HD_DEFAULT_DEVICE): the device reports limits out of range: "
            "max_force_n must be in (0, 100] N");
  const hd::Record r = hd::Snapshot();
  EXPECT_EQ(r.calls, (Calls{"hdInitDevice", "hdDisableDevice"}));
  EXPECT_FALSE(r.device_open);
}

TEST_F(TouchDeviceTest, CalibrationThatNeedsAnUpdateGetsOneWithTheLeastManualStyle) {
  hd::DeviceScript script;
  script.calibration = HD_CALIBRATION_NEEDS_UPDATE;
  script.calibration_styles = HD_CALIBRATION_ENCODER_RESET | HD_CALIBRATION_INKWELL;
  Script(script);
  {
    auto device = Open();
    const hd::Record r = hd::Snapshot();
    EXPECT_EQ(r.calibration_updates, 1);
    EXPECT_EQ(r.last_calibration_style, static_cast<HDenum>(HD_CALIBRATION_INKWELL));
    EXPECT_EQ(r.calls,
              (Calls{"hdInitDevice", "hdEnable", "hdStartScheduler", "hdScheduleSynchronous",
                     "hdCheckCalibration", "hdUpdateCalibration", "hdScheduleSynchronous",
                     "hdCheckCalibration", "hdScheduleAsynchronous"}));
  }
  script.calibration_styles = HD_CALIBRATION_AUTO | HD_CALIBRATION_INKWELL;
  Script(script);
  auto device = Open();
  EXPECT_EQ(hd::Snapshot().last_calibration_style, static_cast<HDenum>(HD_CALIBRATION_AUTO));
}

TEST_F(TouchDeviceTest, CalibrationThatNeedsTheOperatorGivesUpAfterTheWaitAndCloses) {
  hd::DeviceScript script;
  script.calibration = HD_CALIBRATION_NEEDS_MANUAL_INPUT;
  Script(script);
  TouchDeviceConfig config;
  config.calibration_wait_s = 0.0;
  EXPECT_EQ(MessageOf([&] { Open(config); }),
            "Geomagic Touch (HD_DEFAULT_DEVICE): calibration needs manual input: put the stylus "
            "in its inkwell (waited 0 s)");
  const hd::Record r = hd::Snapshot();
  EXPECT_FALSE(r.scheduler_running);
  EXPECT_TRUE(r.device_disabled);
  EXPECT_EQ(r.async_scheduled, 0);
}

TEST_F(TouchDeviceTest, BadConfigIsRejectedBeforeTheDeviceIsTouched) {
  TouchDeviceConfig config;
  config.stale_after_s = 0.0;
  try {
    Open(config);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "TouchDeviceConfig: stale_after_s must be in [0.002, 1] s (at least two servo "
                 "ticks)");
  }
  config = {};
  config.calibration_wait_s = -1.0;
  EXPECT_EQ(config.Validate(), "calibration_wait_s must be in [0, 600] s");
  EXPECT_EQ(TouchDeviceConfig{}.Validate(), "");
  EXPECT_THROW(TouchDevice(TouchDeviceConfig{}, TouchDevice::Clock{}), std::invalid_argument);
  EXPECT_EQ(hd::Snapshot().init_calls, 0);
}

// ---- the servo loop: samples in SI units and frame D -------------------------------------------

TEST_F(TouchDeviceTest, PositionArrivesInMetresAndJointAnglesAsTheyAre) {
  auto device = Open();
  hd::Pose pose;
  pose.p_mm = {12.5, -40.0, 7.25};
  pose.joint_rad = {0.1, -0.2, 0.3};
  Move(pose);
  StylusSample s;
  ASSERT_TRUE(device->Read(0.0, &s));
  EXPECT_TRUE(s.valid);
  EXPECT_EQ(s.p_DS, Eigen::Vector3d(0.0125, -0.04, 0.00725));
  EXPECT_TRUE(s.has_joint_angles);
  EXPECT_EQ(s.theta_rad, Eigen::Vector3d(0.1, -0.2, 0.3));
  EXPECT_FALSE(s.has_velocity);
}

TEST_F(TouchDeviceTest, RotationIsReadFromTheColumnMajorTransform) {
  auto device = Open();
  // 90° about +Y (device up): +X_S points along −Z_D, +Z_S along +X_D (OpenHaptics device axes)
  Eigen::Matrix3d R_DS;
  R_DS << 0, 0, 1,  //
      0, 1, 0,      //
      -1, 0, 0;
  hd::Pose pose;
  // OpenGL order: element (row r, column c) at 4c + r; the translation in 12..14 [mm]
  pose.transform = {0, 0, -1, 0, 0, 1, 0, 0, 1, 0, 0, 0, 12.5, -40.0, 7.25, 1};
  Move(pose);
  StylusSample s;
  ASSERT_TRUE(device->Read(0.0, &s));
  EXPECT_EQ(s.R_DS, R_DS);
  EXPECT_NE(s.R_DS, R_DS.transpose());  // the test tells the two storage orders apart
}

TEST_F(TouchDeviceTest, ButtonOneIsTheClutchAndButtonTwoIsPassedThrough) {
  auto device = Open();
  struct Case {
    int buttons;
    bool clutch, button2;
  };
  for (const Case c : {Case{0, false, false}, Case{HD_DEVICE_BUTTON_1, true, false},
                       Case{HD_DEVICE_BUTTON_2, false, true},
                       Case{HD_DEVICE_BUTTON_1 | HD_DEVICE_BUTTON_2, true, true}}) {
    hd::Pose pose;
    pose.buttons = c.buttons;
    Move(pose);
    StylusSample s;
    ASSERT_TRUE(device->Read(0.0, &s));
    EXPECT_EQ(s.clutch, c.clutch) << "buttons " << c.buttons;
    EXPECT_EQ(s.button2, c.button2) << "buttons " << c.buttons;
  }
}

TEST_F(TouchDeviceTest, TheNewestSampleWins) {
  auto device = Open();
  StylusSample s;
  for (double x_mm : {10.0, 20.0, 30.0}) {
    hd::Pose pose;
    pose.p_mm = {x_mm, 0, 0};
    Move(pose);
  }
  ASSERT_TRUE(device->Read(0.0, &s));
  EXPECT_EQ(s.p_DS.x(), 0.03);
}

TEST_F(TouchDeviceTest, SampleTimesAreOnThePipelinesAxisFromTheFirstRead) {
  auto device = Open();
  StylusSample s;
  ASSERT_TRUE(hd::WaitForTicks(2));
  ASSERT_TRUE(device->Read(0.0, &s));  // the clock reads 100 s: pipeline t = clock − 100
  EXPECT_EQ(s.t_s, 0.0);
  now_s_ = 100.25;
  ASSERT_TRUE(hd::WaitForTicks(2));
  ASSERT_TRUE(device->Read(0.25, &s));
  EXPECT_EQ(s.t_s, 0.25);
}

TEST_F(TouchDeviceTest, NoSampleYetOrAStaleOneIsInvalid) {
  hd::PauseServo();  // the servo callback never runs: no sample at all
  auto device = Open();
  StylusSample s;
  EXPECT_FALSE(device->Read(0.0, &s));
  EXPECT_FALSE(s.valid);

  hd::Pose pose;
  pose.p_mm = {5.0, 0, 0};
  hd::ResumeServo();
  Move(pose);
  ASSERT_TRUE(device->Read(0.0, &s));

  // the servo loop stops: the last sample ages past stale_after_s (0.05 s) and turns invalid
  hd::PauseServo();
  now_s_ = 100.0 + 0.04;
  EXPECT_TRUE(device->Read(0.04, &s));
  now_s_ = 100.0 + 0.051;
  EXPECT_FALSE(device->Read(0.051, &s));
  EXPECT_FALSE(s.valid);
  EXPECT_EQ(s.p_DS.x(), 0.005);  // the last values are kept, marked invalid

  hd::ResumeServo();
  ASSERT_TRUE(hd::WaitForTicks(2));
  EXPECT_TRUE(device->Read(0.052, &s));
}

TEST_F(TouchDeviceTest, AFrameWithAnHdErrorPublishesNothingAndIsCounted) {
  auto device = Open();
  hd::Pose pose;
  pose.p_mm = {1.0, 0, 0};
  Move(pose);
  hd::FailFrames(1000000, 0x0300);
  pose.p_mm = {2.0, 0, 0};
  Move(pose);
  StylusSample s;
  ASSERT_TRUE(device->Read(0.0, &s));
  EXPECT_EQ(s.p_DS.x(), 0.001);  // the failing frames' position never arrives
  EXPECT_GE(device->servo_errors(), 2);
  EXPECT_EQ(device->last_servo_error(), 0x0300u);
  hd::FailFrames(0, 0);
  ASSERT_TRUE(hd::WaitForTicks(2));
  ASSERT_TRUE(device->Read(0.0, &s));
  EXPECT_EQ(s.p_DS.x(), 0.002);
}

// ---- the servo loop: the force ----------------------------------------------------------------

TEST_F(TouchDeviceTest, NoForceBeforeTheFirstWrite) {
  auto device = Open();
  ASSERT_TRUE(hd::WaitForTicks(10));
  const hd::Record r = hd::Snapshot();
  ASSERT_GE(r.forces_n.size(), 10u);
  for (const auto& f : r.forces_n) EXPECT_EQ(f, (std::array<double, 3>{0, 0, 0}));
}

TEST_F(TouchDeviceTest, TheForceIsRenderedInNewtonsInFrameD) {
  auto device = Open();
  device->WriteForce(0.0, {0.5, -1.0, 0.25});
  EXPECT_EQ(Rendered(), Eigen::Vector3d(0.5, -1.0, 0.25));
}

TEST_F(TouchDeviceTest, TheNewestForceWins) {
  auto device = Open();
  hd::PauseServo();
  device->WriteForce(0.0, {1.0, 0, 0});
  device->WriteForce(0.0, {0, 1.0, 0});
  device->WriteForce(0.0, {0, 0, 1.0});
  hd::ResumeServo();
  EXPECT_EQ(Rendered(), Eigen::Vector3d(0, 0, 1.0));
}

TEST_F(TouchDeviceTest, TheForceIsClampedToTheDevicesNominalMaximum) {
  hd::DeviceScript script;
  script.max_force_n = 2.5;  // HD_NOMINAL_MAX_FORCE of this device
  Script(script);
  auto device = Open();
  device->WriteForce(0.0, {3.0, 4.0, 0.0});  // 5 N
  const Eigen::Vector3d f = Rendered();
  EXPECT_LE(f.norm(), 2.5);
  EXPECT_NEAR(f.norm(), 2.5, 1e-12);
  EXPECT_NEAR(f.x(), 1.5, 1e-12);  // direction kept: 0.6, 0.8
  EXPECT_NEAR(f.y(), 2.0, 1e-12);
  EXPECT_EQ(f.z(), 0.0);
}

TEST_F(TouchDeviceTest, ANonFiniteForceRendersZero) {
  auto device = Open();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& bad :
       {Eigen::Vector3d(NAN, 0, 0), Eigen::Vector3d(0, kInf, 0), Eigen::Vector3d(0, 0, -kInf)}) {
    device->WriteForce(0.0, {1.0, 0, 0});
    EXPECT_EQ(Rendered(), Eigen::Vector3d(1.0, 0, 0));
    device->WriteForce(0.0, bad);
    EXPECT_EQ(Rendered(), Eigen::Vector3d::Zero()) << bad.transpose();
  }
}

TEST_F(TouchDeviceTest, TheForceDropsToZeroWhenThePipelineStopsWriting) {
  auto device = Open();
  device->WriteForce(0.0, {1.0, 0, 0});
  EXPECT_EQ(Rendered(), Eigen::Vector3d(1.0, 0, 0));
  now_s_ = 100.0 + 0.04;  // younger than stale_after_s (0.05 s): still rendered
  EXPECT_EQ(Rendered(), Eigen::Vector3d(1.0, 0, 0));
  now_s_ = 100.0 + 0.051;  // older: the pipeline stopped, the hand is let go
  EXPECT_EQ(Rendered(), Eigen::Vector3d::Zero());
  device->WriteForce(0.051, {0, 1.0, 0});  // it is back
  EXPECT_EQ(Rendered(), Eigen::Vector3d(0, 1.0, 0));
}

// ---- RT safety and shutdown -------------------------------------------------------------------

TEST_F(TouchDeviceTest, ReadWriteForceAndTheServoTickAllocateNothing) {
  auto device = Open();
  ASSERT_TRUE(hd::WaitForTicks(2));
  StylusSample s;
  {
    teleop::testing::AllocationCounter counter;
    for (int k = 0; k < 1000; ++k) {
      device->Read(0.001 * k, &s);
      device->WriteForce(0.001 * k, {0.1, 0.2, 0.3});
    }
    // the servo thread's ticks run meanwhile (the emulator's own tick allocates nothing)
    ASSERT_TRUE(hd::WaitForTicks(20));
    EXPECT_EQ(counter.count(), 0u);
  }
  EXPECT_TRUE(s.valid);
}

TEST_F(TouchDeviceTest, ShutdownRendersZeroThenStopsUnschedulesAndDisables) {
  {
    auto device = Open();
    device->WriteForce(0.0, {1.0, 0, 0});
    ASSERT_EQ(Rendered(), Eigen::Vector3d(1.0, 0, 0));
  }
  const hd::Record r = hd::Snapshot();
  EXPECT_EQ(r.last_force_n, (std::array<double, 3>{0, 0, 0}));  // the last frame let go
  ASSERT_GE(r.calls.size(), 3u);
  EXPECT_EQ(Calls(r.calls.end() - 3, r.calls.end()),
            (Calls{"hdStopScheduler", "hdUnschedule", "hdDisableDevice"}));
  EXPECT_FALSE(r.scheduler_running);
  EXPECT_EQ(r.scheduler_stops, 1);
  EXPECT_EQ(r.async_unscheduled, 1);
  EXPECT_TRUE(r.device_disabled);
  EXPECT_FALSE(r.device_open);
  EXPECT_FALSE(r.force_output_enabled);
}

}  // namespace
}  // namespace teleop::app
