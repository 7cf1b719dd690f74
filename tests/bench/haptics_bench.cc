// One haptic tick of force feedback: VirtualCoupling::Compute, PassivityObserver::Apply, and the
// two in sequence as the pipeline will call them. Inputs cycle through 1,024 seeded ticks (errors
// in and beyond the deadband, some saturating); results go to a sink so nothing is optimised away.
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "core/haptics/passivity_observer.h"
#include "core/haptics/virtual_coupling.h"

namespace teleop {
namespace {

constexpr int kNumTicks = 1024;

const std::vector<CouplingInput>& Ticks() {
  static const std::vector<CouplingInput> ticks = [] {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> error(-0.03, 0.03), speed(-0.2, 0.2);
    std::vector<CouplingInput> out(kNumTicks);
    for (int k = 0; k < kNumTicks; ++k) {
      out[k].t_s = 0.001 * k;
      out[k].p_ref_B = Eigen::Vector3d(0.3, 0.0, 0.2);
      out[k].p_actual_B = out[k].p_ref_B + Eigen::Vector3d(error(rng), error(rng), error(rng));
      out[k].v_stylus_D = Eigen::Vector3d(speed(rng), speed(rng), speed(rng));
    }
    return out;
  }();
  return ticks;
}

void BM_CouplingCompute(benchmark::State& state) {
  VirtualCoupling coupling;
  const auto& ticks = Ticks();
  CouplingOutput out;
  std::size_t i = 0;
  double t_offset_s = 0.0;
  for (auto _ : state) {
    CouplingInput input = ticks[i];
    input.t_s += t_offset_s;
    benchmark::DoNotOptimize(coupling.Compute(input, &out));
    benchmark::DoNotOptimize(out.f_D.data());
    if (++i == ticks.size()) {
      // next lap, later in time, so the ramp stays done
      i = 0;
      t_offset_s += kNumTicks * 0.001;
    }
  }
}
BENCHMARK(BM_CouplingCompute);

void BM_PassivityApply(benchmark::State& state) {
  PassivityObserver observer;
  const auto& ticks = Ticks();
  std::size_t i = 0;
  double t_s = 0.0;
  for (auto _ : state) {
    Eigen::Vector3d f_D = 5.0 * ticks[i].v_stylus_D;  // active, so the controller works
    t_s += 0.001;
    benchmark::DoNotOptimize(observer.Apply(t_s, ticks[i].v_stylus_D, &f_D));
    benchmark::DoNotOptimize(f_D.data());
    if (++i == ticks.size()) i = 0;
  }
}
BENCHMARK(BM_PassivityApply);

void BM_CouplingThenPassivity(benchmark::State& state) {
  VirtualCoupling coupling;
  PassivityObserver observer;
  const auto& ticks = Ticks();
  CouplingOutput out;
  std::size_t i = 0;
  double t_s = 0.0;
  for (auto _ : state) {
    CouplingInput input = ticks[i];
    t_s += 0.001;
    input.t_s = t_s;
    benchmark::DoNotOptimize(coupling.Compute(input, &out));
    benchmark::DoNotOptimize(observer.Apply(t_s, input.v_stylus_D, &out.f_D));
    benchmark::DoNotOptimize(out.f_D.data());
    if (++i == ticks.size()) i = 0;
  }
}
BENCHMARK(BM_CouplingThenPassivity);

}  // namespace
}  // namespace teleop

BENCHMARK_MAIN();
