#include "app/render/offscreen_recorder.h"

#include <cstdio>
#include <cstring>

namespace teleop::app {
namespace {

constexpr int kMaxGeoms = 2000;

}  // namespace

OffscreenRecorder::OffscreenRecorder(const mjModel& model, const RecorderSpec& spec)
    : model_copy_(model), model_(model), spec_(spec) {
  // the model declares the largest frame; a run may ask for that or less, never more
  if (spec.width > model.vis.global.offwidth || spec.height > model.vis.global.offheight) {
    throw RenderError(
        "render size " + std::to_string(spec.width) + "x" + std::to_string(spec.height) +
        " exceeds the model's off-screen size " + std::to_string(model.vis.global.offwidth) + "x" +
        std::to_string(model.vis.global.offheight) + " (<visual><global offwidth offheight>)");
  }
  // a shallow copy carries this run's framebuffer size and quality into mjr_makeContext only
  model_copy_.vis.global.offwidth = spec.width;
  model_copy_.vis.global.offheight = spec.height;
  model_copy_.vis.quality.offsamples = spec.multisamples;
  // without shadows the map is never drawn, yet mjr_makeContext allocates it at the model's size
  // (2048² in models/scene_box.xml: some 50 ms of OSMesa set-up per run)
  model_copy_.vis.quality.shadowsize = spec.shadow_size > 0 ? spec.shadow_size : 1;

  mjv_defaultScene(&scene_);
  mjv_defaultCamera(&camera_);
  mjv_defaultOption(&option_);
  mjr_defaultContext(&context_);
  mjv_makeScene(&model_, &scene_, kMaxGeoms);
  mjr_makeContext(&model_copy_, &context_, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw RenderError("MuJoCo's off-screen framebuffer is not active (mjr_setBuffer fell back)");
  }
  scene_.flags[mjRND_SHADOW] = spec.shadow_size > 0 ? 1 : 0;
  scene_.flags[mjRND_REFLECTION] = spec.reflections ? 1 : 0;

  if (!spec.camera.name.empty()) {
    const int id = mj_name2id(&model_, mjOBJ_CAMERA, spec.camera.name.c_str());
    if (id < 0) {
      mjr_freeContext(&context_);
      mjv_freeScene(&scene_);
      throw RenderError("the model has no camera named '" + spec.camera.name + "'");
    }
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = id;
  } else {
    camera_.type = mjCAMERA_FREE;
    camera_.azimuth = spec.camera.azimuth_deg;
    camera_.elevation = spec.camera.elevation_deg;
    camera_.distance = spec.camera.distance_m;
    for (int i = 0; i < 3; ++i) camera_.lookat[i] = spec.camera.lookat_m[i];
  }
  bottom_up_.resize(static_cast<std::size_t>(spec.width) * spec.height * 3);
}

OffscreenRecorder::~OffscreenRecorder() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void OffscreenRecorder::ReadFrame(std::vector<unsigned char>* rgb) {
  const mjrRect viewport = {0, 0, spec_.width, spec_.height};
  mjr_readPixels(bottom_up_.data(), nullptr, viewport, &context_);
  // OpenGL rows run bottom-up; images run top-down
  const std::size_t row = static_cast<std::size_t>(spec_.width) * 3;
  rgb->resize(bottom_up_.size());
  for (int y = 0; y < spec_.height; ++y) {
    std::memcpy(rgb->data() + y * row, bottom_up_.data() + (spec_.height - 1 - y) * row, row);
  }
}

void OffscreenRecorder::Render(mjData* data, const FrameDecorations& decorations,
                               std::vector<unsigned char>* rgb) {
  const mjrRect viewport = {0, 0, spec_.width, spec_.height};
  mjv_updateScene(&model_, data, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  AddDecorations(decorations, &scene_);
  mjr_render(viewport, &scene_, &context_);
  char values[128];
  std::snprintf(values, sizeof(values), "%.2f s\n%.2f N\n%.2f N", decorations.t_s,
                decorations.f_contact_B.norm(), decorations.feedback_n);
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, "time\ncontact\nfeedback", values,
              &context_);
  ReadFrame(rgb);
}

}  // namespace teleop::app
