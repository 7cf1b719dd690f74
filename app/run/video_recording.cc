#include "app/run/video_recording.h"

#include <algorithm>
#include <chrono>
#include <utility>

#include "app/render/osmesa_context.h"
#include "app/render/video_encoder.h"

namespace teleop::app {

bool RenderingAvailable() { return true; }

// the GL context is created first and destroyed last: members go in that order
struct VideoRecording::Impl {
  Impl(const MujocoWorld& world, std::shared_ptr<const mjModel> drawn_model,
       const RenderConfig& config, const std::string& path)
      : world(world),
        drawn(std::move(drawn_model)),
        drawn_data(MakeData(*drawn)),
        recorder(*drawn, Spec(config)),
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

  // the drawn model in the simulated state: its joints are the simulated model's (MjcfParts),
  // so the state is copied and what mjv_updateScene reads is computed from it: poses
  // (mj_kinematics), subtree centres for tracking cameras and lights (mj_comPos), camera and
  // light poses (mj_camlight); mujoco.h
  mjData* Pose() {
    const mjData& simulated = world.data();
    std::copy(simulated.qpos, simulated.qpos + drawn->nq, drawn_data->qpos);
    drawn_data->time = simulated.time;
    mj_kinematics(drawn.get(), drawn_data.get());
    mj_comPos(drawn.get(), drawn_data.get());
    mj_camlight(drawn.get(), drawn_data.get());
    return drawn_data.get();
  }

  OsMesaContext gl;
  const MujocoWorld& world;
  std::shared_ptr<const mjModel> drawn;
  MjDataPtr drawn_data;
  OffscreenRecorder recorder;
  VideoEncoder encoder;
  double frame_period_s;
  long next_frame{0};
  double render_wall_s{0.0};
};

VideoRecording::VideoRecording(const MujocoWorld& world, std::shared_ptr<const mjModel> drawn,
                               const RenderConfig& config, const std::string& path) {
  if (!drawn || drawn->nq != world.model().nq) {
    throw RenderError("the drawn model does not have the simulated model's joints");
  }
  impl_ = std::make_unique<Impl>(world, std::move(drawn), config, path);
}

VideoRecording::~VideoRecording() = default;

void VideoRecording::Update(double t_s, const FrameDecorations& decorations) {
  // a frame is due at every multiple of the frame period of simulated time
  while (impl_->next_frame * impl_->frame_period_s <= t_s + 1e-9) {
    const auto start = std::chrono::steady_clock::now();
    std::vector<unsigned char> frame = impl_->encoder.TakeBuffer();
    impl_->recorder.Render(impl_->Pose(), decorations, &frame);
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
