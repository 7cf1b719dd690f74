// One SEIKO step (statics and their derivatives, QP build, Goldfarb–Idnani solve) on the ViperX
// chain from the shipped URDF: in free space following a moving target, and in contact holding a
// point while the normal force follows a slow ramp.
#include <benchmark/benchmark.h>

#include <cmath>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "core/ik/seiko_ik.h"

namespace teleop {
namespace {

const JointVector kStart = (JointVector() << 0, 0.137814, -0.174219, 0, 1.607202, 0).finished();

void BM_SeikoStep(benchmark::State& state) {
  const SerialChain chain = app::LoadUrdfChain(app::DefaultUrdfPath());
  SeikoParams params;
  params.posture_rad = kStart;
  SeikoIk seiko(chain, params);
  seiko.Reset(kStart);
  const Eigen::Isometry3d X0 = chain.Forward(kStart);
  SeikoContact contact;
  contact.enabled = state.range(0) != 0;
  contact.p_BC_target = X0.translation();
  SeikoOutput out;
  long k = 0;
  for (auto _ : state) {
    const double t = 1e-3 * static_cast<double>(k++);
    Eigen::Isometry3d target = X0;
    if (!contact.enabled) target.translation().x() += 0.05 * std::sin(1.2 * t);
    contact.target_normal_force_n = 2.5 * (1.0 - std::cos(0.5 * t));
    benchmark::DoNotOptimize(seiko.Step(target, contact, &out));
  }
}
BENCHMARK(BM_SeikoStep)->Arg(0)->Arg(1)->ArgName("contact");

}  // namespace
}  // namespace teleop

BENCHMARK_MAIN();
