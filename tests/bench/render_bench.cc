// Frames per second of the shipped scene (the meshed ViperX 300s, models/scene_box.xml) at 640x480,
// and where a frame's time goes:
// - BM_FrameStages: mjv_updateScene, mjr_render, mjr_overlay and mjr_readPixels timed one by one
//   (glFinish after each GL stage), with the arm's meshes or its collision primitives, with and
//   without floor reflections (counters in ms per frame);
// - BM_EncodeOnly: ffmpeg/x264 fed one fixed frame, its CPU per frame (getrusage of the child);
// - BM_RecordSampleApproach: MuJoCo's sample/record.cc (render, read pixels, write raw frames;
//   nothing overlapped, reflections on as there) for three quality settings: MuJoCo's default
//   (4096 shadow map, 4x multisampling), no shadows, and neither;
// - BM_OursRenderAndEncode: our recorder + encoder (rendering overlapped with encoding), same
//   three settings, reflections off as in a run.
// Items per second = frames per second.
#include <benchmark/benchmark.h>
#include <dlfcn.h>
#include <sys/resource.h>

#include <chrono>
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

// glFinish from the OSMesa library OsMesaContext loaded (RTLD_GLOBAL; the bench links no GL)
void GlFinish() {
  using Finish = void (*)();
  static const auto finish = reinterpret_cast<Finish>(dlsym(RTLD_DEFAULT, "glFinish"));
  if (finish != nullptr) finish();
}

double ElapsedMs(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since)
      .count();
}

// args: 0 meshes / 1 primitives; 0 no reflections / 1 reflections
void BM_FrameStages(benchmark::State& state) {
  OsMesaContext gl;
  World world;
  const bool meshes = state.range(0) == 0;
  mjModel settings = *world.model;
  settings.vis.global.offwidth = kWidth;
  settings.vis.global.offheight = kHeight;
  settings.vis.quality.shadowsize = 1;
  settings.vis.quality.offsamples = 0;
  mjvScene scene;
  mjvCamera camera;
  mjvOption option;
  mjrContext context;
  mjv_defaultScene(&scene);
  mjv_defaultCamera(&camera);
  mjv_defaultOption(&option);
  mjr_defaultContext(&context);
  option.geomgroup[2] = meshes;   // models/vx300s/vx300s.xml: visual meshes in group 2,
  option.geomgroup[3] = !meshes;  // collision primitives in group 3
  mjv_makeScene(world.model.get(), &scene, 2000);
  mjr_makeContext(&settings, &context, mjFONTSCALE_150);
  mjr_setBuffer(mjFB_OFFSCREEN, &context);
  scene.flags[mjRND_SHADOW] = 0;
  scene.flags[mjRND_REFLECTION] = state.range(1) != 0;
  camera.type = mjCAMERA_FIXED;
  camera.fixedcamid = mj_name2id(world.model.get(), mjOBJ_CAMERA, "front");
  std::vector<unsigned char> rgb(kWidth * kHeight * 3);
  const mjrRect viewport = {0, 0, kWidth, kHeight};
  double update_ms = 0, render_ms = 0, overlay_ms = 0, read_ms = 0;
  for (auto _ : state) {
    auto start = std::chrono::steady_clock::now();
    mjv_updateScene(world.model.get(), world.data.get(), &option, nullptr, &camera, mjCAT_ALL,
                    &scene);
    update_ms += ElapsedMs(start);
    start = std::chrono::steady_clock::now();
    mjr_render(viewport, &scene, &context);
    GlFinish();
    render_ms += ElapsedMs(start);
    start = std::chrono::steady_clock::now();
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, "time\ncontact\nfeedback",
                "1.00 s\n0.00 N\n0.00 N", &context);
    GlFinish();
    overlay_ms += ElapsedMs(start);
    start = std::chrono::steady_clock::now();
    mjr_readPixels(rgb.data(), nullptr, viewport, &context);
    read_ms += ElapsedMs(start);
  }
  mjr_freeContext(&context);
  mjv_freeScene(&scene);
  const double n = static_cast<double>(state.iterations());
  state.counters["update_ms"] = update_ms / n;
  state.counters["render_ms"] = render_ms / n;
  state.counters["overlay_ms"] = overlay_ms / n;
  state.counters["readback_ms"] = read_ms / n;
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::string(meshes ? "meshes" : "primitives") +
                 (state.range(1) != 0 ? ",reflections" : ",no_reflections"));
}
BENCHMARK(BM_FrameStages)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

double ChildrenCpuMs() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return 1e3 * (usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-3 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// x264 alone: one rendered frame pushed over and over; the counter is ffmpeg's CPU per frame
void BM_EncodeOnly(benchmark::State& state) {
  std::vector<unsigned char> frame;
  {
    OsMesaContext gl;
    World world;
    RecorderSpec spec;
    spec.camera.name = "front";
    OffscreenRecorder recorder(*world.model, spec);
    recorder.Render(world.data.get(), FrameDecorations{}, &frame);
  }
  const double cpu_before_ms = ChildrenCpuMs();
  VideoEncoder encoder("/tmp/teleop_render_bench_encode.mp4", kWidth, kHeight, 30.0);
  for (auto _ : state) {
    std::vector<unsigned char> next = encoder.TakeBuffer();
    next = frame;
    encoder.Push(std::move(next));
  }
  encoder.Finish();  // ffmpeg is reaped here: its CPU time counts from now on
  std::remove("/tmp/teleop_render_bench_encode.mp4");
  state.counters["ffmpeg_cpu_ms"] = (ChildrenCpuMs() - cpu_before_ms) / state.iterations();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EncodeOnly)->Unit(benchmark::kMillisecond)->UseRealTime();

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
    std::vector<unsigned char> frame = encoder.TakeBuffer();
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
