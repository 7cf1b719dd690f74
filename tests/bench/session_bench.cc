// A run's per-run state from a loaded model: Session construction (its own mjData over the shared
// const mjModel, started from the model's settled state, the pipeline, the backends, the stylus)
// against RigModel::Build (URDF, MJCF, trace, settling), for box_press, recorded_replay (the
// trace's samples shared) and seiko_press. Issue bar: a session in ≤ 1 ms.
//   build/tests/bench/session_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "app/model/source_tree.h"
#include "app/run/rig_model.h"
#include "app/run/session.h"
#include "app/scenario/scenario_loader.h"

namespace teleop::app {
namespace {

const char* const kScenarios[] = {"box_press", "recorded_replay", "seiko_press"};

Scenario Shipped(int index) {
  return LoadScenario(SourceTreeRoot() + "/scenarios/" + kScenarios[index] + ".yaml");
}

void BM_SessionFromModel(benchmark::State& state) {
  const std::shared_ptr<const RigModel> model = RigModel::Build(Shipped(state.range(0)));
  for (auto _ : state) {
    Session session(model);
    benchmark::DoNotOptimize(&session);
  }
  state.SetLabel(kScenarios[state.range(0)]);
}
BENCHMARK(BM_SessionFromModel)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

void BM_RigModelBuild(benchmark::State& state) {
  const Scenario scenario = Shipped(state.range(0));
  for (auto _ : state) {
    const std::shared_ptr<const RigModel> model = RigModel::Build(scenario);
    benchmark::DoNotOptimize(model.get());
  }
  state.SetLabel(kScenarios[state.range(0)]);
}
BENCHMARK(BM_RigModelBuild)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace teleop::app

BENCHMARK_MAIN();
