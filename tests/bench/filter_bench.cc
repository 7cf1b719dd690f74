// The 1€ filter per sample: scalar, and the 3-vector in both cutoff modes, timestamped at 1 kHz
// (the haptic rate). Inputs cycle through 1,024 seeded samples; outputs go to a sink.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/filter/one_euro_filter.h"

namespace teleop {
namespace {

constexpr int kNumSamples = 1024;

const std::vector<Eigen::Vector3d>& Samples() {
  static const std::vector<Eigen::Vector3d> samples = [] {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> jitter(-1e-4, 1e-4);
    std::vector<Eigen::Vector3d> x(kNumSamples);
    for (int i = 0; i < kNumSamples; ++i) {
      x[i] = Eigen::Vector3d(0.05 * std::sin(0.01 * i), 0.02 * std::cos(0.013 * i), 0.1) +
             Eigen::Vector3d(jitter(rng), jitter(rng), jitter(rng));
    }
    return x;
  }();
  return samples;
}

void BM_OneEuroScalar(benchmark::State& state) {
  const auto& x = Samples();
  OneEuroFilter filter;
  double out = 0.0, t_s = 0.0;
  std::size_t i = 0;
  for (auto _ : state) {
    t_s += 0.001;
    filter.Filter(t_s, x[i++ % kNumSamples][0], &out);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(BM_OneEuroScalar);

void BM_OneEuroVector(benchmark::State& state) {
  const auto& x = Samples();
  OneEuroParams3 params;
  params.mode =
      state.range(0) == 0 ? OneEuroVectorMode::kPerAxis : OneEuroVectorMode::kSharedCutoff;
  OneEuroFilter3 filter(params);
  Eigen::Vector3d out;
  double t_s = 0.0;
  std::size_t i = 0;
  for (auto _ : state) {
    t_s += 0.001;
    filter.Filter(t_s, x[i++ % kNumSamples], &out);
    benchmark::DoNotOptimize(out);
  }
  state.SetLabel(state.range(0) == 0 ? "per_axis" : "shared_cutoff");
}
BENCHMARK(BM_OneEuroVector)->Arg(0)->Arg(1);

}  // namespace
}  // namespace teleop

BENCHMARK_MAIN();
