#pragma once
/// The control-table items of the XM540-W270 / XM430-W350 servos that the arm backend and its
/// emulator use, with their units (ROBOTIS e-Manual, XM540-W270 and XM430-W350: Control Table),
/// and the tick ↔ SI conversions of the Interbotix driver (the XM model info of DynamixelWorkbench,
/// dynamixel_workbench_toolbox dynamixel_item.cpp: 2048 ticks at 0 rad, 4096 per turn). Addresses
/// are bytes; sizes in bytes.
/// Items below kDxlRamStart are EEPROM: writable only with torque off.

#include <cstdint>

namespace teleop::app {

struct DxlItem {
  std::uint16_t address;
  std::uint16_t size;
};

inline constexpr DxlItem kDxlModelNumber{0, 2};
inline constexpr DxlItem kDxlFirmwareVersion{6, 1};
inline constexpr DxlItem kDxlId{7, 1};
inline constexpr DxlItem kDxlBaudRate{8, 1};
inline constexpr DxlItem kDxlReturnDelayTime{9, 1};
inline constexpr DxlItem kDxlDriveMode{10, 1};      ///< bit0 reverse, bit2 time-based profile
inline constexpr DxlItem kDxlOperatingMode{11, 1};  ///< 3 = position
inline constexpr DxlItem kDxlSecondaryId{12, 1};    ///< 253–255 = off
inline constexpr DxlItem kDxlProtocolType{13, 1};
inline constexpr DxlItem kDxlHomingOffset{20, 4};
inline constexpr DxlItem kDxlCurrentLimit{38, 2};
inline constexpr DxlItem kDxlVelocityLimit{44, 4};
inline constexpr DxlItem kDxlMaxPositionLimit{48, 4};
inline constexpr DxlItem kDxlMinPositionLimit{52, 4};
inline constexpr DxlItem kDxlShutdown{63, 1};
inline constexpr DxlItem kDxlTorqueEnable{64, 1};  ///< the first RAM item
inline constexpr DxlItem kDxlStatusReturnLevel{68, 1};
inline constexpr DxlItem kDxlHardwareErrorStatus{70, 1};
inline constexpr DxlItem kDxlPositionPGain{84, 2};
inline constexpr DxlItem kDxlProfileAcceleration{108, 4};  ///< time-based: acceleration time [ms]
inline constexpr DxlItem kDxlProfileVelocity{112, 4};      ///< time-based: total move time [ms]
inline constexpr DxlItem kDxlGoalPosition{116, 4};         ///< [tick]
inline constexpr DxlItem kDxlRealtimeTick{120, 2};
inline constexpr DxlItem kDxlMoving{122, 1};
inline constexpr DxlItem kDxlPresentCurrent{126, 2};   ///< signed, 2.69 mA
inline constexpr DxlItem kDxlPresentVelocity{128, 4};  ///< signed, 0.229 rpm
inline constexpr DxlItem kDxlPresentPosition{132, 4};  ///< signed, tick
inline constexpr DxlItem kDxlPresentTemperature{146, 1};

inline constexpr std::uint16_t kDxlRamStart = 64;
/// One past the last item above: the end of the table the emulator models.
inline constexpr std::uint16_t kDxlTableSize = 147;

/// Drive Mode bits.
inline constexpr std::uint8_t kDxlDriveReverse = 0x01;
inline constexpr std::uint8_t kDxlDriveTimeBased = 0x04;
inline constexpr std::uint8_t kDxlOperatingPosition = 3;
/// Time-based profiles take firmware 42 or later (ROBOTIS e-Manual, XM540-W270, Control Table:
/// Drive Mode (10), bit 2).
inline constexpr int kDxlMinTimeBasedFirmware = 42;
/// Profile registers in time-based mode: 0–32737 ms (ROBOTIS e-Manual, XM540-W270, Control Table:
/// Profile Velocity (112)).
inline constexpr std::uint32_t kDxlMaxProfileMs = 32737;

inline constexpr std::uint16_t kXm540W270Model = 1120;
inline constexpr std::uint16_t kXm430W350Model = 1020;

/// rad = (tick − 2048)·2π/4096; 0.229 rpm per velocity unit; 2.69 mA per current unit.
inline constexpr double kDxlCenterTick = 2048.0;
inline constexpr double kDxlRadPerTick = 2.0 * 3.14159265358979323846 / 4096.0;
inline constexpr double kDxlRadPerSPerVelocityUnit = 0.229 * 2.0 * 3.14159265358979323846 / 60.0;
inline constexpr double kDxlAmpsPerCurrentUnit = 2.69e-3;

}  // namespace teleop::app
