#include "core/haptics/haptic_device_spec.h"

#include <gtest/gtest.h>

#include <cmath>

namespace teleop {
namespace {

TEST(HapticDeviceSpecTest, DefaultsAreTheTouchDataSheet) {
  const HapticDeviceSpec touch;
  EXPECT_TRUE(touch.Validate().empty());
  EXPECT_EQ(touch.max_force_n, 3.3);               // data sheet
  EXPECT_EQ(touch.max_continuous_force_n, 0.88);   // data sheet
  EXPECT_EQ(touch.max_stiffness_n_per_m, 1000.0);  // weakest axis Z > 1.02 N/mm, data sheet
  EXPECT_EQ(touch.workspace_m, Eigen::Vector3d(0.160, 0.120, 0.070));  // data sheet
  EXPECT_EQ(touch.servo_rate_hz, 1000.0);                              // OpenHaptics default
}

TEST(HapticDeviceSpecTest, ValidateNamesTheBadField) {
  HapticDeviceSpec spec;
  spec.max_force_n = 0.0;
  EXPECT_NE(spec.Validate().find("max_force_n"), std::string::npos);
  spec = {};
  spec.max_continuous_force_n = 4.0;  // above the peak
  EXPECT_NE(spec.Validate().find("max_continuous_force_n"), std::string::npos);
  spec = {};
  spec.max_stiffness_n_per_m = std::nan("");
  EXPECT_NE(spec.Validate().find("max_stiffness_n_per_m"), std::string::npos);
  spec = {};
  spec.workspace_m.z() = -0.07;
  EXPECT_NE(spec.Validate().find("workspace_m"), std::string::npos);
  spec = {};
  spec.servo_rate_hz = 0.0;
  EXPECT_NE(spec.Validate().find("servo_rate_hz"), std::string::npos);
}

}  // namespace
}  // namespace teleop
