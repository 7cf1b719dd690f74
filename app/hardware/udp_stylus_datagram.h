#pragma once
/// The UDP stylus wire format: a stylus datagram (sender → testbed) carries one reading of a
/// stylus in its device frame D, and a force datagram (testbed → sender) the force to render,
/// naming the stylus datagram it answers. Standard C++ only (no Eigen, no sockets): the libFuzzer
/// target of tests/fuzz compiles this file on its own with clang.
///
/// Every field is little-endian whatever the host; f64 is IEEE 754 binary64, u32/u16/u8 unsigned.
/// A datagram is exactly its size below (no padding, no trailing bytes), and decoding is strict so
/// that a datagram decodes to exactly one set of values and encodes back to the same bytes.
///
/// Stylus datagram, version 1: 44 bytes, plus 32 with an orientation, plus 24 with joint angles.
///
///   offset  type     field            unit / meaning
///   ------  -------  ---------------  ------------------------------------------------------------
///        0  u8[4]    magic            "TPSD" (54 50 53 44)
///        4  u16      version          1
///        6  u8       flags            bit 0: orientation present, bit 1: joint angles present;
///                                     bits 2–7 must be 0
///        7  u8       buttons          bit 0: button 1 (the clutch), bit 1: button 2;
///                                     bits 2–7 must be 0
///        8  u32      sequence         +1 per datagram, wrapping at 2^32
///       12  f64      t_sender_s       [s], the sender's clock (reported, never trusted for age)
///       20  f64[3]   p_DS_m           [m] x, y, z of the stylus tip in D
///       44  f64[4]   q_DS_wxyz        orientation of the stylus in D, unit quaternion w, x, y, z
///                                     (|‖q‖ − 1| ≤ 1e-3); only with flags bit 0
///   44|76   f64[3]   theta_rad        [rad] the three actuated joint angles; only with flags bit 1
///
/// Force datagram, version 1: 48 bytes.
///
///   offset  type     field            unit / meaning
///   ------  -------  ---------------  ------------------------------------------------------------
///        0  u8[4]    magic            "TPFD" (54 50 46 44)
///        4  u16      version          1
///        6  u16      flags            none defined: must be 0
///        8  u32      sequence         +1 per force datagram, wrapping at 2^32
///       12  u32      answers          sequence of the newest stylus datagram the testbed accepted
///       16  f64      t_s              [s], the testbed's clock when the force was written
///       24  f64[3]   f_D_n            [N] force on the operator's hand, expressed in D
///
/// Decoding checks, in this order: size at least the 8-byte header, magic, version, flag (and
/// button) bits, exact size for the flags, every number finite, the quaternion unit. The first
/// failure is the reason returned. All functions are noexcept, allocate nothing and never touch a
/// byte outside [data, data + n) or [out, out + capacity). RT-safe.

#include <array>
#include <cstddef>
#include <cstdint>

namespace teleop::app {

/// Why a datagram was rejected (kOk: it was not).
enum class DatagramError : std::uint8_t {
  kOk = 0,
  kWrongSize,          ///< shorter than the header, or not the size its flags call for
  kWrongMagic,         ///< not "TPSD" / "TPFD"
  kWrongVersion,       ///< a version this build does not read
  kUnknownFlags,       ///< a flag or button bit that is not defined
  kNonFinite,          ///< a NaN or infinite number
  kNotUnitQuaternion,  ///< orientation with |‖q‖ − 1| > 1e-3
};

/// A short name for logs: "ok", "wrong_size", ...
const char* ToString(DatagramError error) noexcept;

/// One stylus reading as sent. Orientation and joint angles are sent only when flagged.
struct StylusDatagram {
  std::uint32_t sequence{0};
  double t_sender_s{0.0};                               ///< [s], sender's clock
  std::array<double, 3> p_DS_m{0.0, 0.0, 0.0};          ///< [m], in D
  bool has_orientation{false};                          ///< q_DS_wxyz is sent
  std::array<double, 4> q_DS_wxyz{1.0, 0.0, 0.0, 0.0};  ///< unit quaternion w, x, y, z
  bool has_joint_angles{false};                         ///< theta_rad is sent
  std::array<double, 3> theta_rad{0.0, 0.0, 0.0};       ///< [rad]
  bool clutch{false};                                   ///< button 1
  bool button2{false};                                  ///< button 2
};

/// One force command as sent back.
struct ForceDatagram {
  std::uint32_t sequence{0};
  std::uint32_t answers{0};                    ///< sequence of the stylus datagram it answers
  double t_s{0.0};                             ///< [s], testbed's clock
  std::array<double, 3> f_D_n{0.0, 0.0, 0.0};  ///< [N], in D
};

inline constexpr std::uint16_t kDatagramVersion = 1;
inline constexpr std::size_t kDatagramHeaderBytes = 8;
inline constexpr std::size_t kStylusDatagramMinBytes = 44;   ///< position only
inline constexpr std::size_t kStylusDatagramMaxBytes = 100;  ///< orientation and joint angles
inline constexpr std::size_t kForceDatagramBytes = 48;

/// Bytes the stylus datagram `d` encodes to (44, 68, 76 or 100).
std::size_t StylusDatagramBytes(const StylusDatagram& d) noexcept;

/// Writes `d` to out[0, capacity); returns the bytes written, or 0 (nothing written) if capacity
/// is too small. Values are written as they are: the decoder, not the encoder, checks them.
std::size_t EncodeStylusDatagram(const StylusDatagram& d, std::uint8_t* out,
                                 std::size_t capacity) noexcept;
std::size_t EncodeForceDatagram(const ForceDatagram& d, std::uint8_t* out,
                                std::size_t capacity) noexcept;

/// Decodes data[0, n) into *out. On any error returns the reason and leaves *out unchanged.
DatagramError DecodeStylusDatagram(const std::uint8_t* data, std::size_t n,
                                   StylusDatagram* out) noexcept;
DatagramError DecodeForceDatagram(const std::uint8_t* data, std::size_t n,
                                  ForceDatagram* out) noexcept;

/// Fuzzing entry points (tests/fuzz): decode data[0, n); when it decodes, encode the values again
/// and check that the bytes are the input and decode to the same values. Aborts on any violation.
void FuzzDecodeStylusDatagram(const std::uint8_t* data, std::size_t n);
void FuzzDecodeForceDatagram(const std::uint8_t* data, std::size_t n);

}  // namespace teleop::app
