// The latency from the Touch's servo callback to the force it renders, with the simulated arm in
// the loop, as `teleop run scenarios/live/touch_box_press.yaml` runs it: the real TouchDevice
// backend (app/hardware/touch_device.cc) against the OpenHaptics emulator, whose scheduler thread
// runs the servo callback every 1 ms; the pipeline and MuJoCo in a loop paced at 1 kHz on the
// wall clock (SCHED_FIFO where allowed). Every 200 ms the stylus steps 2 cm along device X; the
// latency of a step is the number of servo ticks from the first tick that saw the new pose to
// the first that rendered a force changed by it. The 1€ filter and the deadband are off, so the
// first tick's change is the chain's own delay, not a filter's lag.
//   build/tests/bench/touch_latency_bench [STEPS]   (default 100)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "app/hardware/touch_device.h"
#include "app/model/source_tree.h"
#include "app/run/realtime_priority.h"
#include "app/run/rig_model.h"
#include "app/run/session.h"
#include "app/scenario/scenario_loader.h"
#include "hd_emulator.h"

namespace teleop::app {
namespace {

namespace hd = testing::hd_emulator;

constexpr long kStepTicks = 200;
constexpr double kStepMm = 20.0;
constexpr double kChangeN = 0.05;

int Run(int steps) {
  const Scenario scenario = LoadScenario(
      SourceTreeRoot() + "/scenarios/live/touch_box_press.yaml",
      {"master.source=synthetic", "filter.enabled=false", "haptics.deadband_m=0"});
  Session session(RigModel::Build(scenario), SessionPacing{true, 1.0});
  hd::Reset();
  TouchDevice touch(TouchDeviceConfig{});

  RealtimePriority priority;
  TeleopPipeline& pipeline = session.pipeline();
  RobotBackend& robot = session.robot();
  RobotState state;
  robot.Read(0.0, &state);
  pipeline.Reset(0.0, state);

  // the loop of RunTicks with the Touch in the stylus's place, and the steps scripted in
  std::vector<long> step_frames;
  StylusSample sample;
  PipelineOutput out;
  const long ticks = (steps + 1) * kStepTicks;
  for (long k = 0; k < ticks; ++k) {
    const double t = k * 1e-3;
    if (k > 0 && k % kStepTicks == 0) {
      hd::Pose pose;
      pose.p_mm[0] = (k / kStepTicks) % 2 == 1 ? kStepMm : 0.0;
      step_frames.push_back(hd::Snapshot().frames);  // frames that begin from now on see it
      hd::SetPose(pose);
    }
    touch.Read(t, &sample);
    robot.Read(t, &state);
    pipeline.Step(t, sample, state, &out);
    robot.Write(t, out.command);
    touch.WriteForce(t, out.f_D);
    session.AdvanceTo(t + 1e-3);
  }
  session.Stop(ticks * 1e-3);
  const hd::Record record = hd::Snapshot();

  // for each step: the first frame after it whose force differs from the frame before it
  std::vector<long> latency;
  for (const long s : step_frames) {
    if (s < 1 || s >= static_cast<long>(record.forces_n.size())) continue;
    const auto& before = record.forces_n[s - 1];
    for (long f = s; f < static_cast<long>(record.forces_n.size()) && f < s + 50; ++f) {
      const auto& now = record.forces_n[f];
      const double change = std::abs(now[0] - before[0]) + std::abs(now[1] - before[1]) +
                            std::abs(now[2] - before[2]);
      if (change > kChangeN) {
        latency.push_back(f - s + 1);  // ticks: the one that saw the pose counts as the first
        break;
      }
    }
  }
  if (latency.empty()) {
    std::fprintf(stderr, "touch_latency_bench: no step changed the force\n");
    return 1;
  }
  std::sort(latency.begin(), latency.end());
  const auto share = [&](long ticks_at_most) {
    return 100.0 * static_cast<double>(std::count_if(latency.begin(), latency.end(),
                                                     [&](long l) { return l <= ticks_at_most; })) /
           static_cast<double>(latency.size());
  };
  std::printf("steps %zu of %d, servo ticks from the pose to its force (1 ms each): "
              "median %ld, max %ld; within 1 tick %.0f %%, within 2 %.0f %%\n",
              latency.size(), steps, latency[latency.size() / 2], latency.back(), share(1),
              share(2));
  std::printf("loop: %ld overruns of %ld ticks, real-time scheduling %s\n",
              session.pacer()->overruns(), ticks, priority.raised() ? "yes" : "no");
  return 0;
}

}  // namespace
}  // namespace teleop::app

int main(int argc, char** argv) {
  const int steps = argc > 1 ? std::atoi(argv[1]) : 100;
  return teleop::app::Run(steps > 0 ? steps : 100);
}
