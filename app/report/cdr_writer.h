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
  /// Appends the encapsulation header to `out`; alignment counts from after it. `out` grows in
  /// steps of kSlackBytes while the message is written (one zero-filling resize per step, not
  /// per field) and is cut back to the message's end when the writer goes.
  explicit CdrWriter(std::vector<std::uint8_t>* out) : out_(out), at_(out->size()) {
    static constexpr std::uint8_t kHeader[4] = {0x00, 0x01, 0x00, 0x00};
    Raw(kHeader, 4);
    origin_ = at_;
  }
  ~CdrWriter() { out_->resize(at_); }
  CdrWriter(const CdrWriter&) = delete;
  CdrWriter& operator=(const CdrWriter&) = delete;

  void Int32(std::int32_t v) { Aligned(&v, 4); }
  void Uint32(std::uint32_t v) { Aligned(&v, 4); }
  void Float64(double v) { Aligned(&v, 8); }
  void String(const char* text, std::size_t size) {
    Uint32(static_cast<std::uint32_t>(size + 1));
    Grow(size + 1);
    if (size > 0) std::memcpy(out_->data() + at_, text, size);
    out_->data()[at_ + size] = 0;
    at_ += size + 1;
  }
  void String(const std::string& s) { String(s.data(), s.size()); }
  /// A sequence's element count (the elements follow).
  void SequenceLength(std::size_t n) { Uint32(static_cast<std::uint32_t>(n)); }

  /// Bytes written after the encapsulation header.
  std::size_t size() const { return at_ - origin_; }

 private:
  static constexpr std::size_t kSlackBytes = 512;
  void Grow(std::size_t n) {
    if (at_ + n > out_->size()) out_->resize(at_ + n + kSlackBytes);
  }
  void Aligned(const void* v, std::size_t n) {
    const std::size_t pad = (n - size() % n) % n;
    Grow(pad + n);
    std::uint8_t* p = out_->data() + at_;
    std::memset(p, 0, pad);
    std::memcpy(p + pad, v, n);
    at_ += pad + n;
  }
  void Raw(const void* data, std::size_t n) {
    Grow(n);
    std::memcpy(out_->data() + at_, data, n);
    at_ += n;
  }

  std::vector<std::uint8_t>* out_;
  std::size_t at_;  // the end of what is written; out_ may hold slack beyond it
  std::size_t origin_{0};
};

}  // namespace teleop::app
