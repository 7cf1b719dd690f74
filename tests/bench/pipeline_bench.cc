// One TeleopPipeline::Step (1€ filter, mapping, RRMC step, command stream, expected reference,
// both couplings) on the ViperX chain from the shipped URDF, the stylus moving on a circle and
// the arm following its servo model.
#include <benchmark/benchmark.h>

#include <cmath>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "core/pipeline.h"

namespace teleop {
namespace {

void BM_PipelineStep(benchmark::State& state) {
  const SerialChain chain = app::LoadUrdfChain(app::DefaultUrdfPath());
  PipelineConfig config;
  config.servo_stiffness_n_m_per_rad << 48.8, 97.6, 97.6, 48.8, 48.8, 18.88;
  config.servo_damping_n_m_s_per_rad << 3.374, 6.748, 6.748, 3.374, 3.374, 0.851;
  config.passivity_enabled = state.range(0) != 0;
  TeleopPipeline pipeline(config, chain);
  JointVector q;
  q << 0, -0.543559, 0.935556, 0, -0.391997, 0;
  RobotState robot;
  robot.q = q;
  robot.X_BE = chain.Forward(q);
  robot.valid = true;
  pipeline.Reset(0.0, robot);
  StylusSample sample;
  sample.valid = true;
  PipelineOutput out;
  long k = 0;
  for (auto _ : state) {
    const double t = 1e-3 * static_cast<double>(k++);
    sample.t_s = t;
    sample.p_DS = Eigen::Vector3d(0.03 * std::cos(t), 0.03 * std::sin(t), 0.0);
    robot.t_s = t;
    pipeline.Step(t, sample, robot, &out);
    benchmark::DoNotOptimize(out);
    // the arm where its servo model puts it (cheap compared with the step: one FK)
    robot.q = out.q_expected;
    robot.X_BE.translation() = out.p_BE_expected;
  }
}
BENCHMARK(BM_PipelineStep)->Arg(0)->Arg(1)->ArgName("passivity");

}  // namespace
}  // namespace teleop

BENCHMARK_MAIN();
