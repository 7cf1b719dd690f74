// libteleop_gnuplot_png.so: preloaded into gnuplot (LD_PRELOAD, by GnuplotProcess in
// app/report/gnuplot.h), it makes the PNGs of gnuplot's pngcairo terminal cheaper to write
// without changing a pixel of them.
//
// cairo writes a PNG (cairo_surface_write_to_png_stream) with libpng: png_write_info for the
// header chunks, png_write_image for every row, png_write_end for the last chunk. libpng
// compresses with zlib at level 6 and, for 8-bit RGB, a filter chosen row by row among all five
// (the PNG specification, ISO/IEC 15948, 12.8 "Filter selection"; libpng's png_set_filter): about
// 21-23 ms for one of box_press's 1200x800 run plots, and gnuplot has no setting for either.
//
// A plot is flat areas, grid lines and thin anti-aliased lines. This library interposes the three
// calls:
//  - png_write_info sets zlib level 3 and the None filter on every row (about 5 ms a plot), then
//    calls libpng's own; that is how every image this library does not write itself is written;
//  - png_write_image writes the image data of an 8-bit RGB image itself, as one IDAT chunk of
//    PngDeflate (app/report/png_deflate.h: matches of the pixel before and the row above only,
//    Huffman codes of its own; 1.5-4 ms a plot), through libpng's png_write_chunk, so into cairo's
//    stream with libpng's chunk CRC;
//  - png_write_end writes the IEND chunk after such an image (libpng's own would stop at an IDAT
//    it did not write; after the image cairo writes nothing but IEND).
// Compression only: what the PNG decodes to is the same.
//
// The rows cairo hands png_write_image for an 8-bit RGB PNG are its CAIRO_FORMAT_RGB24 pixels,
// 32 bits in native byte order, 0x00RRGGBB (cairo's image formats, cairo_format_t), which its
// user transform turns into R, G, B bytes; PlotsTest.ThePngLibrary... decodes plots written with
// and without this library and compares every pixel. RGBA (ARGB32, premultiplied), other depths
// and interlaced images go to libpng.
//
// Built without sanitizers (it runs inside gnuplot, which is not instrumented) and needing no
// libpng headers: the functions are looked up by name, declared here as libpng 1.6's png.h
// declares them. A process that never calls them (no libpng) is not touched.
#include <dlfcn.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "app/report/png_deflate.h"

namespace {

struct PngStruct;  // png_struct, opaque
struct PngInfo;    // png_info, opaque

using WriteInfo = void (*)(PngStruct*, const PngInfo*);
using WriteImage = void (*)(PngStruct*, std::uint8_t**);
using WriteEnd = void (*)(PngStruct*, PngInfo*);
using WriteChunk = void (*)(PngStruct*, const std::uint8_t*, const std::uint8_t*, std::size_t);
using GetIhdr = std::uint32_t (*)(const PngStruct*, const PngInfo*, std::uint32_t*, std::uint32_t*,
                                  int*, int*, int*, int*, int*);
using SetCompressionLevel = void (*)(PngStruct*, int);
using SetFilter = void (*)(PngStruct*, int, int);

constexpr int kZlibLevel = 3;          // zlib.h: 1 (Z_BEST_SPEED) to 9; libpng's default is 6
constexpr int kPngFilterTypeBase = 0;  // png.h PNG_FILTER_TYPE_BASE, the only filter method
constexpr int kPngFilterNone = 0x08;   // png.h PNG_FILTER_NONE: the None filter on every row
constexpr int kPngColorTypeRgb = 2;    // png.h PNG_COLOR_TYPE_RGB
constexpr int kPngInterlaceNone = 0;   // png.h PNG_INTERLACE_NONE

// libpng's functions, looked up at the first PNG (gnuplot is single-threaded)
struct Libpng {
  WriteInfo write_info;
  WriteImage write_image;
  WriteEnd write_end;
  WriteChunk write_chunk;
  GetIhdr get_ihdr;
  SetCompressionLevel set_compression_level;
  SetFilter set_filter;
};

template <typename Function>
Function Find(void* handle, const char* name) {
  return reinterpret_cast<Function>(dlsym(handle, name));
}

const Libpng& Library() {
  static const Libpng library = [] {
    Libpng l{Find<WriteInfo>(RTLD_NEXT, "png_write_info"),
             Find<WriteImage>(RTLD_NEXT, "png_write_image"),
             Find<WriteEnd>(RTLD_NEXT, "png_write_end"),
             Find<WriteChunk>(RTLD_DEFAULT, "png_write_chunk"),
             Find<GetIhdr>(RTLD_DEFAULT, "png_get_IHDR"),
             Find<SetCompressionLevel>(RTLD_DEFAULT, "png_set_compression_level"),
             Find<SetFilter>(RTLD_DEFAULT, "png_set_filter")};
    if (l.write_info == nullptr || l.write_image == nullptr || l.write_end == nullptr) {
      // called as libpng's, but there is no libpng after this library
      std::fputs("libteleop_gnuplot_png.so: libpng's png_write_* not found\n", stderr);
      std::abort();
    }
    return l;
  }();
  return library;
}

// the image png_write_info began (its info holds the header), and the one whose image data this
// library wrote (its IEND is due)
const PngStruct* g_started = nullptr;
const PngInfo* g_started_info = nullptr;
const PngStruct* g_written = nullptr;
// the last image's compressed data: kept here so that nothing with a destructor is alive when
// libpng may longjmp out of png_write_chunk (cairo's error handling)
std::vector<std::uint8_t> g_image_data;

// the image data of `rows` (CAIRO_FORMAT_RGB24) into g_image_data; false if it cannot be made
bool DeflateRgb24(std::uint8_t* const* rows, std::uint32_t width, std::uint32_t height) {
  try {
    teleop::app::PngDeflate deflate(width, 3);
    std::vector<std::uint8_t> rgb(3 * static_cast<std::size_t>(width));
    for (std::uint32_t y = 0; y < height; ++y) {
      const std::uint8_t* row = rows[y];
      for (std::uint32_t x = 0; x < width; ++x) {
        std::uint32_t pixel;
        __builtin_memcpy(&pixel, row + 4 * static_cast<std::size_t>(x), 4);
        rgb[3 * x] = static_cast<std::uint8_t>(pixel >> 16);
        rgb[3 * x + 1] = static_cast<std::uint8_t>(pixel >> 8);
        rgb[3 * x + 2] = static_cast<std::uint8_t>(pixel);
      }
      deflate.AddRow(rgb.data());
    }
    g_image_data = deflate.Finish();
    return true;
  } catch (...) {  // out of memory: libpng writes it
    return false;
  }
}

}  // namespace

extern "C" __attribute__((visibility("default"))) void png_write_info(PngStruct* png,
                                                                      const PngInfo* info) {
  const Libpng& libpng = Library();
  g_started = png;
  g_started_info = info;
  g_written = nullptr;
  if (libpng.set_compression_level != nullptr) libpng.set_compression_level(png, kZlibLevel);
  if (libpng.set_filter != nullptr) libpng.set_filter(png, kPngFilterTypeBase, kPngFilterNone);
  libpng.write_info(png, info);
}

extern "C" __attribute__((visibility("default"))) void png_write_image(PngStruct* png,
                                                                       std::uint8_t** rows) {
  const Libpng& libpng = Library();
  std::uint32_t width = 0, height = 0;
  int depth = 0, color = 0, interlace = 0, compression = 0, filter = 0;
  const bool rgb8 = png == g_started && libpng.write_chunk != nullptr &&
                    libpng.get_ihdr != nullptr &&
                    libpng.get_ihdr(png, g_started_info, &width, &height, &depth, &color,
                                    &interlace, &compression, &filter) != 0 &&
                    depth == 8 && color == kPngColorTypeRgb && interlace == kPngInterlaceNone;
  if (!rgb8 || !DeflateRgb24(rows, width, height)) {
    libpng.write_image(png, rows);
    return;
  }
  static constexpr std::uint8_t kIdat[5] = {'I', 'D', 'A', 'T', 0};
  g_written = png;
  libpng.write_chunk(png, kIdat, g_image_data.data(), g_image_data.size());
}

extern "C" __attribute__((visibility("default"))) void png_write_end(PngStruct* png,
                                                                     PngInfo* info) {
  const Libpng& libpng = Library();
  if (png != g_written) {
    libpng.write_end(png, info);
    return;
  }
  static constexpr std::uint8_t kIend[5] = {'I', 'E', 'N', 'D', 0};
  g_written = nullptr;
  g_started = nullptr;
  libpng.write_chunk(png, kIend, nullptr, 0);
}
