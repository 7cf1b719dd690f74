#include "app/hardware/dynamixel_robot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "app/hardware/device_error.h"
#include "app/hardware/dynamixel_control_table.h"

namespace teleop::app {
namespace {

constexpr std::uint8_t kSecondaryOffMin = 253;
// the block every command writes: Profile Acceleration, Profile Velocity, Goal Position
constexpr std::uint16_t kCommandAddress = kDxlProfileAcceleration.address;
constexpr std::uint16_t kCommandBytes = 12;
// the block every state read covers: Present Current, Velocity, Position
constexpr std::uint16_t kStateAddress = kDxlPresentCurrent.address;
constexpr std::uint16_t kStateBytes = 10;

const char* ModelName(std::uint16_t model) {
  return model == kXm540W270Model ? "XM540-W270" : model == kXm430W350Model ? "XM430-W350" : "?";
}

std::uint32_t ToMs(double t_s) {
  const double ms = std::round(t_s * 1e3);
  return static_cast<std::uint32_t>(std::clamp(ms, 0.0, static_cast<double>(kDxlMaxProfileMs)));
}

std::int32_t Signed32(const std::uint8_t* bytes) {
  return static_cast<std::int32_t>(GetLittleEndian(bytes, 4));
}

std::int16_t Signed16(const std::uint8_t* bytes) {
  return static_cast<std::int16_t>(GetLittleEndian(bytes, 2));
}

// a reply lost or garbled on the line: worth trying again at the next state read
bool OnTheLine(DxlFailure failure) {
  switch (failure) {
    case DxlFailure::kTimeout:
    case DxlFailure::kBadCrc:
    case DxlFailure::kMalformed:
    case DxlFailure::kWrongId:
    case DxlFailure::kWrongLength:
      return true;
    default:
      return false;
  }
}

constexpr const char* kAwayDetail = "DynamixelRobot: a servo is away, holding";
constexpr const char* kLostDetail = "dynamixel: a servo gave no state for servo_lost_s";

}  // namespace

std::string DynamixelRobotConfig::Validate() const {
  if (port.empty()) return "port must name the serial device";
  if (!SerialPort::IsSupportedBaud(baud)) {
    return "baud must be one of " + std::string(SerialPort::SupportedBauds());
  }
  DynamixelBusConfig bus{timeout_s, max_retries};
  if (std::string error = bus.Validate(); !error.empty()) return error;
  if (!(state_period_s >= 0.0 && state_period_s <= 1.0))
    return "state_period_s must be in [0, 1] s";
  if (!(stale_command_s > 0.0 && stale_command_s <= 3600.0)) {
    return "stale_command_s must be in (0, 3600] s";
  }
  if (!(servo_lost_s > 0.0 && servo_lost_s <= 60.0)) return "servo_lost_s must be in (0, 60] s";
  if (!(xm540_torque_constant_n_m_per_a > 0.0 && std::isfinite(xm540_torque_constant_n_m_per_a)) ||
      !(xm430_torque_constant_n_m_per_a > 0.0 && std::isfinite(xm430_torque_constant_n_m_per_a))) {
    return "torque constants must be finite and > 0 N·m/A";
  }
  if (std::string error = profile.Validate(); !error.empty()) return "profile: " + error;
  return {};
}

DynamixelRobot::DynamixelRobot(const SerialChain& chain, const DynamixelRobotConfig& config)
    : chain_(chain), config_(config) {
  if (const std::string error = config_.Validate(); !error.empty()) {
    throw std::invalid_argument("DynamixelRobotConfig: " + error);
  }
  // the primary servo of each joint; the shadows double the joint's torque
  for (const DynamixelServoSpec& s : kVx300sServos) {
    if (s.joint < 0) continue;
    const double kt = s.model_number == kXm540W270Model ? config_.xm540_torque_constant_n_m_per_a
                                                        : config_.xm430_torque_constant_n_m_per_a;
    torque_constant_n_m_per_unit_[s.joint] += kt * kDxlAmpsPerCurrentUnit;
    if (s.secondary_id > kDxlMaxId) primary_ids_[s.joint] = s.id;
  }
  accel_ms_ = ToMs(std::min(config_.profile.accel_time_s, 0.5 * config_.profile.moving_time_s));
  moving_ms_ = ToMs(config_.profile.moving_time_s);
}

DynamixelRobot::~DynamixelRobot() { Deactivate(); }

void DynamixelRobot::ThrowServo(const DynamixelServoSpec& servo, const std::string& what) const {
  throw DeviceError("serial port " + config_.port + ", servo ID " + std::to_string(servo.id) +
                    " (" + servo.name + "): " + what);
}

void DynamixelRobot::Configure() {
  active_ = configured_ = have_state_ = false;
  bus_.reset();
  port_.reset();
  port_ = std::make_unique<SerialPort>(config_.port, config_.baud);
  bus_ = std::make_unique<DynamixelBus>(port_.get(),
                                        DynamixelBusConfig{config_.timeout_s, config_.max_retries});
  for (const DynamixelServoSpec& s : kVx300sServos) bus_->SetServoName(s.id, s.name);

  // every servo there, and the one expected
  for (const DynamixelServoSpec& s : kVx300sServos) {
    const DxlPingInfo info = bus_->PingOrThrow(s.id);
    if (info.model_number != s.model_number) {
      ThrowServo(s, "model number " + std::to_string(info.model_number) + ", expected " +
                        std::to_string(s.model_number) + " (" + ModelName(s.model_number) + ")");
    }
    if (info.firmware_version < kDxlMinTimeBasedFirmware) {
      ThrowServo(s, "firmware version " + std::to_string(info.firmware_version) +
                        " has no time-based profile (needs " +
                        std::to_string(kDxlMinTimeBasedFirmware) + " or later)");
    }
  }

  // Drive Mode, Operating Mode and Secondary ID (addresses 10, 11, 12) in one read per servo
  std::array<std::uint8_t, kVx300sServos.size()> drive{}, want_drive{}, mode{};
  bool eeprom_changes = false;
  for (std::size_t k = 0; k < kVx300sServos.size(); ++k) {
    const DynamixelServoSpec& s = kVx300sServos[k];
    const std::uint32_t modes = bus_->ReadOrThrow(s.id, kDxlDriveMode.address, 3);
    drive[k] = modes & 0xFFu;
    mode[k] = (modes >> 8) & 0xFFu;
    const std::uint8_t secondary = (modes >> 16) & 0xFFu;
    const bool shadow = s.secondary_id <= kDxlMaxId;
    if (shadow && secondary != s.secondary_id) {
      ThrowServo(s, "Secondary ID is " + std::to_string(secondary) + ", expected " +
                        std::to_string(s.secondary_id) + " (it would not follow its master)");
    }
    if (!shadow && secondary < kSecondaryOffMin) {
      ThrowServo(s, "Secondary ID is " + std::to_string(secondary) +
                        ", expected off (253-255): it would execute ID " +
                        std::to_string(secondary) + "'s packets");
    }
    // time-based profile, the reverse bit as kVx300sServos says, the other bits as they are
    want_drive[k] =
        static_cast<std::uint8_t>((drive[k] & ~(kDxlDriveReverse | kDxlDriveTimeBased)) |
                                  (s.reverse ? kDxlDriveReverse : 0) | kDxlDriveTimeBased);
    eeprom_changes =
        eeprom_changes || want_drive[k] != drive[k] || mode[k] != kDxlOperatingPosition;
  }
  if (eeprom_changes) {
    // EEPROM items take torque off, on every servo so that no master fights its shadow
    for (const DynamixelServoSpec& s : kVx300sServos) {
      bus_->WriteOrThrow(s.id, kDxlTorqueEnable.address, 1, 0);
    }
    for (std::size_t k = 0; k < kVx300sServos.size(); ++k) {
      const std::uint8_t id = kVx300sServos[k].id;
      if (want_drive[k] != drive[k])
        bus_->WriteOrThrow(id, kDxlDriveMode.address, 1, want_drive[k]);
      if (mode[k] != kDxlOperatingPosition) {
        bus_->WriteOrThrow(id, kDxlOperatingMode.address, 1, kDxlOperatingPosition);
      }
    }
  }

  // the servos' own position limits: a goal outside them would be refused
  for (int j = 0; j < kPrimaries; ++j) {
    min_tick_[j] = static_cast<std::int32_t>(
        bus_->ReadOrThrow(primary_ids_[j], kDxlMinPositionLimit.address, 4));
    max_tick_[j] = static_cast<std::int32_t>(
        bus_->ReadOrThrow(primary_ids_[j], kDxlMaxPositionLimit.address, 4));
  }

  // the profile, on every servo (RAM: torque may be on)
  for (const DynamixelServoSpec& s : kVx300sServos) {
    bus_->WriteOrThrow(s.id, kDxlProfileAcceleration.address, 4, accel_ms_);
    bus_->WriteOrThrow(s.id, kDxlProfileVelocity.address, 4, moving_ms_);
  }
  configured_ = true;
}

void DynamixelRobot::Activate() {
  if (!configured_) throw std::logic_error("DynamixelRobot::Activate before Configure");
  // where every servo is now becomes its goal, then torque on: nothing jumps
  std::array<std::uint8_t, kVx300sServos.size()> ids{};
  std::size_t n = 0;
  for (const DynamixelServoSpec& s : kVx300sServos) {
    if (s.secondary_id > kDxlMaxId) ids[n++] = s.id;  // primaries and the gripper
  }
  std::array<std::uint8_t, kVx300sServos.size() * 4> positions{};
  if (bus_->SyncRead(kDxlPresentPosition.address, 4, ids.data(), n, positions.data()).code ==
      StatusCode::kFailed) {
    throw DeviceError(bus_->Describe(bus_->last_fault()));
  }
  std::array<std::uint8_t, kVx300sServos.size() * kCommandBytes> block{};
  for (std::size_t k = 0; k < n; ++k) {
    PutLittleEndian(accel_ms_, 4, &block[k * kCommandBytes]);
    PutLittleEndian(moving_ms_, 4, &block[k * kCommandBytes + 4]);
    std::copy_n(&positions[4 * k], 4, &block[k * kCommandBytes + 8]);
  }
  if (bus_->SyncWrite(kCommandAddress, kCommandBytes, ids.data(), n, block.data()).code ==
      StatusCode::kFailed) {
    throw DeviceError(bus_->Describe(bus_->last_fault()));
  }
  for (const DynamixelServoSpec& s : kVx300sServos) {
    bus_->WriteOrThrow(s.id, kDxlTorqueEnable.address, 1, 1);
  }
  for (std::size_t k = 0, j = 0; k < n; ++k) {
    if (j < kPrimaries && ids[k] == primary_ids_[j])
      present_ticks_[j++] = Signed32(&positions[4 * k]);
  }
  faulted_ = holding_ = have_command_ = have_state_ = lost_ = away_ = false;
  counters_ = DynamixelRobotCounters{};
  n_recoveries_ = 0;
  fault_ = DxlFault{};
  fault_detail_ = "";
  active_ = true;
}

void DynamixelRobot::Deactivate() noexcept {
  if (!active_) return;
  Hold();
  if (config_.torque_off_on_deactivate) {
    const std::uint8_t off = 0;
    for (const DynamixelServoSpec& s : kVx300sServos) {
      bus_->Write(s.id, kDxlTorqueEnable.address, &off, 1);
    }
  }
  active_ = false;
}

Status DynamixelRobot::WriteProfileAndGoals(
    std::uint32_t accel_ms, std::uint32_t moving_ms,
    const std::array<std::int32_t, kPrimaries>& ticks) noexcept {
  for (int j = 0; j < kPrimaries; ++j) {
    std::uint8_t* block = &write_buffer_[j * kCommandBytes];
    PutLittleEndian(accel_ms, 4, block);
    PutLittleEndian(moving_ms, 4, block + 4);
    PutLittleEndian(static_cast<std::uint32_t>(ticks[j]), 4, block + 8);
  }
  return bus_->SyncWrite(kCommandAddress, kCommandBytes, primary_ids_.data(), kPrimaries,
                         write_buffer_.data());
}

void DynamixelRobot::Hold() noexcept {
  if (!bus_) return;
  // the latest position read becomes the goal; a failure here leaves nothing better to do
  WriteProfileAndGoals(accel_ms_, moving_ms_, present_ticks_);
}

Status DynamixelRobot::Fail(const char* detail, bool from_bus) noexcept {
  faulted_ = true;
  fault_detail_ = detail;
  fault_ = from_bus ? bus_->last_fault() : DxlFault{};
  Hold();
  return {StatusCode::kFailed, detail};
}

Status DynamixelRobot::Read(double t_s, RobotState* state) noexcept {
  if (!configured_) return {StatusCode::kFailed, "DynamixelRobot: Read before Configure"};
  if (faulted_) {
    *state = state_;
    state->valid = false;
    return {StatusCode::kFailed, fault_detail_};
  }
  if (!std::isfinite(t_s)) {
    *state = state_;
    return {StatusCode::kNonFiniteInput, "DynamixelRobot: non-finite time"};
  }
  const bool fresh =
      have_state_ && t_s >= last_read_t_s_ && t_s - last_read_t_s_ < config_.state_period_s;
  if (!fresh) {
    ++counters_.state_reads;
    const Status s = bus_->SyncRead(kStateAddress, kStateBytes, primary_ids_.data(), kPrimaries,
                                    read_buffer_.data());
    if (!s.ok()) return Missed(t_s, s, state);
    for (int j = 0; j < kPrimaries; ++j) {
      const std::uint8_t* block = &read_buffer_[j * kStateBytes];
      const std::int16_t current = Signed16(block);
      const std::int32_t velocity = Signed32(block + 2);
      present_ticks_[j] = Signed32(block + 6);
      state_.q[j] = (present_ticks_[j] - kDxlCenterTick) * kDxlRadPerTick;
      state_.qdot[j] = velocity * kDxlRadPerSPerVelocityUnit;
      state_.effort[j] = current * torque_constant_n_m_per_unit_[j];
    }
    if (away_) {
      Status fatal;
      if (!Recover(&fatal)) {
        if (fatal.code != StatusCode::kFailed) return Missed(t_s, fatal, state);
        *state = state_;
        state->valid = false;
        return fatal;
      }
    }
    state_.t_s = t_s;
    state_.X_BE = chain_.Forward(state_.q);
    state_.f_contact_B.setZero();  // no force sensor on the arm
    state_.in_contact = false;
    state_.valid = true;
    last_read_t_s_ = t_s;
    have_state_ = true;
  }
  *state = state_;
  if (away_) {
    // between the tries: the last state is no measurement of now
    state->valid = false;
    return {StatusCode::kStaleInput, kAwayDetail};
  }
  return Status::Ok();
}

Status DynamixelRobot::Write(double t_s, const JointCommand& command) noexcept {
  if (faulted_) return {StatusCode::kFailed, fault_detail_};
  if (!active_) return {StatusCode::kFailed, "DynamixelRobot: Write while not active"};
  if (!std::isfinite(t_s)) return {StatusCode::kNonFiniteInput, "DynamixelRobot: non-finite time"};
  if (away_) return {StatusCode::kStaleInput, kAwayDetail};
  if (!command.issued) {
    if (have_command_ && !holding_ && t_s - last_command_t_s_ > config_.stale_command_s) {
      holding_ = true;
      Hold();
    }
    if (holding_) return {StatusCode::kStaleInput, "DynamixelRobot: no command, holding position"};
    return Status::Ok();
  }
  if (!command.q_goal.allFinite() || !std::isfinite(command.moving_time_s) ||
      !std::isfinite(command.accel_time_s)) {
    Hold();
    return {StatusCode::kNonFiniteInput, "DynamixelRobot: non-finite command refused, holding"};
  }
  const JointVector q =
      command.q_goal.cwiseMax(chain_.lower_limits()).cwiseMin(chain_.upper_limits());
  const bool limited = q != command.q_goal;
  std::array<std::int32_t, kPrimaries> ticks;
  for (int j = 0; j < kPrimaries; ++j) {
    const double tick = std::round(q[j] / kDxlRadPerTick + kDxlCenterTick);
    ticks[j] = static_cast<std::int32_t>(
        std::clamp(tick, static_cast<double>(min_tick_[j]), static_cast<double>(max_tick_[j])));
  }
  const double moving_s = std::max(command.moving_time_s, 0.0);
  accel_ms_ = ToMs(std::clamp(command.accel_time_s, 0.0, 0.5 * moving_s));
  moving_ms_ = ToMs(moving_s);
  const Status s = WriteProfileAndGoals(accel_ms_, moving_ms_, ticks);
  if (s.code == StatusCode::kFailed) return Fail(s.detail, true);
  have_command_ = true;
  holding_ = false;
  last_command_t_s_ = t_s;
  if (limited) return {StatusCode::kLimited, "DynamixelRobot: goal clamped to the joint limits"};
  return Status::Ok();
}

Status DynamixelRobot::Missed(double t_s, const Status& status, RobotState* state) noexcept {
  *state = state_;
  state->valid = false;
  if (!OnTheLine(bus_->last_fault().failure)) {
    Fail(status.detail, true);
    return {StatusCode::kFailed, status.detail};
  }
  ++counters_.missed_reads;
  const std::chrono::steady_clock::time_point now = std::chrono::steady_clock::now();
  if (!away_) {
    away_ = true;
    away_since_ = now;
    away_t_s_ = t_s;
    ++counters_.away;
    Hold();
  }
  // the next try after state_period_s, as a good read
  last_read_t_s_ = t_s;
  const double away_s = std::chrono::duration<double>(now - away_since_).count();
  counters_.longest_away_s = std::max(counters_.longest_away_s, away_s);
  if (away_s > config_.servo_lost_s) {
    lost_ = true;
    return Fail(kLostDetail, true);
  }
  return {StatusCode::kStaleInput, kAwayDetail};
}

bool DynamixelRobot::Recover(Status* fatal) noexcept {
  *fatal = Status::Ok();
  std::array<std::uint8_t, kVx300sServos.size()> ids{}, torque{};
  for (std::size_t k = 0; k < kVx300sServos.size(); ++k) ids[k] = kVx300sServos[k].id;
  // on the line, judged as a missed state read (the caller's Missed); otherwise fatal here
  const auto failed = [&](const Status& s) {
    *fatal = s;
    if (OnTheLine(bus_->last_fault().failure)) {
      fatal->code = StatusCode::kStaleInput;
    } else {
      Fail(s.detail, true);
    }
    return false;
  };
  Status s = bus_->SyncRead(kDxlTorqueEnable.address, 1, ids.data(), ids.size(), torque.data());
  if (!s.ok()) return failed(s);
  std::uint16_t restarted = 0;
  for (std::size_t k = 0; k < kVx300sServos.size(); ++k) {
    if (torque[k] != 0) continue;
    // its RAM as Activate left it: the goal where the horn is (no jump), the profile, torque on
    const std::uint8_t id = ids[k];
    std::array<std::uint8_t, kCommandBytes> block{};
    s = bus_->Read(id, kDxlPresentPosition.address, 4, &block[8]);
    if (!s.ok()) return failed(s);
    PutLittleEndian(accel_ms_, 4, &block[0]);
    PutLittleEndian(moving_ms_, 4, &block[4]);
    s = bus_->Write(id, kCommandAddress, block.data(), kCommandBytes);
    if (!s.ok()) return failed(s);
    const std::uint8_t on = 1;
    s = bus_->Write(id, kDxlTorqueEnable.address, &on, 1);
    if (!s.ok()) return failed(s);
    restarted = static_cast<std::uint16_t>(restarted | (1u << k));
    ++counters_.restarts;
  }
  const double away_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - away_since_).count();
  counters_.longest_away_s = std::max(counters_.longest_away_s, away_s);
  if (restarted != 0) {
    if (n_recoveries_ < kMaxRecoveries) recoveries_[n_recoveries_] = {away_t_s_, away_s, restarted};
    ++n_recoveries_;
  }
  away_ = false;
  return true;
}

std::vector<std::string> DynamixelRobot::warnings() const {
  std::vector<std::string> out;
  const int n = std::min(n_recoveries_, kMaxRecoveries);
  for (int i = 0; i < n; ++i) {
    const DynamixelRecovery& r = recoveries_[i];
    std::string servos;
    for (std::size_t k = 0; k < kVx300sServos.size(); ++k) {
      if ((r.restarted & (1u << k)) == 0) continue;
      if (!servos.empty()) servos += ", ";
      servos +=
          "servo ID " + std::to_string(kVx300sServos[k].id) + " (" + kVx300sServos[k].name + ")";
    }
    char when[96];
    std::snprintf(when, sizeof(when), " at t = %.3f s, after %.2f s without a state", r.t_s,
                  r.away_s);
    out.push_back("robot: " + servos + " restarted (torque off)" + when +
                  "; goal, profile and torque set again, the run went on");
  }
  if (n_recoveries_ > kMaxRecoveries) {
    out.push_back("robot: " + std::to_string(n_recoveries_ - kMaxRecoveries) +
                  " more servo restarts recovered");
  }
  return out;
}

std::string DynamixelRobot::DescribeFailure() const {
  if (!faulted_) return {};
  if (lost_ && bus_) {
    char lost[128];
    std::snprintf(lost, sizeof(lost),
                  "; no good state read for more than %.2f s (servo_lost_s): the servo is lost, "
                  "the arm holds",
                  config_.servo_lost_s);
    return bus_->Describe(fault_) + lost;
  }
  if (fault_.failure != DxlFailure::kNone && bus_) return bus_->Describe(fault_);
  return "serial port " + config_.port + ": " + fault_detail_;
}

}  // namespace teleop::app
