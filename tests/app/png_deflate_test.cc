// PngDeflate: zlib's own inflate (an independent decoder) gives back every scanline, filter byte
// None and pixels, byte for byte: for noise (all literals), flat and striped images (runs and
// rows repeated), a plot-like image, one-pixel and very wide images (a scanline beyond the
// deflate window gets no match one row up), for 1 to 8 bytes a pixel, across blocks and with an
// empty last block. The header is zlib's, a flat image compresses to almost nothing, and bad
// dimensions are refused.
#include "app/report/png_deflate.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <stdexcept>
#include <vector>

namespace teleop::app {
namespace {

using Pixel = std::function<std::uint8_t(std::size_t x_byte, std::size_t y)>;

struct Image {
  std::size_t width_px;
  std::size_t bytes_per_pixel;
  std::size_t height;
  std::vector<std::uint8_t> pixels;  // rows of width_px · bytes_per_pixel bytes
};

Image MakeImage(std::size_t width_px, std::size_t bytes_per_pixel, std::size_t height,
                const Pixel& pixel) {
  Image image{width_px, bytes_per_pixel, height, {}};
  const std::size_t row_bytes = width_px * bytes_per_pixel;
  image.pixels.resize(row_bytes * height);
  for (std::size_t y = 0; y < height; ++y) {
    for (std::size_t x = 0; x < row_bytes; ++x) image.pixels[y * row_bytes + x] = pixel(x, y);
  }
  return image;
}

std::vector<std::uint8_t> Deflate(const Image& image) {
  PngDeflate deflate(image.width_px, image.bytes_per_pixel);
  const std::size_t row_bytes = image.width_px * image.bytes_per_pixel;
  for (std::size_t y = 0; y < image.height; ++y) deflate.AddRow(&image.pixels[y * row_bytes]);
  return deflate.Finish();
}

// what zlib inflates the stream to, against the scanlines it must hold
void ExpectInflatesToTheScanlines(const Image& image, const std::vector<std::uint8_t>& stream) {
  const std::size_t row_bytes = image.width_px * image.bytes_per_pixel;
  std::vector<std::uint8_t> expected;
  for (std::size_t y = 0; y < image.height; ++y) {
    expected.push_back(0);
    expected.insert(expected.end(), image.pixels.begin() + static_cast<long>(y * row_bytes),
                    image.pixels.begin() + static_cast<long>((y + 1) * row_bytes));
  }
  // one byte more than expected: a stream holding more than the scanlines fails too
  std::vector<std::uint8_t> inflated(expected.size() + 1);
  uLongf size = static_cast<uLongf>(inflated.size());
  ASSERT_EQ(uncompress(inflated.data(), &size, stream.data(), static_cast<uLong>(stream.size())),
            Z_OK);
  inflated.resize(size);
  EXPECT_TRUE(inflated == expected);
}

TEST(PngDeflateTest, InflatesToEveryScanlineOfNoiseFlatAndStripedImages) {
  std::mt19937 random(7);
  std::uniform_int_distribution<int> byte(0, 255);
  const std::vector<std::pair<const char*, Pixel>> kinds{
      {"noise", [&](std::size_t, std::size_t) { return static_cast<std::uint8_t>(byte(random)); }},
      {"flat", [](std::size_t, std::size_t) { return std::uint8_t{255}; }},
      {"vertical stripes",
       [](std::size_t x, std::size_t) { return std::uint8_t(x / 7 % 2 * 200); }},
      {"horizontal stripes",
       [](std::size_t, std::size_t y) { return static_cast<std::uint8_t>(y / 3 % 2 * 90); }},
      {"few values", [&](std::size_t, std::size_t) { return std::uint8_t(byte(random) % 3); }},
  };
  for (const auto& [name, pixel] : kinds) {
    for (const std::size_t bytes_per_pixel : {1u, 3u, 4u, 8u}) {
      for (const std::size_t width : {1u, 2u, 5u, 333u}) {
        SCOPED_TRACE(std::string(name) + ", " + std::to_string(width) + " px of " +
                     std::to_string(bytes_per_pixel) + " bytes");
        const Image image = MakeImage(width, bytes_per_pixel, 17, pixel);
        ExpectInflatesToTheScanlines(image, Deflate(image));
      }
    }
  }
}

// white with grid lines and an anti-aliased sine: long runs, rows repeated and short literals
TEST(PngDeflateTest, InflatesToEveryScanlineOfAPlotLikeImage) {
  const std::size_t width = 1200, height = 200;
  const Image image = MakeImage(width, 3, height, [](std::size_t x_byte, std::size_t y) {
    const std::size_t x = x_byte / 3;
    if (x % 100 == 0 || y % 50 == 0) return std::uint8_t{160};
    const double curve = 100.0 + 80.0 * std::sin(0.01 * static_cast<double>(x));
    const double distance = std::abs(static_cast<double>(y) - curve);
    if (distance > 2.0) return std::uint8_t{255};
    return static_cast<std::uint8_t>(255.0 * distance / 2.0 * (x_byte % 3 == 2 ? 0.7 : 1.0));
  });
  const std::vector<std::uint8_t> stream = Deflate(image);
  ExpectInflatesToTheScanlines(image, stream);
  EXPECT_LT(stream.size(), image.pixels.size() / 10);
}

// a block is written every 65,536 symbols: noise is one literal a byte, so several blocks; a black
// image of 257 one-byte pixels is two symbols in its first row and one in each after (a match of
// the 258 bytes above), so 65,535 rows end a block with the last row, and the stream with an
// empty block
TEST(PngDeflateTest, InflatesAcrossBlocksAndAfterABlockEndedWithTheLastRow) {
  std::mt19937 random(11);
  std::uniform_int_distribution<int> byte(0, 255);
  const Image noise = MakeImage(1200, 3, 80, [&](std::size_t, std::size_t) {
    return static_cast<std::uint8_t>(byte(random));
  });
  ExpectInflatesToTheScanlines(noise, Deflate(noise));
  for (const std::size_t height : {65535u, 65536u + 1000u}) {
    SCOPED_TRACE(std::to_string(height) + " rows");
    const Image black =
        MakeImage(257, 1, height, [](std::size_t, std::size_t) { return std::uint8_t{0}; });
    ExpectInflatesToTheScanlines(black, Deflate(black));
  }
}

// 11,000 RGB pixels a row: 33,001 bytes a scanline, beyond the 32 KiB a match can reach back
TEST(PngDeflateTest, AScanlineWiderThanTheWindowStillInflates) {
  const Image image = MakeImage(11000, 3, 4, [](std::size_t x, std::size_t y) {
    return static_cast<std::uint8_t>(x % 251 == 0 ? y : 255);
  });
  ASSERT_GT(1 + image.width_px * 3, PngDeflate::kWindowBytes);
  ExpectInflatesToTheScanlines(image, Deflate(image));
}

TEST(PngDeflateTest, TheStreamHasZlibsHeaderAndAFlatImageCostsAlmostNothing) {
  const Image image =
      MakeImage(1200, 3, 800, [](std::size_t, std::size_t) { return std::uint8_t{255}; });
  const std::vector<std::uint8_t> stream = Deflate(image);
  ASSERT_GE(stream.size(), 6u);
  // RFC 1950, 2.2: deflate with a 32 KiB window, a header that is a multiple of 31, no dictionary
  EXPECT_EQ(stream[0], 0x78);
  EXPECT_EQ((stream[0] * 256 + stream[1]) % 31, 0);
  EXPECT_EQ(stream[1] & 0x20, 0);
  ExpectInflatesToTheScanlines(image, stream);
  EXPECT_LT(stream.size(), image.pixels.size() / 100);
}

TEST(PngDeflateTest, RefusesAnEmptyRowOrMoreThanEightBytesAPixel) {
  EXPECT_THROW(PngDeflate(0, 3), std::invalid_argument);
  EXPECT_THROW(PngDeflate(10, 0), std::invalid_argument);
  EXPECT_THROW(PngDeflate(10, 9), std::invalid_argument);
}

}  // namespace
}  // namespace teleop::app
