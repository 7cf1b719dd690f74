#include "app/hardware/udp_stylus_datagram.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

namespace teleop::app {
namespace {

constexpr std::uint8_t kStylusMagic[4] = {'T', 'P', 'S', 'D'};
constexpr std::uint8_t kForceMagic[4] = {'T', 'P', 'F', 'D'};

constexpr std::uint8_t kFlagOrientation = 1u << 0;
constexpr std::uint8_t kFlagJointAngles = 1u << 1;
constexpr std::uint8_t kButton1 = 1u << 0;
constexpr std::uint8_t kButton2 = 1u << 1;

constexpr std::size_t kOrientationBytes = 4 * 8;
constexpr std::size_t kJointAngleBytes = 3 * 8;
constexpr double kUnitTolerance = 1e-3;

// ---- little-endian writes and reads at a known-good offset ----

void PutU16(std::uint16_t v, std::uint8_t* p) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}

void PutU32(std::uint32_t v, std::uint8_t* p) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}

void PutF64(double v, std::uint8_t* p) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof(bits));
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::uint8_t>(bits >> (8 * i));
}

std::uint16_t GetU16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}

std::uint32_t GetU32(const std::uint8_t* p) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(p[i]) << (8 * i);
  return v;
}

double GetF64(const std::uint8_t* p) {
  std::uint64_t bits = 0;
  for (int i = 0; i < 8; ++i) bits |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  double v;
  std::memcpy(&v, &bits, sizeof(v));
  return v;
}

// reads n doubles from p into out; false if any is not finite
template <std::size_t N>
bool GetFinite(const std::uint8_t* p, std::array<double, N>* out) {
  for (std::size_t i = 0; i < N; ++i) {
    (*out)[i] = GetF64(p + 8 * i);
    if (!std::isfinite((*out)[i])) return false;
  }
  return true;
}

template <std::size_t N>
void PutAll(const std::array<double, N>& values, std::uint8_t* p) {
  for (std::size_t i = 0; i < N; ++i) PutF64(values[i], p + 8 * i);
}

// the size, magic and version checks both datagrams share
DatagramError CheckHeader(const std::uint8_t* data, std::size_t n, const std::uint8_t* magic) {
  if (n < kDatagramHeaderBytes) return DatagramError::kWrongSize;
  if (std::memcmp(data, magic, 4) != 0) return DatagramError::kWrongMagic;
  if (GetU16(data + 4) != kDatagramVersion) return DatagramError::kWrongVersion;
  return DatagramError::kOk;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(a)) == 0; }

template <std::size_t N>
bool SameBits(const std::array<double, N>& a, const std::array<double, N>& b) {
  for (std::size_t i = 0; i < N; ++i) {
    if (!SameBits(a[i], b[i])) return false;
  }
  return true;
}

bool SameValues(const StylusDatagram& a, const StylusDatagram& b) {
  return a.sequence == b.sequence && SameBits(a.t_sender_s, b.t_sender_s) &&
         SameBits(a.p_DS_m, b.p_DS_m) && a.has_orientation == b.has_orientation &&
         (!a.has_orientation || SameBits(a.q_DS_wxyz, b.q_DS_wxyz)) &&
         a.has_joint_angles == b.has_joint_angles &&
         (!a.has_joint_angles || SameBits(a.theta_rad, b.theta_rad)) && a.clutch == b.clutch &&
         a.button2 == b.button2;
}

bool SameValues(const ForceDatagram& a, const ForceDatagram& b) {
  return a.sequence == b.sequence && a.answers == b.answers && SameBits(a.t_s, b.t_s) &&
         SameBits(a.f_D_n, b.f_D_n);
}

}  // namespace

const char* ToString(DatagramError error) noexcept {
  switch (error) {
    case DatagramError::kOk:
      return "ok";
    case DatagramError::kWrongSize:
      return "wrong_size";
    case DatagramError::kWrongMagic:
      return "wrong_magic";
    case DatagramError::kWrongVersion:
      return "wrong_version";
    case DatagramError::kUnknownFlags:
      return "unknown_flags";
    case DatagramError::kNonFinite:
      return "non_finite";
    case DatagramError::kNotUnitQuaternion:
      return "not_unit_quaternion";
  }
  return "unknown";
}

std::size_t StylusDatagramBytes(const StylusDatagram& d) noexcept {
  return kStylusDatagramMinBytes + (d.has_orientation ? kOrientationBytes : 0) +
         (d.has_joint_angles ? kJointAngleBytes : 0);
}

std::size_t EncodeStylusDatagram(const StylusDatagram& d, std::uint8_t* out,
                                 std::size_t capacity) noexcept {
  const std::size_t bytes = StylusDatagramBytes(d);
  if (capacity < bytes) return 0;
  std::memcpy(out, kStylusMagic, 4);
  PutU16(kDatagramVersion, out + 4);
  out[6] = static_cast<std::uint8_t>((d.has_orientation ? kFlagOrientation : 0) |
                                     (d.has_joint_angles ? kFlagJointAngles : 0));
  out[7] = static_cast<std::uint8_t>((d.clutch ? kButton1 : 0) | (d.button2 ? kButton2 : 0));
  PutU32(d.sequence, out + 8);
  PutF64(d.t_sender_s, out + 12);
  PutAll(d.p_DS_m, out + 20);
  std::size_t offset = kStylusDatagramMinBytes;
  if (d.has_orientation) {
    PutAll(d.q_DS_wxyz, out + offset);
    offset += kOrientationBytes;
  }
  if (d.has_joint_angles) PutAll(d.theta_rad, out + offset);
  return bytes;
}

std::size_t EncodeForceDatagram(const ForceDatagram& d, std::uint8_t* out,
                                std::size_t capacity) noexcept {
  if (capacity < kForceDatagramBytes) return 0;
  std::memcpy(out, kForceMagic, 4);
  PutU16(kDatagramVersion, out + 4);
  PutU16(0, out + 6);
  PutU32(d.sequence, out + 8);
  PutU32(d.answers, out + 12);
  PutF64(d.t_s, out + 16);
  PutAll(d.f_D_n, out + 24);
  return kForceDatagramBytes;
}

DatagramError DecodeStylusDatagram(const std::uint8_t* data, std::size_t n,
                                   StylusDatagram* out) noexcept {
  const DatagramError header = CheckHeader(data, n, kStylusMagic);
  if (header != DatagramError::kOk) return header;
  const std::uint8_t flags = data[6];
  const std::uint8_t buttons = data[7];
  if ((flags & ~(kFlagOrientation | kFlagJointAngles)) != 0 ||
      (buttons & ~(kButton1 | kButton2)) != 0) {
    return DatagramError::kUnknownFlags;
  }
  // decode into a scratch copy so that a rejected datagram leaves *out as it was
  StylusDatagram d;
  d.has_orientation = (flags & kFlagOrientation) != 0;
  d.has_joint_angles = (flags & kFlagJointAngles) != 0;
  if (n != StylusDatagramBytes(d)) return DatagramError::kWrongSize;
  d.clutch = (buttons & kButton1) != 0;
  d.button2 = (buttons & kButton2) != 0;
  d.sequence = GetU32(data + 8);
  d.t_sender_s = GetF64(data + 12);
  if (!std::isfinite(d.t_sender_s) || !GetFinite(data + 20, &d.p_DS_m)) {
    return DatagramError::kNonFinite;
  }
  std::size_t offset = kStylusDatagramMinBytes;
  if (d.has_orientation) {
    if (!GetFinite(data + offset, &d.q_DS_wxyz)) return DatagramError::kNonFinite;
    offset += kOrientationBytes;
  }
  if (d.has_joint_angles && !GetFinite(data + offset, &d.theta_rad)) {
    return DatagramError::kNonFinite;
  }
  if (d.has_orientation) {
    // a norm that overflows is inf and fails the test like any other non-unit one
    const std::array<double, 4>& q = d.q_DS_wxyz;
    const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (!(std::abs(norm - 1.0) <= kUnitTolerance)) return DatagramError::kNotUnitQuaternion;
  }
  *out = d;
  return DatagramError::kOk;
}

DatagramError DecodeForceDatagram(const std::uint8_t* data, std::size_t n,
                                  ForceDatagram* out) noexcept {
  const DatagramError header = CheckHeader(data, n, kForceMagic);
  if (header != DatagramError::kOk) return header;
  if (GetU16(data + 6) != 0) return DatagramError::kUnknownFlags;
  if (n != kForceDatagramBytes) return DatagramError::kWrongSize;
  ForceDatagram d;
  d.sequence = GetU32(data + 8);
  d.answers = GetU32(data + 12);
  d.t_s = GetF64(data + 16);
  if (!std::isfinite(d.t_s) || !GetFinite(data + 24, &d.f_D_n)) return DatagramError::kNonFinite;
  *out = d;
  return DatagramError::kOk;
}

void FuzzDecodeStylusDatagram(const std::uint8_t* data, std::size_t n) {
  StylusDatagram decoded;
  if (DecodeStylusDatagram(data, n, &decoded) != DatagramError::kOk) return;
  // the format is canonical: the values encode back to exactly the bytes they came from
  std::uint8_t again[kStylusDatagramMaxBytes];
  const std::size_t bytes = EncodeStylusDatagram(decoded, again, sizeof(again));
  if (bytes != n || std::memcmp(again, data, n) != 0) std::abort();
  StylusDatagram redecoded;
  if (DecodeStylusDatagram(again, bytes, &redecoded) != DatagramError::kOk) std::abort();
  if (!SameValues(decoded, redecoded)) std::abort();
}

void FuzzDecodeForceDatagram(const std::uint8_t* data, std::size_t n) {
  ForceDatagram decoded;
  if (DecodeForceDatagram(data, n, &decoded) != DatagramError::kOk) return;
  std::uint8_t again[kForceDatagramBytes];
  const std::size_t bytes = EncodeForceDatagram(decoded, again, sizeof(again));
  if (bytes != n || std::memcmp(again, data, n) != 0) std::abort();
  ForceDatagram redecoded;
  if (DecodeForceDatagram(again, bytes, &redecoded) != DatagramError::kOk) std::abort();
  if (!SameValues(decoded, redecoded)) std::abort();
}

}  // namespace teleop::app
