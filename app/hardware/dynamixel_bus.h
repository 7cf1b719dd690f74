#pragma once
/// DynamixelBus: Protocol 2.0 transactions over a SerialPort (ROBOTIS e-Manual, Protocol 2.0:
/// Instruction Details): Ping, Read, Write and Reboot answered by one status packet, Sync Write
/// answered by none, Sync Read answered by one status packet per ID, in the order of the IDs.
///
/// Every call sends its request and waits at most timeout_s for the replies. A timeout, a reply
/// that fails its CRC or is malformed, a reply from the wrong ID or with the wrong number of
/// parameters, or a servo error number in the ERR byte makes the attempt fail; the request is then
/// sent again (input flushed first), up to max_retries more times. After the last attempt the call
/// returns kFailed with a static detail, and last_fault() says which servo, what and how often;
/// Describe() turns that into words for a DeviceError. The *OrThrow calls, for configure time, do
/// exactly that.
///
/// A reply whose ERR byte has only the alert bit set is valid: its parameters are delivered, but
/// the call returns kFailed (kHardwareAlert, not retried: only a reboot clears it) after reading
/// the servo's Hardware Error Status (address 70) into the fault.
///
/// The Status calls are noexcept and do not allocate (fixed buffers); they block for at most
/// (max_retries + 1) × timeout_s plus the write time, which bounds them on the real-time path.

#include <array>
#include <cstdint>
#include <string>

#include "app/hardware/dynamixel_protocol.h"
#include "app/hardware/serial_port.h"
#include "core/status.h"

namespace teleop::app {

struct DynamixelBusConfig {
  /// Wait for the reply (all replies of a Sync Read) after each request [s], in (0, 1].
  double timeout_s{0.01};
  /// Further attempts after a failed one, 0–10.
  int max_retries{2};
  /// Empty if valid, else what is wrong.
  std::string Validate() const;
};

/// Why a transaction failed.
enum class DxlFailure : std::uint8_t {
  kNone,
  kPortError,      ///< the port refused a write or a read
  kTimeout,        ///< not every expected status packet arrived in time
  kBadCrc,         ///< a status packet failed its CRC check
  kMalformed,      ///< a status packet with a bad ID byte, LEN or stuffing
  kWrongId,        ///< a status packet from another servo than the one expected next
  kWrongLength,    ///< a status packet with another number of parameters than asked for
  kServoError,     ///< the servo answered with an error number (bits 6..0 of ERR)
  kHardwareAlert,  ///< the servo's alert bit: a hardware error is present
};

struct DxlFault {
  DxlFailure failure{DxlFailure::kNone};
  int id{-1};  ///< the servo whose reply was expected, or −1
  DxlInstruction instruction{DxlInstruction::kPing};
  std::uint16_t address{0};
  std::uint16_t length{0};
  int attempts{0};
  std::uint8_t error{0};                         ///< the ERR byte (kServoError, kHardwareAlert)
  int received_id{-1};                           ///< kWrongId: the ID that answered
  std::size_t received_params{0};                ///< kWrongLength: parameters received
  DxlDecodeStatus decode{DxlDecodeStatus::kOk};  ///< kMalformed: what the decoder found
  int hardware_error_status{-1};  ///< kHardwareAlert: address 70, or −1 if unreadable
  int errno_value{0};             ///< kPortError
};

/// Failed attempts by cause, since construction: each attempt counts once, under the first
/// problem it met (a lost reply in the middle of a Sync Read shows as the next servo's reply
/// where the lost one was expected: kWrongId; a lost last reply as a timeout).
struct DxlBusCounters {
  long transactions{0};  ///< calls that sent a request
  long failed{0};        ///< calls that failed after their last attempt
  long timeouts{0};
  long bad_crc{0};
  long malformed{0};
  long wrong_id{0};
  long wrong_length{0};
  long servo_errors{0};
  long port_errors{0};
  long hardware_alerts{0};
  /// Attempts that met a corrupted or lost reply: every cause but the servo's and the port's.
  long garbled() const { return timeouts + bad_crc + malformed + wrong_id + wrong_length; }
};

/// Model number and firmware version, as a Ping reports them.
struct DxlPingInfo {
  std::uint16_t model_number{0};
  std::uint8_t firmware_version{0};
};

class DynamixelBus {
 public:
  /// `port` must outlive the bus. Throws std::invalid_argument if config.Validate() fails.
  DynamixelBus(SerialPort* port, const DynamixelBusConfig& config);

  Status Ping(std::uint8_t id, DxlPingInfo* info) noexcept;
  /// Reads `length` bytes from `address` into data.
  Status Read(std::uint8_t id, std::uint16_t address, std::uint16_t length,
              std::uint8_t* data) noexcept;
  /// Writes `length` bytes of data from `address`; the servo's status confirms it.
  Status Write(std::uint8_t id, std::uint16_t address, const std::uint8_t* data,
               std::uint16_t length) noexcept;
  /// The servo confirms, then restarts (torque off, hardware error cleared).
  Status Reboot(std::uint8_t id) noexcept;
  /// Writes `length` bytes at `address` of each servo in ids; `data` holds n_ids × length bytes,
  /// servo by servo. No reply: only a port failure can fail it.
  Status SyncWrite(std::uint16_t address, std::uint16_t length, const std::uint8_t* ids,
                   std::size_t n_ids, const std::uint8_t* data) noexcept;
  /// Reads `length` bytes at `address` of each servo in ids into data (n_ids × length bytes,
  /// servo by servo).
  Status SyncRead(std::uint16_t address, std::uint16_t length, const std::uint8_t* ids,
                  std::size_t n_ids, std::uint8_t* data) noexcept;

  /// Configure-time forms: throw DeviceError(Describe(last_fault())) when the call fails.
  DxlPingInfo PingOrThrow(std::uint8_t id);
  /// An unsigned item of 1, 2 or 4 bytes.
  std::uint32_t ReadOrThrow(std::uint8_t id, std::uint16_t address, std::uint16_t size);
  void WriteOrThrow(std::uint8_t id, std::uint16_t address, std::uint16_t size,
                    std::uint32_t value);

  /// The last failure (failure kNone after a success).
  const DxlFault& last_fault() const { return fault_; }
  /// "serial port /dev/ttyDXL, servo ID 4 (elbow): no status packet within 10 ms to Read of 1
  /// byte at address 12 (3 attempts)". Not real-time (allocates).
  std::string Describe(const DxlFault& fault) const;
  /// A name for servo `id` in Describe ("elbow"); `name` must be a string literal or outlive
  /// the bus.
  void SetServoName(std::uint8_t id, const char* name);

  const DynamixelBusConfig& config() const { return config_; }
  const SerialPort& port() const { return *port_; }
  /// Transactions attempted again after a failed attempt, since construction.
  long retries() const { return retries_; }
  const DxlBusCounters& counters() const { return counters_; }

 private:
  // sends `request`, then collects one status packet from each of reply_ids in order, each with
  // `reply_length` parameters copied to reply_data; retried as the file comment says
  Status Transact(DxlInstruction instruction, std::uint16_t address, std::uint16_t length,
                  const std::uint8_t* reply_ids, std::size_t n_replies, std::uint16_t reply_length,
                  std::uint8_t* reply_data) noexcept;
  // one attempt: true if every reply arrived well formed; fills fault_ otherwise
  bool Attempt(const std::uint8_t* reply_ids, std::size_t n_replies, std::uint16_t reply_length,
               std::uint8_t* reply_data, int* alert_id, std::uint8_t* alert_error) noexcept;
  [[noreturn]] void Throw() const;
  void Count(DxlFailure failure) noexcept;  // a failed attempt

  SerialPort* port_;
  DynamixelBusConfig config_;
  DxlFault fault_;
  DxlBytes request_;
  DxlPacketStream stream_;
  DxlPacket reply_;
  std::array<std::uint8_t, kDxlMaxPacketBytes> scratch_{};
  std::array<const char*, kDxlMaxId + 1> names_{};
  long retries_{0};
  DxlBusCounters counters_;
};

}  // namespace teleop::app
