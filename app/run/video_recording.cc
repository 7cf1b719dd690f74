#include "app/run/video_recording.h"

#include <chrono>

#include "app/render/osmesa_context.h"
#include "app/render/video_encoder.h"

namespace teleop::app {

bool RenderingAvailable() { return true; }

// the GL context is created first and destroyed last: members go in that order
struct VideoRecording::Impl {
  Impl(MujocoWorld* world, const RenderConfig& config, const std::string& path)
      : world(world),
        recorder(world->model(), Spec(config)),
        encoder(path, config.width, config.height, config.fps),
        frame_period_s(1.0 / config.fps) {}

  static RecorderSpec Spec(const RenderConfig& config) {
    RecorderSpec spec;
    spec.width = config.width;
    spec.height = config.height;
    if (config.camera_mode == CameraMode::kNamed) spec.camera.name = config.camera_name;
    spec.camera.azimuth_deg = config.azimuth_deg;
    spec.camera.elevation_deg = config.elevation_deg;
    spec.camera.distance_m = config.distance_m;
    spec.camera.lookat_m = config.lookat_m;
    spec.shadow_size = config.shadows ? 2048 : 0;
    spec.multisamples = config.multisamples;
    return spec;
  }

  OsMesaContext gl;
  MujocoWorld* world;
  OffscreenRecorder recorder;
  VideoEncoder encoder;
  double frame_period_s;
  long next_frame{0};
  double render_wall_s{0.0};
};

VideoRecording::VideoRecording(MujocoWorld* world, const RenderConfig& config,
                               const std::string& path)
    : impl_(std::make_unique<Impl>(world, config, path)) {}

VideoRecording::~VideoRecording() = default;

void VideoRecording::Update(double t_s, const FrameDecorations& decorations) {
  // a frame is due at every multiple of the frame period of simulated time
  while (impl_->next_frame * impl_->frame_period_s <= t_s + 1e-9) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<unsigned char> frame = impl_->encoder.TakeBuffer();
    impl_->recorder.Render(&impl_->world->data(), decorations, &frame);
    impl_->encoder.Push(std::move(frame));
    ++impl_->next_frame;
    impl_->render_wall_s +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
}

void VideoRecording::Finish() { impl_->encoder.Finish(); }
int VideoRecording::frames() const { return impl_->encoder.frames(); }
double VideoRecording::render_wall_s() const { return impl_->render_wall_s; }

}  // namespace teleop::app
