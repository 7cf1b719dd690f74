#include "app/report/png_deflate.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <numeric>
#include <stdexcept>

namespace teleop::app {
namespace {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "CommonLength finds the first differing byte from the low end of a word");

constexpr std::size_t kMinMatch = 3;  // RFC 1951, 3.2.5: lengths 3 to 258
constexpr std::size_t kMaxMatch = 258;
constexpr std::uint32_t kEndOfBlock = 256;
constexpr int kMaxCodeBits = 15;       // RFC 1951, 3.2.7: literal/length and distance codes
constexpr int kMaxCodeLengthBits = 7;  // the code lengths' own code
// symbols gathered before a block is written: its codes fit what it holds (zlib's default
// buffer holds 16384; more, as a plot's statistics change little from row to row)
constexpr std::size_t kBlockSymbols = 1 << 16;

// the length codes 257 to 285: the first length each stands for, and its extra bits
// (RFC 1951, 3.2.5)
constexpr std::array<std::uint16_t, 29> kLengthBase{3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                                    15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                                    67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<std::uint8_t, 29> kLengthExtra{0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                    2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
// the distance codes 0 to 29, likewise
constexpr std::array<std::uint16_t, 30> kDistanceBase{
    1,   2,   3,   4,   5,   7,    9,    13,   17,   25,   33,   49,   65,    97,    129,
    193, 257, 385, 513, 769, 1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
constexpr std::array<std::uint8_t, 30> kDistanceExtra{0, 0, 0,  0,  1,  1,  2,  2,  3,  3,
                                                      4, 4, 5,  5,  6,  6,  7,  7,  8,  8,
                                                      9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
// the order the code lengths' code lengths are sent in (RFC 1951, 3.2.7)
constexpr std::array<std::uint8_t, 19> kCodeLengthOrder{16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                                        11, 4,  12, 3, 13, 2, 14, 1, 15};

// a match length's code (an index into kLengthBase) and its extra bits' value
struct LengthCode {
  std::uint8_t code;
  std::uint8_t extra;
};

constexpr std::array<LengthCode, kMaxMatch + 1> LengthCodes() {
  std::array<LengthCode, kMaxMatch + 1> table{};
  std::size_t code = 0;
  for (std::size_t length = kMinMatch; length <= kMaxMatch; ++length) {
    while (code + 1 < kLengthBase.size() && kLengthBase[code + 1] <= length) ++code;
    table[length] = {static_cast<std::uint8_t>(code),
                     static_cast<std::uint8_t>(length - kLengthBase[code])};
  }
  return table;
}
constexpr std::array<LengthCode, kMaxMatch + 1> kLengthCodes = LengthCodes();

std::size_t DistanceCode(std::size_t distance) {
  std::size_t code = 0;
  while (code + 1 < kDistanceBase.size() && kDistanceBase[code + 1] <= distance) ++code;
  return code;
}

// a Huffman code is sent most significant bit first, into a stream filled from the least
// significant bit of each byte (RFC 1951, 3.1.1): its bits reversed
std::uint32_t Reversed(std::uint32_t code, int count) {
  std::uint32_t reversed = 0;
  for (int i = 0; i < count; ++i) reversed |= ((code >> i) & 1u) << (count - 1 - i);
  return reversed;
}

// Huffman code lengths for `frequencies` of at most `max_bits` (0 for a symbol never used):
// Huffman's construction, and while its deepest leaf is too deep, again with every frequency
// halved (at least 1), which flattens the tree; at least two symbols must be used
void CodeLengths(const std::uint32_t* frequencies, std::size_t count, int max_bits,
                 std::uint8_t* lengths) {
  std::vector<std::size_t> used;
  for (std::size_t s = 0; s < count; ++s) {
    lengths[s] = 0;
    if (frequencies[s] > 0) used.push_back(s);
  }
  if (used.size() < 2) {
    for (const std::size_t s : used) lengths[s] = 1;
    return;
  }
  std::vector<std::uint64_t> weight(2 * used.size());
  std::vector<std::size_t> parent(2 * used.size());
  for (int shift = 0;; ++shift) {
    for (std::size_t i = 0; i < used.size(); ++i) {
      weight[i] = std::max<std::uint64_t>(frequencies[used[i]] >> shift, 1);
    }
    // leaves in order of weight, then the two lightest of the leaves and the nodes made so far
    // (made in order of weight too) merged, until one is left
    std::vector<std::size_t> leaves(used.size());
    std::iota(leaves.begin(), leaves.end(), 0);
    std::stable_sort(leaves.begin(), leaves.end(),
                     [&](std::size_t a, std::size_t b) { return weight[a] < weight[b]; });
    std::size_t next_leaf = 0, next_node = used.size(), made = used.size();
    const auto lightest = [&]() {
      if (next_leaf < leaves.size() &&
          (next_node == made || weight[leaves[next_leaf]] <= weight[next_node])) {
        return leaves[next_leaf++];
      }
      return next_node++;
    };
    while (made < 2 * used.size() - 1) {
      const std::size_t a = lightest(), b = lightest();
      weight[made] = weight[a] + weight[b];
      parent[a] = parent[b] = made;
      ++made;
    }
    // depths from the root (the last node made) down: every parent is made after its children
    std::vector<int> depth(made, 0);
    for (std::size_t n = made - 1; n-- > 0;) depth[n] = depth[parent[n]] + 1;
    const int deepest = *std::max_element(depth.begin(), depth.begin() + used.size());
    if (deepest <= max_bits) {
      for (std::size_t i = 0; i < used.size(); ++i) {
        lengths[used[i]] = static_cast<std::uint8_t>(depth[i]);
      }
      return;
    }
  }
}

// the canonical codes of `lengths` (RFC 1951, 3.2.2), reversed for the stream
void CanonicalCodes(const std::uint8_t* lengths, std::size_t count, std::uint32_t* codes) {
  std::array<std::uint32_t, kMaxCodeBits + 2> length_count{};
  for (std::size_t s = 0; s < count; ++s) ++length_count[lengths[s]];
  length_count[0] = 0;
  std::array<std::uint32_t, kMaxCodeBits + 2> next{};
  std::uint32_t code = 0;
  for (int bits = 1; bits <= kMaxCodeBits; ++bits) {
    code = (code + length_count[bits - 1]) << 1;
    next[bits] = code;
  }
  for (std::size_t s = 0; s < count; ++s) {
    codes[s] = lengths[s] > 0 ? Reversed(next[lengths[s]]++, lengths[s]) : 0;
  }
}

// how many of the first `limit` bytes at `a` and `b` are equal, eight at a time
inline std::size_t CommonLength(const std::uint8_t* a, const std::uint8_t* b, std::size_t limit) {
  std::size_t n = 0;
  for (; n + 8 <= limit; n += 8) {
    std::uint64_t x, y;
    std::memcpy(&x, a + n, 8);
    std::memcpy(&y, b + n, 8);
    if (x != y) return n + static_cast<std::size_t>(__builtin_ctzll(x ^ y)) / 8;
  }
  while (n < limit && a[n] == b[n]) ++n;
  return n;
}

std::size_t ScanlineBytes(std::size_t width_px, std::size_t bytes_per_pixel) {
  if (width_px == 0 || bytes_per_pixel == 0 || bytes_per_pixel > 8) {
    throw std::invalid_argument("PngDeflate: width_px must be positive, bytes_per_pixel 1 to 8");
  }
  return 1 + width_px * bytes_per_pixel;
}

}  // namespace

PngDeflate::PngDeflate(std::size_t width_px, std::size_t bytes_per_pixel)
    : bytes_per_pixel_(bytes_per_pixel),
      scanline_bytes_(ScanlineBytes(width_px, bytes_per_pixel)),
      row_(scanline_bytes_),
      previous_row_(scanline_bytes_),
      adler_(static_cast<std::uint32_t>(adler32(0, nullptr, 0))),
      rows_in_window_(scanline_bytes_ <= kWindowBytes) {
  // the pixel before, the pixel above (a distance of 1 in its place beyond the window: unused)
  const std::size_t distances[kDistances] = {bytes_per_pixel,
                                             rows_in_window_ ? scanline_bytes_ : 1};
  for (std::size_t k = 0; k < kDistances; ++k) {
    const std::size_t distance = distances[k];
    distance_code_[k] = DistanceCode(distance);
    distance_extra_[k] = static_cast<std::uint32_t>(distance - kDistanceBase[distance_code_[k]]);
  }
  symbols_.reserve(kBlockSymbols + scanline_bytes_);
  // the zlib header: deflate with a 32 KiB window, "fastest" (RFC 1950, 2.2: CMF 0x78, FLG 0x01,
  // a multiple of 31 together)
  out_ = {0x78, 0x01};
  size_ = out_.size();
}

inline void PngDeflate::Put(std::uint32_t bits, int count) {
  // at most 31 bits wait in the buffer and `count` is at most 32: they fit in 64, and whole
  // 32-bit words go out at once into room Reserve made
  bit_buffer_ |= static_cast<std::uint64_t>(bits) << bit_count_;
  bit_count_ += count;
  if (bit_count_ >= 32) {
    const std::uint32_t word = static_cast<std::uint32_t>(bit_buffer_);
    std::memcpy(out_.data() + size_, &word, 4);  // little-endian: the first bits first
    size_ += 4;
    bit_buffer_ >>= 32;
    bit_count_ -= 32;
  }
}

void PngDeflate::Reserve(std::size_t puts) {
  const std::size_t needed = size_ + 4 * puts + 8;
  if (out_.size() < needed) out_.resize(std::max(needed, 2 * out_.size()));
}

// a symbol: a literal byte, or a match: kMatch, which of the distances (from bit 9) and its
// length (3 to 258, bits 0 to 8)
constexpr std::uint32_t kMatch = 1u << 16;
constexpr int kDistanceShift = 9;
constexpr std::uint32_t kLengthMask = (1u << kDistanceShift) - 1;

void PngDeflate::AddRow(const std::uint8_t* pixels) {
  row_[0] = 0;  // filter type None
  std::memcpy(row_.data() + 1, pixels, scanline_bytes_ - 1);
  adler_ = static_cast<std::uint32_t>(adler32(adler_, row_.data(), static_cast<uInt>(row_.size())));
  const bool up = has_previous_ && rows_in_window_;
  const std::uint8_t* row = row_.data();
  const std::uint8_t* above = previous_row_.data();
  const std::size_t bpp = bytes_per_pixel_;
  // each position: the longer match of the pixel before and the pixel above, the pixel
  // before's when as long (its code is shorter), else a literal
  for (std::size_t i = 0; i < scanline_bytes_;) {
    const std::size_t limit = std::min(kMaxMatch, scanline_bytes_ - i);
    std::size_t best = 0, length = i >= bpp ? CommonLength(row + i, row + i - bpp, limit) : 0;
    if (up && length < limit) {
      const std::size_t length_above = CommonLength(row + i, above + i, limit);
      if (length_above > length) {
        best = 1;
        length = length_above;
      }
    }
    if (length >= kMinMatch) {
      symbols_.push_back(kMatch | static_cast<std::uint32_t>(best) << kDistanceShift |
                         static_cast<std::uint32_t>(length));
      ++literal_length_frequency_[257 + kLengthCodes[length].code];
      ++distance_frequency_[distance_code_[best]];
      i += length;
    } else {
      symbols_.push_back(row[i]);
      ++literal_length_frequency_[row[i]];
      ++i;
    }
  }
  row_.swap(previous_row_);
  has_previous_ = true;
  if (symbols_.size() >= kBlockSymbols) WriteBlock(false);
}

void PngDeflate::WriteBlock(bool final) {
  // the block's codes (RFC 1951, 3.2.7): its symbols' and the end of block's; two distance codes
  // at least (an inflater may refuse a code of one)
  literal_length_frequency_[kEndOfBlock] = 1;
  if (symbols_.empty()) literal_length_frequency_[0] = 1;  // a code of two, as below
  for (const std::size_t code : {std::size_t{0}, std::size_t{1}}) {
    distance_frequency_[code] = std::max<std::uint32_t>(distance_frequency_[code], 1);
  }
  std::array<std::uint8_t, 286> literal_length_bits{};
  std::array<std::uint8_t, 30> distance_bits{};
  CodeLengths(literal_length_frequency_.data(), literal_length_bits.size(), kMaxCodeBits,
              literal_length_bits.data());
  CodeLengths(distance_frequency_.data(), distance_bits.size(), kMaxCodeBits, distance_bits.data());
  std::array<std::uint32_t, 286> literal_length_codes{};
  std::array<std::uint32_t, 30> distance_codes{};
  CanonicalCodes(literal_length_bits.data(), literal_length_bits.size(),
                 literal_length_codes.data());
  CanonicalCodes(distance_bits.data(), distance_bits.size(), distance_codes.data());

  // the two tables' lengths, in one sequence, with runs written as repeats: 16 the previous
  // length 3 to 6 times, 17 a zero 3 to 10 times, 18 a zero 11 to 138 times
  std::size_t literal_lengths = 286, distances = 30;
  while (literal_lengths > 257 && literal_length_bits[literal_lengths - 1] == 0) --literal_lengths;
  while (distances > 1 && distance_bits[distances - 1] == 0) --distances;
  std::vector<std::uint8_t> lengths(literal_length_bits.begin(),
                                    literal_length_bits.begin() + literal_lengths);
  lengths.insert(lengths.end(), distance_bits.begin(), distance_bits.begin() + distances);
  struct Repeat {
    std::uint8_t symbol;
    std::uint8_t extra;
  };
  std::vector<Repeat> sequence;
  for (std::size_t i = 0; i < lengths.size();) {
    const std::uint8_t length = lengths[i];
    std::size_t run = 1;
    while (i + run < lengths.size() && lengths[i + run] == length) ++run;
    i += run;
    if (length == 0) {
      for (; run >= 11; run -= std::min<std::size_t>(run, 138)) {
        sequence.push_back({18, static_cast<std::uint8_t>(std::min<std::size_t>(run, 138) - 11)});
      }
      if (run >= 3) {
        sequence.push_back({17, static_cast<std::uint8_t>(run - 3)});
        run = 0;
      }
    } else {
      sequence.push_back({length, 0});
      --run;
      for (; run >= 3; run -= std::min<std::size_t>(run, 6)) {
        sequence.push_back({16, static_cast<std::uint8_t>(std::min<std::size_t>(run, 6) - 3)});
      }
    }
    for (; run > 0; --run) sequence.push_back({length, 0});
  }
  std::array<std::uint32_t, 19> length_frequency{};
  for (const Repeat& r : sequence) ++length_frequency[r.symbol];
  std::array<std::uint8_t, 19> length_bits{};
  std::array<std::uint32_t, 19> length_codes{};
  if (std::count_if(length_frequency.begin(), length_frequency.end(),
                    [](std::uint32_t f) { return f > 0; }) < 2) {
    ++length_frequency[length_frequency[0] > 0 ? 1 : 0];  // a code of two, as above
  }
  CodeLengths(length_frequency.data(), length_frequency.size(), kMaxCodeLengthBits,
              length_bits.data());
  CanonicalCodes(length_bits.data(), length_bits.size(), length_codes.data());
  std::size_t length_lengths = kCodeLengthOrder.size();
  while (length_lengths > 4 && length_bits[kCodeLengthOrder[length_lengths - 1]] == 0) {
    --length_lengths;
  }

  // the header: final or not, dynamic codes (2), the three counts, the tables
  Reserve(2 * symbols_.size() + 2 * sequence.size() + length_lengths + 8);
  Put((final ? 1u : 0u) | 2u << 1, 3);
  Put(static_cast<std::uint32_t>(literal_lengths - 257), 5);
  Put(static_cast<std::uint32_t>(distances - 1), 5);
  Put(static_cast<std::uint32_t>(length_lengths - 4), 4);
  for (std::size_t k = 0; k < length_lengths; ++k) Put(length_bits[kCodeLengthOrder[k]], 3);
  static constexpr std::array<int, 3> kRepeatExtraBits{2, 3, 7};  // of 16, 17, 18
  for (const Repeat& r : sequence) {
    Put(length_codes[r.symbol], length_bits[r.symbol]);
    if (r.symbol >= 16) Put(r.extra, kRepeatExtraBits[r.symbol - 16]);
  }

  // the symbols: a literal's code; a length's code and extra bits, then its distance's
  std::array<std::uint32_t, kDistances> distance{};
  std::array<int, kDistances> distance_count{};
  for (std::size_t k = 0; k < kDistances; ++k) {
    const std::size_t code = distance_code_[k];
    distance[k] = distance_codes[code] | distance_extra_[k] << distance_bits[code];
    distance_count[k] = distance_bits[code] + kDistanceExtra[code];
  }
  for (const std::uint32_t symbol : symbols_) {
    if ((symbol & kMatch) == 0) {
      Put(literal_length_codes[symbol], literal_length_bits[symbol]);
      continue;
    }
    const LengthCode length = kLengthCodes[symbol & kLengthMask];
    const std::size_t code = 257 + length.code;
    Put(literal_length_codes[code] | std::uint32_t{length.extra} << literal_length_bits[code],
        literal_length_bits[code] + kLengthExtra[length.code]);
    const std::size_t k = (symbol & ~kMatch) >> kDistanceShift;
    Put(distance[k], distance_count[k]);
  }
  Put(literal_length_codes[kEndOfBlock], literal_length_bits[kEndOfBlock]);
  symbols_.clear();
  literal_length_frequency_.fill(0);
  distance_frequency_.fill(0);
}

const std::vector<std::uint8_t>& PngDeflate::Finish() {
  WriteBlock(true);
  Reserve(2);
  // the bits still waiting, to the byte boundary
  for (; bit_count_ > 0; bit_count_ -= 8, bit_buffer_ >>= 8) {
    out_[size_++] = static_cast<std::uint8_t>(bit_buffer_);
  }
  bit_count_ = 0;
  for (int shift = 24; shift >= 0; shift -= 8) {
    out_[size_++] = static_cast<std::uint8_t>(adler_ >> shift);
  }
  out_.resize(size_);
  return out_;
}

}  // namespace teleop::app
