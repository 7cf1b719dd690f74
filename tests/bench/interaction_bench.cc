// One tick of the interaction figures (app/run/interaction_metrics.h) at 1 kHz: in contact with a
// rendered force (the worst case: the 251 sums of the lag search and the 51-tick average) and in
// free space without force (the lag search skipped). A pipeline tick is several microseconds
// (pipeline_bench), so this should stay well under a tenth of it.
//   build/tests/bench/interaction_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>

#include "app/run/interaction_metrics.h"

namespace teleop::app {
namespace {

void BM_InteractionTick(benchmark::State& state) {
  const bool contact = state.range(0) != 0;
  InteractionMetrics metrics(InteractionMetricsConfig{});
  InteractionTick k;
  k.dt_s = 1e-3;
  k.in_contact = contact;
  k.p_actual_B = Eigen::Vector3d(0.4, 0.0, 0.1);
  long n = 0;
  for (auto _ : state) {
    const double s = contact ? 5.0 + std::sin(1e-3 * n) : 0.0;
    k.f_contact_B = Eigen::Vector3d(0, 0, s);
    k.f_D = Eigen::Vector3d(0, 0.3 * s, 0);
    k.v_D = Eigen::Vector3d(0, 1e-3 * std::cos(1e-3 * n), 0);
    k.p_ref_B = k.p_actual_B + Eigen::Vector3d(0, 0, 0.004 + 1e-4 * s);
    metrics.Add(k);
    ++n;
  }
  benchmark::DoNotOptimize(metrics.Finish());
  state.SetLabel(contact ? "contact" : "free space");
}
BENCHMARK(BM_InteractionTick)->Arg(1)->Arg(0)->Unit(benchmark::kNanosecond);

}  // namespace
}  // namespace teleop::app

BENCHMARK_MAIN();
