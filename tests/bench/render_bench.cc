// Frames per second of the shipped scene at 640x480: our recorder + encoder (rendering overlapped
// with ffmpeg encoding) next to MuJoCo's own sample/record.cc approach (render, read pixels, write
// raw frames; nothing overlapped), for three quality settings: MuJoCo's default (4096 shadow map,
// 4x multisampling), no shadows, and neither. Items per second = frames per second.
#include <benchmark/benchmark.h>

#include <cstdio>

#include "app/model/source_tree.h"
#include "app/render/offscreen_recorder.h"
#include "app/render/osmesa_context.h"
#include "app/render/video_encoder.h"
#include "app/sim/mujoco_handles.h"

namespace teleop::app {
namespace {

constexpr int kWidth = 640, kHeight = 480;

struct Quality {
  int shadow_size;
  int multisamples;
};
Quality QualityOf(const benchmark::State& state) {
  static const Quality kQualities[] = {{4096, 4}, {0, 4}, {0, 0}};
  return kQualities[state.range(0)];
}
const char* kLabels[] = {"mujoco_default(shadow4096,msaa4)", "no_shadow(msaa4)", "neither"};

struct World {
  World() : model(LoadMjcf(DefaultSceneModelPath())), data(MakeData(*model)) {
    const double q[] = {0, 0.137814, -0.174219, 0, 1.607202, 0};
    for (int i = 0; i < 6; ++i) data->qpos[i] = q[i];
    mj_forward(model.get(), data.get());
  }
  MjModelPtr model;
  MjDataPtr data;
};

void BM_RecordSampleApproach(benchmark::State& state) {
  OsMesaContext gl;
  World world;
  const Quality quality = QualityOf(state);
  // record.cc: mjr_makeContext on the model's settings, off-screen buffer, render + read + fwrite
  mjModel settings = *world.model;
  settings.vis.global.offwidth = kWidth;
  settings.vis.global.offheight = kHeight;
  settings.vis.quality.shadowsize = quality.shadow_size > 0 ? quality.shadow_size : 4096;
  settings.vis.quality.offsamples = quality.multisamples;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  mjv_defaultScene(&scene);
  mjv_defaultCamera(&camera);
  mjv_defaultOption(&option);
  mjr_defaultContext(&context);
  mjv_makeScene(world.model.get(), &scene, 2000);
  mjr_makeContext(&settings, &context, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_OFFSCREEN, &context);
  scene.flags[mjRND_SHADOW] = quality.shadow_size > 0;
  camera.type = mjCAMERA_FIXED;
  camera.fixedcamid = mj_name2id(world.model.get(), mjOBJ_CAMERA, "front");
  std::vector<unsigned char> rgb(kWidth * kHeight * 3);
  std::FILE* sink = std::fopen("/dev/null", "wb");
  const mjrRect viewport = {0, 0, kWidth, kHeight};
  for (auto _ : state) {
    mjv_updateScene(world.model.get(), world.data.get(), &option, nullptr, &camera, mjCAT_ALL,
                    &scene);
    mjr_render(viewport, &scene, &context);
    mjr_readPixels(rgb.data(), nullptr, viewport, &context);
    std::fwrite(rgb.data(), 1, rgb.size(), sink);
  }
  std::fclose(sink);
  mjr_freeContext(&context);
  mjv_freeScene(&scene);
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(kLabels[state.range(0)]);
}
BENCHMARK(BM_RecordSampleApproach)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_OursRenderAndEncode(benchmark::State& state) {
  OsMesaContext gl;
  World world;
  const Quality quality = QualityOf(state);
  RecorderSpec spec;
  spec.width = kWidth;
  spec.height = kHeight;
  spec.camera.name = "front";
  spec.shadow_size = quality.shadow_size;
  spec.multisamples = quality.multisamples;
  OffscreenRecorder recorder(*world.model, spec);
  VideoEncoder encoder("/tmp/teleop_render_bench.mp4", kWidth, kHeight, 30.0);
  FrameDecorations decorations;
  decorations.show_target = true;
  decorations.p_target_B = Eigen::Vector3d(0.4, 0, 0.1);
  for (auto _ : state) {
    std::vector<unsigned char> frame;
    recorder.Render(world.data.get(), decorations, &frame);
    encoder.Push(std::move(frame));
  }
  encoder.Finish();  // after timing: only the last queued frames (at most 8) are left
  std::remove("/tmp/teleop_render_bench.mp4");
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(kLabels[state.range(0)]);
}
BENCHMARK(BM_OursRenderAndEncode)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace teleop::app

BENCHMARK_MAIN();
