#pragma once
/// OffscreenRecorder: draws a MuJoCo world into an off-screen framebuffer and reads frames back as
/// RGB images with the first row at the top (MuJoCo's readback is bottom-up; the rows are flipped
/// in exactly one place, ReadFrame).
///
/// Setup checks what MuJoCo would otherwise get wrong silently: the off-screen buffer must really
/// be active after mjr_setBuffer, and the requested size must fit the model's off-screen size
/// (<visual><global offwidth offheight>). Scene quality (shadow map size, multisampling,
/// reflections) can be lowered per run for speed. Decorations: those of
/// app/render/scene_decorations.h (the target marker, the contact and stylus forces as arrows) and
/// an overlay with the time and the forces. Create, use and destroy on one thread, with an
/// OsMesaContext alive and current.

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "app/render/osmesa_context.h"
#include "app/render/scene_decorations.h"  // FrameDecorations

namespace teleop::app {

struct CameraSpec {
  std::string name;  ///< a named camera of the model; empty: the free camera below
  double azimuth_deg{140.0};
  double elevation_deg{-20.0};
  double distance_m{1.3};
  Eigen::Vector3d lookat_m{0.35, 0.0, 0.15};
};

struct RecorderSpec {
  int width{640};
  int height{480};
  CameraSpec camera;
  int shadow_size{0};   ///< shadow map size; 0 = no shadows
  int multisamples{0};  ///< off-screen multisampling
  /// Mirror images in reflective materials (the floor of models/scene_box.xml, reflectance 0.05).
  /// MuJoCo draws every geom a second time for them: in software rendering they cost as much as
  /// the scene itself (tests/bench/render_bench.cc), for a faint copy of the arm on the floor.
  bool reflections{false};
};

class OffscreenRecorder {
 public:
  /// `model` must outlive the recorder; its vis.quality settings are overridden by `spec` for the
  /// render context. Throws RenderError (buffer not active, size too large, unknown camera).
  OffscreenRecorder(const mjModel& model, const RecorderSpec& spec);
  ~OffscreenRecorder();
  OffscreenRecorder(const OffscreenRecorder&) = delete;
  OffscreenRecorder& operator=(const OffscreenRecorder&) = delete;

  /// Renders `data` with `decorations` and reads the frame into `rgb` (width·height·3 bytes, top
  /// row first).
  void Render(mjData* data, const FrameDecorations& decorations, std::vector<unsigned char>* rgb);

  int width() const { return spec_.width; }
  int height() const { return spec_.height; }

 private:
  // reads the framebuffer and flips it to top-down: the only flip in the program
  void ReadFrame(std::vector<unsigned char>* rgb);

  mjModel model_copy_;  // shallow copy for the changed quality settings (pointers shared)
  const mjModel& model_;
  RecorderSpec spec_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<unsigned char> bottom_up_;
};

}  // namespace teleop::app
