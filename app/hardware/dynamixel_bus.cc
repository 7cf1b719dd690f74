#include "app/hardware/dynamixel_bus.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "app/hardware/device_error.h"
#include "app/hardware/dynamixel_control_table.h"

namespace teleop::app {
namespace {

using Clock = std::chrono::steady_clock;

const char* Detail(DxlFailure failure) {
  switch (failure) {
    case DxlFailure::kNone:
      return "";
    case DxlFailure::kPortError:
      return "dynamixel: the serial port failed";
    case DxlFailure::kTimeout:
      return "dynamixel: no status packet before the timeout, on every attempt";
    case DxlFailure::kBadCrc:
      return "dynamixel: a status packet failed its CRC check, on every attempt";
    case DxlFailure::kMalformed:
      return "dynamixel: a malformed status packet, on every attempt";
    case DxlFailure::kWrongId:
      return "dynamixel: a status packet from the wrong servo ID, on every attempt";
    case DxlFailure::kWrongLength:
      return "dynamixel: a status packet with the wrong length, on every attempt";
    case DxlFailure::kServoError:
      return "dynamixel: the servo answered with an error number, on every attempt";
    case DxlFailure::kHardwareAlert:
      return "dynamixel: a servo reports a hardware error (alert bit)";
  }
  return "dynamixel: failed";
}

std::string Hex(unsigned value) {
  char text[8];
  std::snprintf(text, sizeof(text), "0x%02X", value & 0xFFu);
  return text;
}

// the bits of Hardware Error Status (ROBOTIS e-Manual, XM540-W270, Control Table: Hardware Error
// Status (70))
std::string HardwareErrorBits(int status) {
  static const char* const kBits[8] = {
      "input voltage",    nullptr,    "overheating", "motor encoder",
      "electrical shock", "overload", nullptr,       nullptr};
  std::string names;
  for (int bit = 0; bit < 8; ++bit) {
    if ((status & (1 << bit)) == 0) continue;
    if (!names.empty()) names += ", ";
    names += kBits[bit] != nullptr ? kBits[bit] : "bit " + std::to_string(bit);
  }
  return names.empty() ? "no bit set" : names;
}

std::string Bytes(std::uint16_t n) { return std::to_string(n) + (n == 1 ? " byte" : " bytes"); }

std::string Request(const DxlFault& f) {
  switch (f.instruction) {
    case DxlInstruction::kPing:
      return "Ping";
    case DxlInstruction::kReboot:
      return "Reboot";
    case DxlInstruction::kRead:
      return "Read of " + Bytes(f.length) + " at address " + std::to_string(f.address);
    case DxlInstruction::kWrite:
      return "Write of " + Bytes(f.length) + " at address " + std::to_string(f.address);
    case DxlInstruction::kSyncRead:
      return "Sync Read of " + Bytes(f.length) + " at address " + std::to_string(f.address);
    case DxlInstruction::kSyncWrite:
      return "Sync Write of " + Bytes(f.length) + " at address " + std::to_string(f.address);
    default:
      return "instruction " + Hex(static_cast<unsigned>(f.instruction));
  }
}

}  // namespace

std::string DynamixelBusConfig::Validate() const {
  if (!(timeout_s > 0.0 && timeout_s <= 1.0)) return "timeout_s must be in (0, 1] s";
  if (max_retries < 0 || max_retries > 10) return "max_retries must be in [0, 10]";
  return {};
}

DynamixelBus::DynamixelBus(SerialPort* port, const DynamixelBusConfig& config)
    : port_(port), config_(config) {
  if (const std::string error = config_.Validate(); !error.empty()) {
    throw std::invalid_argument("DynamixelBusConfig: " + error);
  }
}

void DynamixelBus::SetServoName(std::uint8_t id, const char* name) {
  if (id <= kDxlMaxId) names_[id] = name;
}

Status DynamixelBus::Ping(std::uint8_t id, DxlPingInfo* info) noexcept {
  EncodePing(id, &request_);
  std::uint8_t reply[3] = {0, 0, 0};
  const Status s = Transact(DxlInstruction::kPing, 0, 0, &id, 1, 3, reply);
  if (s.ok() || fault_.failure == DxlFailure::kHardwareAlert) {
    info->model_number = static_cast<std::uint16_t>(GetLittleEndian(reply, 2));
    info->firmware_version = reply[2];
  }
  return s;
}

Status DynamixelBus::Read(std::uint8_t id, std::uint16_t address, std::uint16_t length,
                          std::uint8_t* data) noexcept {
  EncodeRead(id, address, length, &request_);
  return Transact(DxlInstruction::kRead, address, length, &id, 1, length, data);
}

Status DynamixelBus::Write(std::uint8_t id, std::uint16_t address, const std::uint8_t* data,
                           std::uint16_t length) noexcept {
  EncodeWrite(id, address, data, length, &request_);
  return Transact(DxlInstruction::kWrite, address, length, &id, 1, 0, nullptr);
}

Status DynamixelBus::Reboot(std::uint8_t id) noexcept {
  EncodeReboot(id, &request_);
  return Transact(DxlInstruction::kReboot, 0, 0, &id, 1, 0, nullptr);
}

Status DynamixelBus::SyncWrite(std::uint16_t address, std::uint16_t length, const std::uint8_t* ids,
                               std::size_t n_ids, const std::uint8_t* data) noexcept {
  EncodeSyncWrite(address, length, ids, n_ids, data, &request_);
  return Transact(DxlInstruction::kSyncWrite, address, length, nullptr, 0, 0, nullptr);
}

Status DynamixelBus::SyncRead(std::uint16_t address, std::uint16_t length, const std::uint8_t* ids,
                              std::size_t n_ids, std::uint8_t* data) noexcept {
  EncodeSyncRead(address, length, ids, n_ids, &request_);
  return Transact(DxlInstruction::kSyncRead, address, length, ids, n_ids, length, data);
}

Status DynamixelBus::Transact(DxlInstruction instruction, std::uint16_t address,
                              std::uint16_t length, const std::uint8_t* reply_ids,
                              std::size_t n_replies, std::uint16_t reply_length,
                              std::uint8_t* reply_data) noexcept {
  if (request_.size == 0) {
    // the encoder refused: an ID out of range or a packet too long
    fault_ = DxlFault{};
    fault_.failure = DxlFailure::kMalformed;
    fault_.instruction = instruction;
    fault_.address = address;
    fault_.length = length;
    fault_.decode = DxlDecodeStatus::kBadLength;
    return {StatusCode::kFailed, "dynamixel: the request cannot be encoded (ID or length)"};
  }
  ++counters_.transactions;
  const int attempts = config_.max_retries + 1;
  for (int attempt = 1; attempt <= attempts; ++attempt) {
    if (attempt > 1) ++retries_;
    fault_ = DxlFault{};
    int alert_id = -1;
    std::uint8_t alert_error = 0;
    // a late reply to an earlier attempt must not be taken for this one's
    port_->FlushInput();
    stream_.Clear();
    bool done = false;
    if (!port_->WriteAll(request_.data.data(), request_.size, config_.timeout_s)) {
      fault_.failure = DxlFailure::kPortError;
      fault_.errno_value = port_->errno_value();
    } else {
      done = Attempt(reply_ids, n_replies, reply_length, reply_data, &alert_id, &alert_error);
    }
    fault_.instruction = instruction;
    fault_.address = address;
    fault_.length = length;
    fault_.attempts = attempt;
    if (!done) {
      Count(fault_.failure);
      continue;
    }
    if (alert_id < 0) {
      fault_ = DxlFault{};
      return Status::Ok();
    }
    // the data is good, but the servo has a hardware error: find out which (one attempt)
    const DxlFault alert = [&] {
      DxlFault f = fault_;
      f.failure = DxlFailure::kHardwareAlert;
      f.id = alert_id;
      f.error = alert_error;
      return f;
    }();
    const std::uint8_t id = static_cast<std::uint8_t>(alert_id);
    std::uint8_t status = 0;
    int ignored_id = -1;
    std::uint8_t ignored_error = 0;
    EncodeRead(id, kDxlHardwareErrorStatus.address, 1, &request_);
    port_->FlushInput();
    stream_.Clear();
    const bool read = port_->WriteAll(request_.data.data(), request_.size, config_.timeout_s) &&
                      Attempt(&id, 1, 1, &status, &ignored_id, &ignored_error);
    fault_ = alert;
    fault_.hardware_error_status = read ? status : -1;
    ++counters_.hardware_alerts;
    ++counters_.failed;
    return {StatusCode::kFailed, Detail(DxlFailure::kHardwareAlert)};
  }
  ++counters_.failed;
  return {StatusCode::kFailed, Detail(fault_.failure)};
}

void DynamixelBus::Count(DxlFailure failure) noexcept {
  switch (failure) {
    case DxlFailure::kTimeout:
      ++counters_.timeouts;
      break;
    case DxlFailure::kBadCrc:
      ++counters_.bad_crc;
      break;
    case DxlFailure::kMalformed:
      ++counters_.malformed;
      break;
    case DxlFailure::kWrongId:
      ++counters_.wrong_id;
      break;
    case DxlFailure::kWrongLength:
      ++counters_.wrong_length;
      break;
    case DxlFailure::kServoError:
      ++counters_.servo_errors;
      break;
    case DxlFailure::kPortError:
      ++counters_.port_errors;
      break;
    case DxlFailure::kNone:
    case DxlFailure::kHardwareAlert:
      break;
  }
}

bool DynamixelBus::Attempt(const std::uint8_t* reply_ids, std::size_t n_replies,
                           std::uint16_t reply_length, std::uint8_t* reply_data, int* alert_id,
                           std::uint8_t* alert_error) noexcept {
  const Clock::time_point deadline =
      Clock::now() +
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.timeout_s));
  std::size_t replies = 0;
  bool failed = false;
  // the first problem is the one reported; true if this is it
  const auto fail = [&](DxlFailure failure, int id) {
    if (failed) return false;
    failed = true;
    fault_.failure = failure;
    fault_.id = id;
    return true;
  };
  // every expected reply is waited for, even after a bad one, so that none of this attempt's
  // replies is left to be read as the next attempt's
  while (replies < n_replies) {
    const DxlDecodeStatus s = stream_.Next(&reply_);
    if (s == DxlDecodeStatus::kNoHeader || s == DxlDecodeStatus::kTruncated) {
      const double remaining_s = std::chrono::duration<double>(deadline - Clock::now()).count();
      if (remaining_s <= 0.0) break;
      const long k = port_->Read(scratch_.data(), scratch_.size(), remaining_s);
      if (k < 0) {
        fail(DxlFailure::kPortError, reply_ids[replies]);
        fault_.errno_value = port_->errno_value();
        return false;
      }
      // after kNoHeader or kTruncated the stream has room for a whole scratch buffer
      stream_.Append(scratch_.data(), static_cast<std::size_t>(k));
      continue;
    }
    if (s == DxlDecodeStatus::kNotStatus) continue;  // an echo of a request: not a reply
    const int expected = reply_ids[replies];
    ++replies;
    if (s != DxlDecodeStatus::kOk) {
      if (s == DxlDecodeStatus::kBadCrc) {
        fail(DxlFailure::kBadCrc, expected);
      } else if (fail(DxlFailure::kMalformed, expected)) {
        fault_.decode = s;
      }
    } else if (reply_.id != expected) {
      if (fail(DxlFailure::kWrongId, expected)) fault_.received_id = reply_.id;
    } else if (reply_.error_number() != 0) {
      if (fail(DxlFailure::kServoError, expected)) fault_.error = reply_.error;
    } else if (reply_.n_params != reply_length) {
      if (fail(DxlFailure::kWrongLength, expected)) fault_.received_params = reply_.n_params;
    } else if (!failed) {
      if (reply_length > 0) {
        std::memcpy(reply_data + (replies - 1) * reply_length, reply_.params.data(), reply_length);
      }
      if (reply_.alert() && *alert_id < 0) {
        *alert_id = expected;
        *alert_error = reply_.error;
      }
    }
  }
  if (failed) return false;
  if (replies < n_replies) {
    fail(DxlFailure::kTimeout, reply_ids[replies]);
    return false;
  }
  return true;
}

std::string DynamixelBus::Describe(const DxlFault& f) const {
  std::string text = "serial port " + port_->path();
  if (f.id >= 0) {
    text += ", servo ID " + std::to_string(f.id);
    if (f.id <= kDxlMaxId && names_[f.id] != nullptr)
      text += std::string(" (") + names_[f.id] + ")";
  }
  text += ": ";
  switch (f.failure) {
    case DxlFailure::kNone:
      return text + "no failure";
    case DxlFailure::kPortError:
      text += std::string("the port failed (") + std::strerror(f.errno_value) + ")";
      break;
    case DxlFailure::kTimeout:
      text +=
          "no status packet within " + std::to_string(std::lround(config_.timeout_s * 1e3)) + " ms";
      break;
    case DxlFailure::kBadCrc:
      text += "the status packet failed its CRC check";
      break;
    case DxlFailure::kMalformed:
      text += std::string("malformed status packet (") + ToString(f.decode) + ")";
      break;
    case DxlFailure::kWrongId:
      text += "the status packet came from ID " + std::to_string(f.received_id);
      break;
    case DxlFailure::kWrongLength:
      text += "the status packet carried " + std::to_string(f.received_params) +
              " parameter bytes, expected " + std::to_string(f.length);
      break;
    case DxlFailure::kServoError:
      text += std::string("the servo answered ") + DxlErrorName(f.error) + " (ERR " + Hex(f.error) +
              ")";
      break;
    case DxlFailure::kHardwareAlert:
      text += "the servo reports a hardware error (alert bit";
      text += f.hardware_error_status >= 0
                  ? "; Hardware Error Status " +
                        Hex(static_cast<unsigned>(f.hardware_error_status)) + ": " +
                        HardwareErrorBits(f.hardware_error_status)
                  : std::string("; Hardware Error Status unreadable");
      text += "); reboot the servo or power-cycle the arm";
      break;
  }
  text += " in reply to " + Request(f);
  text += " (" + std::to_string(f.attempts) + (f.attempts == 1 ? " attempt)" : " attempts)");
  return text;
}

void DynamixelBus::Throw() const { throw DeviceError(Describe(fault_)); }

DxlPingInfo DynamixelBus::PingOrThrow(std::uint8_t id) {
  DxlPingInfo info;
  if (Ping(id, &info).code == StatusCode::kFailed) Throw();
  return info;
}

std::uint32_t DynamixelBus::ReadOrThrow(std::uint8_t id, std::uint16_t address,
                                        std::uint16_t size) {
  std::uint8_t data[4] = {0, 0, 0, 0};
  if (size > 4) throw std::invalid_argument("DynamixelBus::ReadOrThrow: size above 4 bytes");
  if (Read(id, address, size, data).code == StatusCode::kFailed) Throw();
  return GetLittleEndian(data, size);
}

void DynamixelBus::WriteOrThrow(std::uint8_t id, std::uint16_t address, std::uint16_t size,
                                std::uint32_t value) {
  std::uint8_t data[4];
  if (size > 4) throw std::invalid_argument("DynamixelBus::WriteOrThrow: size above 4 bytes");
  PutLittleEndian(value, size, data);
  if (Write(id, address, data, size).code == StatusCode::kFailed) Throw();
}

}  // namespace teleop::app
