#include "app/render/osmesa_context.h"

#include <GL/osmesa.h>
#include <dlfcn.h>

#include <string>

namespace teleop::app {
namespace {

// the default framebuffer is unused (MuJoCo draws into its own off-screen buffer)
constexpr int kBufferSide = 64;

// OSMesa is loaded when the first context is made, not linked: Mesa's software rasteriser brings
// LLVM, whose relocation costs every `teleop` process some 50 ms at start-up, rendering or not.
// RTLD_GLOBAL makes its gl* entry points visible to MuJoCo's GL loader (mjr_makeContext), as
// linking did.
constexpr const char* kOsMesaLibrary = "libOSMesa.so.8";

struct OsMesaApi {
  decltype(&OSMesaCreateContextExt) create{nullptr};
  decltype(&OSMesaMakeCurrent) make_current{nullptr};
  decltype(&OSMesaDestroyContext) destroy{nullptr};
};

/// The library's entry points, loaded once (it stays loaded for the process). Throws RenderError.
const OsMesaApi& LoadOsMesa() {
  static const OsMesaApi api = [] {
    void* library = dlopen(kOsMesaLibrary, RTLD_NOW | RTLD_GLOBAL);
    if (library == nullptr) {
      const char* why = dlerror();
      throw RenderError(std::string("OSMesa: cannot load ") + kOsMesaLibrary + " (" +
                        (why != nullptr ? why : "unknown") +
                        "); rendering needs Debian's libosmesa6 (scripts/setup.sh)");
    }
    OsMesaApi loaded;
    loaded.create = reinterpret_cast<decltype(&OSMesaCreateContextExt)>(
        dlsym(library, "OSMesaCreateContextExt"));
    loaded.make_current =
        reinterpret_cast<decltype(&OSMesaMakeCurrent)>(dlsym(library, "OSMesaMakeCurrent"));
    loaded.destroy =
        reinterpret_cast<decltype(&OSMesaDestroyContext)>(dlsym(library, "OSMesaDestroyContext"));
    if (!loaded.create || !loaded.make_current || !loaded.destroy) {
      throw RenderError(std::string("OSMesa: ") + kOsMesaLibrary +
                        " lacks the OSMesa entry points");
    }
    return loaded;
  }();
  return api;
}

}  // namespace

OsMesaContext::OsMesaContext() : buffer_(kBufferSide * kBufferSide * 4) {
  const OsMesaApi& api = LoadOsMesa();
  OSMesaContext context = api.create(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (context == nullptr) throw RenderError("OSMesa: cannot create a GL context");
  if (!api.make_current(context, buffer_.data(), GL_UNSIGNED_BYTE, kBufferSide, kBufferSide)) {
    api.destroy(context);
    throw RenderError("OSMesa: cannot make the GL context current");
  }
  context_ = context;
}

OsMesaContext::~OsMesaContext() { LoadOsMesa().destroy(static_cast<OSMesaContext>(context_)); }

}  // namespace teleop::app
