#pragma once
/// VideoRecording: the video of a run, frames due in simulated time (one every 1/fps), rendered
/// off-screen and encoded while the simulation goes on. The one place the runner touches
/// rendering; a build with TELEOP_WITH_RENDER=OFF compiles a stand-in that refuses to start.

#include <memory>
#include <string>

#include "app/render/offscreen_recorder.h"
#include "app/scenario/scenario.h"
#include "app/sim/mujoco_world.h"

namespace teleop::app {

/// True if this build can render (TELEOP_WITH_RENDER=ON).
bool RenderingAvailable();

class VideoRecording {
 public:
  /// Sets up GL, the recorder and the encoder writing `path`. Each frame draws `drawn` (the
  /// scene with its visual geoms, RigModel::visual_model) in the state `world` simulates, whose
  /// model must have drawn's joints. Throws RenderError.
  VideoRecording(const MujocoWorld& world, std::shared_ptr<const mjModel> drawn,
                 const RenderConfig& config, const std::string& path);
  ~VideoRecording();

  /// Renders and queues every frame due up to simulated time t_s.
  void Update(double t_s, const FrameDecorations& decorations);
  /// Completes the file. Throws RenderError.
  void Finish();

  int frames() const;
  double render_wall_s() const;  ///< wall time spent rendering and queueing

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace teleop::app
