#pragma once
/// Dynamixel Protocol 2.0 packets (ROBOTIS e-Manual, Protocol 2.0: Instruction Packet, Status
/// Packet, Packet Process; ROBOTIS e-Manual, CRC Calculation): the CRC, instruction and status
/// packet encoding with byte stuffing, and decoding of received bytes, one packet or a stream of
/// them.
///
///   FF FF FD 00 | ID | LEN_L LEN_H | INST | [ERR] | PARAM... | CRC_L CRC_H
///
/// LEN counts INST, ERR (status packets only), the stuffed parameters and the two CRC bytes.
/// Stuffing: inside the INST..PARAM field every FF FF FD becomes FF FF FD FD, so a header
/// (FF FF FD 00) never appears inside a packet; LEN and the CRC cover the stuffed bytes. The CRC
/// is CRC-16/BUYPASS (polynomial 0x8005, initial 0, no reflection, no final XOR) over every byte
/// from the first FF to the last parameter, sent low byte first. Multi-byte fields are
/// little-endian.
///
/// Pure functions over caller-owned, fixed-size buffers: std only (no Eigen, no I/O, no
/// exceptions, no allocation), so the file builds into the bus, the bus emulator and a libFuzzer
/// target alike. Every call is noexcept and never reads outside [bytes, bytes + n).

#include <array>
#include <cstddef>
#include <cstdint>

namespace teleop::app {

/// Instruction codes (ROBOTIS e-Manual, Protocol 2.0: Instruction).
enum class DxlInstruction : std::uint8_t {
  kPing = 0x01,
  kRead = 0x02,
  kWrite = 0x03,
  kRegWrite = 0x04,
  kAction = 0x05,
  kFactoryReset = 0x06,
  kReboot = 0x08,
  kClear = 0x10,
  kStatus = 0x55,  ///< the instruction byte of every status (return) packet
  kSyncRead = 0x82,
  kSyncWrite = 0x83,
  kBulkRead = 0x92,
  kBulkWrite = 0x93,
};

/// The error number in bits 6..0 of a status packet's ERR byte (ROBOTIS e-Manual, Protocol 2.0:
/// Status Packet, Error).
enum class DxlErrorNumber : std::uint8_t {
  kNone = 0x00,
  kResultFail = 0x01,
  kInstructionError = 0x02,
  kCrcError = 0x03,
  kDataRangeError = 0x04,
  kDataLengthError = 0x05,
  kDataLimitError = 0x06,
  kAccessError = 0x07,
};

inline constexpr std::uint8_t kDxlBroadcastId = 0xFE;
inline constexpr std::uint8_t kDxlMaxId = 252;
/// Bit 7 of ERR: the servo has a hardware error (read Hardware Error Status, address 70).
inline constexpr std::uint8_t kDxlAlertBit = 0x80;
/// The longest packet handled, stuffed, header and CRC included (the ROBOTIS SDK's buffer size).
inline constexpr std::size_t kDxlMaxPacketBytes = 1024;

/// CRC-16/BUYPASS of `n` bytes, continuing from `crc` (0 to start). Check value: "123456789" →
/// 0xFEE8.
std::uint16_t Crc16(const std::uint8_t* bytes, std::size_t n, std::uint16_t crc = 0) noexcept;

/// An encoded packet, ready to send.
struct DxlBytes {
  std::array<std::uint8_t, kDxlMaxPacketBytes> data{};
  std::size_t size{0};
};

/// A decoded packet: an instruction, or a status packet (instruction == kStatus, with `error`).
struct DxlPacket {
  std::uint8_t id{0};
  std::uint8_t instruction{0};
  std::uint8_t error{0};  ///< the ERR byte of a status packet (0 for instructions)
  std::size_t n_params{0};
  std::array<std::uint8_t, kDxlMaxPacketBytes> params{};  ///< unstuffed; the first n_params

  bool is_status() const {
    return instruction == static_cast<std::uint8_t>(DxlInstruction::kStatus);
  }
  bool alert() const { return (error & kDxlAlertBit) != 0; }
  std::uint8_t error_number() const { return error & 0x7F; }
};

/// "Access Error", ..., for the error number in an ERR byte (the alert bit is ignored);
/// "unknown error number" above 7.
const char* DxlErrorName(std::uint8_t error) noexcept;

/// Encoders: write the whole stuffed packet with its CRC into `out`. They return false, and leave
/// out->size = 0, if the packet would exceed kDxlMaxPacketBytes or the ID is not addressable
/// (0–252, or 254 = broadcast for instructions).
bool EncodeInstruction(std::uint8_t id, DxlInstruction instruction, const std::uint8_t* params,
                       std::size_t n_params, DxlBytes* out) noexcept;
/// A status packet from servo `id` (0–252) with ERR byte `error`.
bool EncodeStatus(std::uint8_t id, std::uint8_t error, const std::uint8_t* params,
                  std::size_t n_params, DxlBytes* out) noexcept;
bool EncodePing(std::uint8_t id, DxlBytes* out) noexcept;
/// Read `length` bytes from `address`.
bool EncodeRead(std::uint8_t id, std::uint16_t address, std::uint16_t length,
                DxlBytes* out) noexcept;
/// Write `n` bytes of `data` from `address`.
bool EncodeWrite(std::uint8_t id, std::uint16_t address, const std::uint8_t* data, std::size_t n,
                 DxlBytes* out) noexcept;
bool EncodeReboot(std::uint8_t id, DxlBytes* out) noexcept;
/// Broadcast Sync Read of `length` bytes at `address` from `ids` (each replies in this order).
bool EncodeSyncRead(std::uint16_t address, std::uint16_t length, const std::uint8_t* ids,
                    std::size_t n_ids, DxlBytes* out) noexcept;
/// Broadcast Sync Write: `data` holds n_ids × length bytes, servo by servo in the order of `ids`.
bool EncodeSyncWrite(std::uint16_t address, std::uint16_t length, const std::uint8_t* ids,
                     std::size_t n_ids, const std::uint8_t* data, DxlBytes* out) noexcept;

/// What a decoder found, first match wins.
enum class DxlDecodeStatus : std::uint8_t {
  kOk,              ///< a whole, valid packet of the kind asked for
  kNoHeader,        ///< no FF FF FD 00 in the bytes
  kTruncated,       ///< a header, but the packet's bytes have not all arrived
  kBadId,           ///< ID 253 or 255, or a status packet from the broadcast ID
  kBadLength,       ///< LEN below the minimum (3, status 4) or the packet above kDxlMaxPacketBytes
  kBadCrc,          ///< the CRC over the stuffed bytes does not match
  kBadStuffing,     ///< FF FF FD inside the packet not followed by the stuffing FD
  kNotStatus,       ///< a valid instruction packet where a status packet was expected
  kNotInstruction,  ///< a valid status packet where an instruction packet was expected
};
/// "ok", "no header", "truncated", "bad ID", "bad length", "bad CRC", "bad stuffing", ...
const char* ToString(DxlDecodeStatus status) noexcept;

struct DxlDecodeResult {
  DxlDecodeStatus status{DxlDecodeStatus::kNoHeader};
  /// Offset of the header the result is about (n when there is none).
  std::size_t start{0};
  /// How many leading bytes the caller may drop and look past:
  ///   kOk, kNotStatus, kNotInstruction  up to the packet's last CRC byte
  ///   kNoHeader                         all but a trailing FF, FF FF or FF FF FD
  ///   kTruncated                        the bytes before the header
  ///   the other errors                  up to the header's first byte included: the search
  ///                                     resumes inside, so a corrupted LEN never swallows the
  ///                                     packet behind it
  std::size_t consumed{0};
  bool ok() const { return status == DxlDecodeStatus::kOk; }
};

/// Finds the first header in bytes[0, n) and decodes the status packet there into `packet`
/// (untouched unless kOk). Bytes before the header are skipped (see `consumed`).
DxlDecodeResult DecodeStatus(const std::uint8_t* bytes, std::size_t n, DxlPacket* packet) noexcept;
/// The same for an instruction packet (what a servo receives).
DxlDecodeResult DecodeInstruction(const std::uint8_t* bytes, std::size_t n,
                                  DxlPacket* packet) noexcept;

/// Splits a byte stream, read piece by piece from a port, into packets of one kind: a Sync Read
/// reply holds several status packets back to back, and a bus may deliver noise in between.
/// Fixed capacity (2 × kDxlMaxPacketBytes), no allocation.
///
///   stream.Append(bytes, n);
///   while (true) { status = stream.Next(&packet); if kNoHeader or kTruncated: read more; ... }
///
/// Next() reports each bad header once (its bytes are dropped, the search resumes behind its
/// first byte) and returns kNoHeader or kTruncated when it needs more bytes; after that there is
/// always room for kDxlMaxPacketBytes more.
class DxlPacketStream {
 public:
  enum class Kind : std::uint8_t { kStatus, kInstruction };
  explicit DxlPacketStream(Kind kind = Kind::kStatus) : kind_(kind) {}

  /// Appends up to n bytes; returns how many fitted.
  std::size_t Append(const std::uint8_t* bytes, std::size_t n) noexcept;
  /// The next packet or error; `packet` is written only on kOk.
  DxlDecodeStatus Next(DxlPacket* packet) noexcept;
  /// Drops everything buffered.
  void Clear() noexcept { begin_ = end_ = 0; }

  std::size_t buffered() const { return end_ - begin_; }
  /// Bytes dropped so far that were not part of a packet of the right kind.
  std::size_t discarded() const { return discarded_; }

 private:
  Kind kind_;
  std::array<std::uint8_t, 2 * kDxlMaxPacketBytes> buffer_{};
  std::size_t begin_{0};
  std::size_t end_{0};
  std::size_t discarded_{0};
};

/// Little-endian fields (1, 2 or 4 bytes).
std::uint32_t GetLittleEndian(const std::uint8_t* bytes, int size) noexcept;
void PutLittleEndian(std::uint32_t value, int size, std::uint8_t* bytes) noexcept;

/// The libFuzzer entry point: decodes every status and instruction packet it can find in
/// data[0, n), one call and as a stream fed in pieces, and aborts if an invariant breaks (a
/// decoder reading past n or not making progress, a decoded packet that does not re-encode to
/// the very bytes it came from, a stream that disagrees with the one-shot decoder).
void FuzzDecodeStatus(const std::uint8_t* data, std::size_t n);

}  // namespace teleop::app
