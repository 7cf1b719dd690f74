#include "app/hardware/dynamixel_protocol.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <vector>

namespace teleop::app {
namespace {

constexpr std::uint8_t kHeader[4] = {0xFF, 0xFF, 0xFD, 0x00};
// header (4), ID (1), LEN (2): the bytes in front of the stuffed field
constexpr std::size_t kPrefixBytes = 7;
constexpr std::size_t kCrcBytes = 2;

// table[b] = the CRC of the byte b << 8, for the byte-at-a-time form of the 0x8005 polynomial
constexpr std::array<std::uint16_t, 256> MakeCrcTable() {
  std::array<std::uint16_t, 256> table{};
  for (unsigned b = 0; b < 256; ++b) {
    unsigned crc = b << 8;
    for (int bit = 0; bit < 8; ++bit) crc = (crc & 0x8000u) ? (crc << 1) ^ 0x8005u : crc << 1;
    table[b] = static_cast<std::uint16_t>(crc & 0xFFFFu);
  }
  return table;
}
constexpr std::array<std::uint16_t, 256> kCrcTable = MakeCrcTable();

bool AddressableInstructionId(std::uint8_t id) { return id <= kDxlMaxId || id == kDxlBroadcastId; }

// header, ID, the field (INST, optional ERR, parameters) stuffed, then LEN and the CRC
bool Encode(std::uint8_t id, const std::uint8_t* head, std::size_t n_head,
            const std::uint8_t* params, std::size_t n_params, DxlBytes* out) {
  out->size = 0;
  std::uint8_t* p = out->data.data();
  const std::size_t capacity = out->data.size();
  std::memcpy(p, kHeader, sizeof(kHeader));
  p[4] = id;
  std::size_t pos = kPrefixBytes;
  int ff_run = 0;  // FF bytes just written (0, 1 or 2 and more)
  const auto put = [&](std::uint8_t byte) {
    if (pos + 1 + kCrcBytes > capacity) return false;
    p[pos++] = byte;
    if (byte == 0xFF) {
      ff_run = std::min(ff_run + 1, 2);
    } else if (byte == 0xFD && ff_run == 2) {
      // FF FF FD inside the field would read as a header: stuff an FD behind it
      if (pos + 1 + kCrcBytes > capacity) return false;
      p[pos++] = 0xFD;
      ff_run = 0;
    } else {
      ff_run = 0;
    }
    return true;
  };
  for (std::size_t k = 0; k < n_head; ++k) {
    if (!put(head[k])) return false;
  }
  for (std::size_t k = 0; k < n_params; ++k) {
    if (!put(params[k])) return false;
  }
  const std::size_t length = pos - kPrefixBytes + kCrcBytes;
  PutLittleEndian(static_cast<std::uint32_t>(length), 2, p + 5);
  PutLittleEndian(Crc16(p, pos), 2, p + pos);
  out->size = pos + kCrcBytes;
  return true;
}

// Removes the stuffing FD behind every FF FF FD of field[0, n), into `out` when not null.
// False if such a pattern is not followed by its FD.
bool Unstuff(const std::uint8_t* field, std::size_t n, std::uint8_t* out, std::size_t* n_out) {
  std::size_t k = 0;
  int ff_run = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const std::uint8_t byte = field[j];
    if (out != nullptr) out[k] = byte;
    ++k;
    if (byte == 0xFF) {
      ff_run = std::min(ff_run + 1, 2);
    } else if (byte == 0xFD && ff_run == 2) {
      if (j + 1 >= n || field[j + 1] != 0xFD) return false;
      ++j;  // the stuffing byte
      ff_run = 0;
    } else {
      ff_run = 0;
    }
  }
  *n_out = k;
  return true;
}

// how many trailing bytes of bytes[0, n) could be the start of a header (FF, FF FF, FF FF FD)
std::size_t HeaderPrefixAtEnd(const std::uint8_t* bytes, std::size_t n) {
  for (std::size_t k = 3; k > 0; --k) {
    if (n >= k && std::memcmp(bytes + n - k, kHeader, k) == 0) return k;
  }
  return 0;
}

DxlDecodeResult Decode(const std::uint8_t* bytes, std::size_t n, bool want_status,
                       DxlPacket* packet) {
  DxlDecodeResult r;
  std::size_t i = 0;
  bool found = false;
  for (; n >= sizeof(kHeader) && i <= n - sizeof(kHeader); ++i) {
    if (std::memcmp(bytes + i, kHeader, sizeof(kHeader)) == 0) {
      found = true;
      break;
    }
  }
  if (!found) {
    r.status = DxlDecodeStatus::kNoHeader;
    r.start = n;
    r.consumed = n - HeaderPrefixAtEnd(bytes, n);
    return r;
  }
  r.start = i;
  // a bad header: report it and let the search resume behind its first byte
  const auto bad = [&](DxlDecodeStatus status) {
    r.status = status;
    r.consumed = i + 1;
    return r;
  };
  const auto truncated = [&]() {
    r.status = DxlDecodeStatus::kTruncated;
    r.consumed = i;
    return r;
  };
  const std::uint8_t* p = bytes + i;
  const std::size_t available = n - i;
  // what can be judged from the first bytes is judged before waiting for the rest
  if (available <= 4) return truncated();
  if (!AddressableInstructionId(p[4])) return bad(DxlDecodeStatus::kBadId);
  if (available < kPrefixBytes) return truncated();
  const std::size_t length = GetLittleEndian(p + 5, 2);
  if (length < 1 + kCrcBytes || kPrefixBytes + length > kDxlMaxPacketBytes) {
    return bad(DxlDecodeStatus::kBadLength);
  }
  const std::size_t total = kPrefixBytes + length;
  if (available < total) return truncated();
  if (Crc16(p, total - kCrcBytes) != GetLittleEndian(p + total - kCrcBytes, 2)) {
    return bad(DxlDecodeStatus::kBadCrc);
  }
  const std::uint8_t* field = p + kPrefixBytes;
  const std::size_t n_field = length - kCrcBytes;
  std::size_t n_unstuffed = 0;
  if (!Unstuff(field, n_field, nullptr, &n_unstuffed)) return bad(DxlDecodeStatus::kBadStuffing);
  const bool is_status = field[0] == static_cast<std::uint8_t>(DxlInstruction::kStatus);
  if (is_status && n_unstuffed < 2) return bad(DxlDecodeStatus::kBadLength);  // no ERR byte
  if (is_status && p[4] > kDxlMaxId) return bad(DxlDecodeStatus::kBadId);
  r.consumed = i + total;
  if (is_status != want_status) {
    r.status = want_status ? DxlDecodeStatus::kNotStatus : DxlDecodeStatus::kNotInstruction;
    return r;
  }
  // valid: unstuff the whole field again (a pattern may span ERR and the parameters), this time
  // into the packet, then drop INST (and ERR) from the front
  const std::size_t n_head = is_status ? 2 : 1;
  packet->id = p[4];
  packet->instruction = field[0];
  packet->error = is_status ? field[1] : 0;
  Unstuff(field, n_field, packet->params.data(), &n_unstuffed);
  packet->n_params = n_unstuffed - n_head;
  std::memmove(packet->params.data(), packet->params.data() + n_head, packet->n_params);
  r.status = DxlDecodeStatus::kOk;
  return r;
}

}  // namespace

std::uint16_t Crc16(const std::uint8_t* bytes, std::size_t n, std::uint16_t crc) noexcept {
  for (std::size_t k = 0; k < n; ++k) {
    const unsigned index = ((crc >> 8) ^ bytes[k]) & 0xFFu;
    crc = static_cast<std::uint16_t>(((crc << 8) ^ kCrcTable[index]) & 0xFFFFu);
  }
  return crc;
}

const char* DxlErrorName(std::uint8_t error) noexcept {
  switch (static_cast<DxlErrorNumber>(error & 0x7F)) {
    case DxlErrorNumber::kNone:
      return "no error";
    case DxlErrorNumber::kResultFail:
      return "Result Fail";
    case DxlErrorNumber::kInstructionError:
      return "Instruction Error";
    case DxlErrorNumber::kCrcError:
      return "CRC Error";
    case DxlErrorNumber::kDataRangeError:
      return "Data Range Error";
    case DxlErrorNumber::kDataLengthError:
      return "Data Length Error";
    case DxlErrorNumber::kDataLimitError:
      return "Data Limit Error";
    case DxlErrorNumber::kAccessError:
      return "Access Error";
  }
  return "unknown error number";
}

const char* ToString(DxlDecodeStatus status) noexcept {
  switch (status) {
    case DxlDecodeStatus::kOk:
      return "ok";
    case DxlDecodeStatus::kNoHeader:
      return "no header";
    case DxlDecodeStatus::kTruncated:
      return "truncated";
    case DxlDecodeStatus::kBadId:
      return "bad ID";
    case DxlDecodeStatus::kBadLength:
      return "bad length";
    case DxlDecodeStatus::kBadCrc:
      return "bad CRC";
    case DxlDecodeStatus::kBadStuffing:
      return "bad stuffing";
    case DxlDecodeStatus::kNotStatus:
      return "not a status packet";
    case DxlDecodeStatus::kNotInstruction:
      return "not an instruction packet";
  }
  return "unknown";
}

bool EncodeInstruction(std::uint8_t id, DxlInstruction instruction, const std::uint8_t* params,
                       std::size_t n_params, DxlBytes* out) noexcept {
  out->size = 0;
  if (!AddressableInstructionId(id) || instruction == DxlInstruction::kStatus) return false;
  const std::uint8_t head[1] = {static_cast<std::uint8_t>(instruction)};
  return Encode(id, head, 1, params, n_params, out);
}

bool EncodeStatus(std::uint8_t id, std::uint8_t error, const std::uint8_t* params,
                  std::size_t n_params, DxlBytes* out) noexcept {
  out->size = 0;
  if (id > kDxlMaxId) return false;
  const std::uint8_t head[2] = {static_cast<std::uint8_t>(DxlInstruction::kStatus), error};
  return Encode(id, head, 2, params, n_params, out);
}

bool EncodePing(std::uint8_t id, DxlBytes* out) noexcept {
  return EncodeInstruction(id, DxlInstruction::kPing, nullptr, 0, out);
}

bool EncodeRead(std::uint8_t id, std::uint16_t address, std::uint16_t length,
                DxlBytes* out) noexcept {
  std::uint8_t params[4];
  PutLittleEndian(address, 2, params);
  PutLittleEndian(length, 2, params + 2);
  return EncodeInstruction(id, DxlInstruction::kRead, params, 4, out);
}

bool EncodeWrite(std::uint8_t id, std::uint16_t address, const std::uint8_t* data, std::size_t n,
                 DxlBytes* out) noexcept {
  out->size = 0;
  std::array<std::uint8_t, kDxlMaxPacketBytes> params;
  if (n + 2 > params.size()) return false;
  PutLittleEndian(address, 2, params.data());
  if (n > 0) std::memcpy(params.data() + 2, data, n);
  return EncodeInstruction(id, DxlInstruction::kWrite, params.data(), n + 2, out);
}

bool EncodeReboot(std::uint8_t id, DxlBytes* out) noexcept {
  return EncodeInstruction(id, DxlInstruction::kReboot, nullptr, 0, out);
}

bool EncodeSyncRead(std::uint16_t address, std::uint16_t length, const std::uint8_t* ids,
                    std::size_t n_ids, DxlBytes* out) noexcept {
  out->size = 0;
  std::array<std::uint8_t, kDxlMaxPacketBytes> params;
  if (n_ids + 4 > params.size()) return false;
  PutLittleEndian(address, 2, params.data());
  PutLittleEndian(length, 2, params.data() + 2);
  if (n_ids > 0) std::memcpy(params.data() + 4, ids, n_ids);
  return EncodeInstruction(kDxlBroadcastId, DxlInstruction::kSyncRead, params.data(), n_ids + 4,
                           out);
}

bool EncodeSyncWrite(std::uint16_t address, std::uint16_t length, const std::uint8_t* ids,
                     std::size_t n_ids, const std::uint8_t* data, DxlBytes* out) noexcept {
  out->size = 0;
  std::array<std::uint8_t, kDxlMaxPacketBytes> params;
  if (4 + n_ids * (1 + std::size_t{length}) > params.size()) return false;
  PutLittleEndian(address, 2, params.data());
  PutLittleEndian(length, 2, params.data() + 2);
  std::size_t pos = 4;
  for (std::size_t k = 0; k < n_ids; ++k) {
    params[pos++] = ids[k];
    if (length > 0) std::memcpy(params.data() + pos, data + k * length, length);
    pos += length;
  }
  return EncodeInstruction(kDxlBroadcastId, DxlInstruction::kSyncWrite, params.data(), pos, out);
}

DxlDecodeResult DecodeStatus(const std::uint8_t* bytes, std::size_t n, DxlPacket* packet) noexcept {
  return Decode(bytes, n, true, packet);
}

DxlDecodeResult DecodeInstruction(const std::uint8_t* bytes, std::size_t n,
                                  DxlPacket* packet) noexcept {
  return Decode(bytes, n, false, packet);
}

std::size_t DxlPacketStream::Append(const std::uint8_t* bytes, std::size_t n) noexcept {
  if (begin_ > 0 && end_ + n > buffer_.size()) {
    // make room: move what is left to the front
    std::memmove(buffer_.data(), buffer_.data() + begin_, end_ - begin_);
    end_ -= begin_;
    begin_ = 0;
  }
  const std::size_t k = std::min(n, buffer_.size() - end_);
  if (k > 0) std::memcpy(buffer_.data() + end_, bytes, k);
  end_ += k;
  return k;
}

DxlDecodeStatus DxlPacketStream::Next(DxlPacket* packet) noexcept {
  const std::uint8_t* bytes = buffer_.data() + begin_;
  const std::size_t n = end_ - begin_;
  const DxlDecodeResult r =
      kind_ == Kind::kStatus ? DecodeStatus(bytes, n, packet) : DecodeInstruction(bytes, n, packet);
  discarded_ += r.ok() ? r.start : r.consumed;
  begin_ += r.consumed;
  if (begin_ == end_) begin_ = end_ = 0;
  return r.status;
}

std::uint32_t GetLittleEndian(const std::uint8_t* bytes, int size) noexcept {
  std::uint32_t value = 0;
  for (int k = size - 1; k >= 0; --k) value = (value << 8) | bytes[k];
  return value;
}

void PutLittleEndian(std::uint32_t value, int size, std::uint8_t* bytes) noexcept {
  for (int k = 0; k < size; ++k) bytes[k] = static_cast<std::uint8_t>((value >> (8 * k)) & 0xFFu);
}

// ---- the fuzzer's entry point ----

namespace {

void Require(bool condition) {
  if (!condition) std::abort();
}

struct Event {
  DxlDecodeStatus status;
  std::uint8_t id, instruction, error;
  std::size_t n_params;
  std::uint16_t params_crc;
  bool operator==(const Event& o) const {
    return status == o.status && id == o.id && instruction == o.instruction && error == o.error &&
           n_params == o.n_params && params_crc == o.params_crc;
  }
};

Event MakeEvent(DxlDecodeStatus status, const DxlPacket& p) {
  if (status != DxlDecodeStatus::kOk) return {status, 0, 0, 0, 0, 0};
  return {status, p.id, p.instruction, p.error, p.n_params, Crc16(p.params.data(), p.n_params)};
}

// re-encoding a decoded packet gives back exactly the bytes it was decoded from, and those
// decode to the same packet
void CheckRoundTrip(const std::uint8_t* bytes, std::size_t n, const DxlPacket& packet,
                    bool status) {
  DxlBytes encoded;
  const bool fits =
      status
          ? EncodeStatus(packet.id, packet.error, packet.params.data(), packet.n_params, &encoded)
          : EncodeInstruction(packet.id, static_cast<DxlInstruction>(packet.instruction),
                              packet.params.data(), packet.n_params, &encoded);
  Require(fits);
  Require(encoded.size == n);
  Require(std::memcmp(encoded.data.data(), bytes, n) == 0);
  DxlPacket again;
  const DxlDecodeResult r = status ? DecodeStatus(encoded.data.data(), encoded.size, &again)
                                   : DecodeInstruction(encoded.data.data(), encoded.size, &again);
  Require(r.ok() && r.start == 0 && r.consumed == n);
  Require(MakeEvent(r.status, again) == MakeEvent(DxlDecodeStatus::kOk, packet));
}

// one-shot decoding from the start to the end, every event on the way
std::vector<Event> Walk(const std::uint8_t* data, std::size_t n, bool status) {
  std::vector<Event> events;
  std::size_t offset = 0;
  DxlPacket packet;
  while (true) {
    const std::size_t available = n - offset;
    const DxlDecodeResult r = status ? DecodeStatus(data + offset, available, &packet)
                                     : DecodeInstruction(data + offset, available, &packet);
    Require(r.start <= available && r.consumed <= available);
    if (r.status == DxlDecodeStatus::kNoHeader) {
      Require(r.start == available && r.consumed + 3 >= available);
      break;
    }
    Require(r.start < available);
    if (r.status == DxlDecodeStatus::kTruncated) {
      Require(r.consumed == r.start);
      break;
    }
    Require(r.consumed > r.start);  // progress
    if (r.ok()) CheckRoundTrip(data + offset + r.start, r.consumed - r.start, packet, status);
    events.push_back(MakeEvent(r.status, packet));
    offset += r.consumed;
  }
  return events;
}

// the same bytes through a stream, in pieces whose sizes the data itself chooses
std::vector<Event> Stream(const std::uint8_t* data, std::size_t n, bool status) {
  DxlPacketStream stream(status ? DxlPacketStream::Kind::kStatus
                                : DxlPacketStream::Kind::kInstruction);
  std::vector<Event> events;
  DxlPacket packet;
  std::size_t fed = 0;
  while (fed < n) {
    const std::size_t piece = std::min<std::size_t>(n - fed, 1 + data[fed] % 23);
    std::size_t taken = 0;
    while (taken < piece) {
      const std::size_t k = stream.Append(data + fed + taken, piece - taken);
      taken += k;
      while (true) {
        const DxlDecodeStatus s = stream.Next(&packet);
        if (s == DxlDecodeStatus::kNoHeader || s == DxlDecodeStatus::kTruncated) break;
        events.push_back(MakeEvent(s, packet));
      }
      Require(k > 0 || taken == piece);
    }
    fed += piece;
  }
  return events;
}

}  // namespace

void FuzzDecodeStatus(const std::uint8_t* data, std::size_t n) {
  for (const bool status : {true, false}) {
    const std::vector<Event> walked = Walk(data, n, status);
    Require(Stream(data, n, status) == walked);
  }
}

}  // namespace teleop::app
