// The stand-in for builds with TELEOP_WITH_RENDER=OFF: asking for a video is a clear error.
#include "app/run/video_recording.h"

namespace teleop::app {

bool RenderingAvailable() { return false; }

struct VideoRecording::Impl {};

VideoRecording::VideoRecording(const MujocoWorld&, std::shared_ptr<const mjModel>,
                               const RenderConfig&, const std::string&) {
  throw RenderError("this build has no renderer (configured with TELEOP_WITH_RENDER=OFF)");
}
VideoRecording::~VideoRecording() = default;
void VideoRecording::Update(double, const FrameDecorations&) {}
void VideoRecording::Finish() {}
int VideoRecording::frames() const { return 0; }
double VideoRecording::render_wall_s() const { return 0.0; }

}  // namespace teleop::app
