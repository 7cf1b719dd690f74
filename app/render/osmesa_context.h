#pragma once
/// An OSMesa (software) OpenGL context, made current on the calling thread. MuJoCo's renderer
/// needs a current context before mjr_makeContext; it then renders into its own off-screen
/// framebuffer, so the OSMesa buffer itself can stay small. Create, use and destroy on one thread.

#include <vector>

#include "app/teleop_error.h"

namespace teleop::app {

/// Rendering could not be set up or failed; the message says what (exit code 3).
class RenderError : public DeviceIoError {
 public:
  using DeviceIoError::DeviceIoError;
};

class OsMesaContext {
 public:
  /// Throws RenderError if OSMesa cannot create or bind a context.
  OsMesaContext();
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

 private:
  void* context_{nullptr};  // OSMesaContext, kept opaque so GL headers stay in the .cc
  std::vector<unsigned char> buffer_;
};

}  // namespace teleop::app
