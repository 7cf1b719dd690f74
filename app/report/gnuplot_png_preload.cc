// libteleop_gnuplot_png.so: preloaded into gnuplot (LD_PRELOAD, by GnuplotProcess in
// app/report/gnuplot.h), it makes the PNGs of gnuplot's pngcairo terminal cheaper to write
// without changing a pixel of them.
//
// cairo writes a PNG (cairo_surface_write_to_png_stream) with libpng's defaults: zlib level 6
// (Z_DEFAULT_COMPRESSION) and, for 8-bit RGB, a filter chosen row by row among all five (the PNG
// specification, ISO/IEC 15948, 12.8 "Filter selection"; libpng's png_set_filter). A plot is large
// flat areas and thin anti-aliased lines: trying five filters on every row costs more than it
// gains there, and so does the lazy match search of zlib's levels 4 to 9. With zlib level 3
// (levels 1 to 3 take the same time here and 3 compresses best) and the None filter on every row,
// libpng encodes one of box_press's 1200x800 run plots in about 5 ms instead of 21-23 ms, and
// the four files are 9 % larger together (354 kB instead of 324 kB).
//
// gnuplot has no setting for either, so this library interposes png_write_info, the call that
// writes the header chunks before any row, and sets both on the png_struct before calling
// libpng's own. Compression only: what the PNG decodes to is the same. A process that never calls
// png_write_info (no libpng) is not touched.
//
// Built without sanitizers (it runs inside gnuplot, which is not instrumented) and needing no
// libpng headers: the three functions are looked up by name, declared here as libpng 1.6's png.h
// declares them.
#include <dlfcn.h>

#include <cstdio>
#include <cstdlib>

namespace {

struct PngStruct;  // png_struct, opaque
struct PngInfo;    // png_info, opaque

using WriteInfo = void (*)(PngStruct*, const PngInfo*);
using SetCompressionLevel = void (*)(PngStruct*, int);
using SetFilter = void (*)(PngStruct*, int, int);

constexpr int kZlibLevel = 3;          // zlib.h: 1 (Z_BEST_SPEED) to 9; libpng's default is 6
constexpr int kPngFilterTypeBase = 0;  // png.h PNG_FILTER_TYPE_BASE, the only filter method
constexpr int kPngFilterNone = 0x08;   // png.h PNG_FILTER_NONE: the None filter on every row

template <typename Function>
Function Find(void* handle, const char* name) {
  return reinterpret_cast<Function>(dlsym(handle, name));
}

}  // namespace

extern "C" __attribute__((visibility("default"))) void png_write_info(PngStruct* png,
                                                                      const PngInfo* info) {
  // gnuplot is single-threaded: looked up at the first PNG, kept for the next
  static WriteInfo write_info = nullptr;
  static SetCompressionLevel set_compression_level = nullptr;
  static SetFilter set_filter = nullptr;
  if (write_info == nullptr) {
    write_info = Find<WriteInfo>(RTLD_NEXT, "png_write_info");
    set_compression_level = Find<SetCompressionLevel>(RTLD_DEFAULT, "png_set_compression_level");
    set_filter = Find<SetFilter>(RTLD_DEFAULT, "png_set_filter");
  }
  if (write_info == nullptr) {
    // called as libpng's png_write_info, but there is no libpng after this library
    std::fputs("libteleop_gnuplot_png.so: libpng's png_write_info not found\n", stderr);
    std::abort();
  }
  if (set_compression_level != nullptr) set_compression_level(png, kZlibLevel);
  if (set_filter != nullptr) set_filter(png, kPngFilterTypeBase, kPngFilterNone);
  write_info(png, info);
}
