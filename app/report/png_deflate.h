#pragma once
/// The image data of a PNG, compressed for speed: a zlib stream (RFC 1950) of deflate blocks with
/// codes of their own (RFC 1951, 3.2.7) over the image's scanlines, each with filter type None
/// (ISO/IEC 15948, 9.2). What a PNG decoder inflates is the scanlines byte for byte.
///
/// Made for plots, which are flat areas, grid lines and thin lines: every match is either the
/// pixel just before (runs of one colour) or the same bytes one scanline up (what the row above
/// holds), found greedily, the longer of the two. So there is no hash table and no search, and
/// the Huffman codes of each block of 65,536 symbols are built from what it holds. A run's four
/// 1200x800 plots are compressed in about 40 % of the time of zlib's fastest level, to 1.1-1.35
/// times its size (tests/bench/png_deflate_bench.cc).
///
/// Pure: no file, no library but zlib's adler32 (RFC 1950, 8.2).

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace teleop::app {

class PngDeflate {
 public:
  /// The largest distance back a deflate match can reach (RFC 1951, 3.2.5); a scanline longer
  /// than this has no match one scanline up.
  static constexpr std::size_t kWindowBytes = 32768;

  /// For scanlines of `width_px` pixels of `bytes_per_pixel` bytes each (3 for 8-bit RGB, 4 for
  /// 8-bit RGBA; 1 to 8), each written as its filter type byte (0, None) and its pixels. Throws
  /// std::invalid_argument for a width of 0 or bytes_per_pixel outside 1 to 8.
  PngDeflate(std::size_t width_px, std::size_t bytes_per_pixel);

  /// Adds the next scanline: width_px · bytes_per_pixel bytes of pixels, in PNG byte order.
  void AddRow(const std::uint8_t* pixels);

  /// Ends the stream (its last block, the Adler-32 of every scanline byte) and returns it; no
  /// row may be added after.
  const std::vector<std::uint8_t>& Finish();

 private:
  void WriteBlock(bool final);                     // the symbols gathered, with their own codes
  void Reserve(std::size_t puts);                  // room in out_ for `puts` more calls of Put
  inline void Put(std::uint32_t bits, int count);  // LSB first (RFC 1951, 3.1.1)

  std::size_t bytes_per_pixel_;
  std::size_t scanline_bytes_;  // the filter type byte and the pixels
  std::vector<std::uint8_t> row_;
  std::vector<std::uint8_t> previous_row_;
  bool has_previous_{false};
  std::uint32_t adler_;
  // the distances every match is at (the pixel before; the pixel above, when a scanline is
  // within the window), their codes and their extra bits' values
  static constexpr std::size_t kDistances = 2;
  bool rows_in_window_;
  std::array<std::size_t, kDistances> distance_code_{};
  std::array<std::uint32_t, kDistances> distance_extra_{};
  // the block so far: its literals and matches, and how often each code is used
  std::vector<std::uint32_t> symbols_;
  std::array<std::uint32_t, 286> literal_length_frequency_{};
  std::array<std::uint32_t, 30> distance_frequency_{};
  std::uint64_t bit_buffer_{0};
  int bit_count_{0};
  std::vector<std::uint8_t> out_;  // the stream in its first size_ bytes
  std::size_t size_{0};
};

}  // namespace teleop::app
