#pragma once
/// CdrWriter: OMG CDR (Common Data Representation, DDS-XTypes 1.3 §7.4 "XCDR1"), little-endian,
/// as ROS 2's rmw implementations serialise messages (Fast DDS's fastcdr, Cyclone DDS) and as
/// Foxglove's @foxglove/cdr reads them:
/// - a 4-byte encapsulation header 00 01 00 00 (CDR_LE, no options);
/// - every primitive aligned to its own size (8 for 64-bit), the offset counted from the end of
///   the encapsulation header;
/// - a string: u32 length counting the terminating NUL, the bytes, the NUL;
/// - a sequence: u32 element count, then the elements (each aligned as above).
/// It appends to a caller's byte vector, so a message is serialised straight into an MCAP chunk
/// (app/report/mcap_writer.h); no allocation once the vector has grown.

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace teleop::app {

class CdrWriter {
 public:
  /// Appends the encapsulation header to `out`; alignment counts from after it.
  explicit CdrWriter(std::vector<std::uint8_t>* out) : out_(out) {
    static constexpr std::uint8_t kHeader[4] = {0x00, 0x01, 0x00, 0x00};
    Raw(kHeader, 4);
    origin_ = out_->size();
  }

  void Int32(std::int32_t v) { Aligned(&v, 4); }
  void Uint32(std::uint32_t v) { Aligned(&v, 4); }
  void Float64(double v) { Aligned(&v, 8); }
  void String(const char* text, std::size_t size) {
    Uint32(static_cast<std::uint32_t>(size + 1));
    Raw(text, size);
    out_->push_back(0);
  }
  void String(const std::string& s) { String(s.data(), s.size()); }
  /// A sequence's element count (the elements follow).
  void SequenceLength(std::size_t n) { Uint32(static_cast<std::uint32_t>(n)); }

  /// Bytes written after the encapsulation header.
  std::size_t size() const { return out_->size() - origin_; }

 private:
  void Aligned(const void* v, std::size_t n) {
    const std::size_t pad = (n - size() % n) % n;
    out_->resize(out_->size() + pad, 0);
    Raw(v, n);
  }
  void Raw(const void* data, std::size_t n) {
    const std::size_t at = out_->size();
    out_->resize(at + n);
    if (n > 0) std::memcpy(out_->data() + at, data, n);
  }

  std::vector<std::uint8_t>* out_;
  std::size_t origin_{0};
};

}  // namespace teleop::app
