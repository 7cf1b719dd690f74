#include "app/render/osmesa_context.h"

#include <GL/osmesa.h>

namespace teleop::app {
namespace {
// the default framebuffer is unused (MuJoCo draws into its own off-screen buffer)
constexpr int kBufferSide = 64;
}  // namespace

OsMesaContext::OsMesaContext() : buffer_(kBufferSide * kBufferSide * 4) {
  OSMesaContext context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (context == nullptr) throw RenderError("OSMesa: cannot create a GL context");
  if (!OSMesaMakeCurrent(context, buffer_.data(), GL_UNSIGNED_BYTE, kBufferSide, kBufferSide)) {
    OSMesaDestroyContext(context);
    throw RenderError("OSMesa: cannot make the GL context current");
  }
  context_ = context;
}

OsMesaContext::~OsMesaContext() { OSMesaDestroyContext(static_cast<OSMesaContext>(context_)); }

}  // namespace teleop::app
