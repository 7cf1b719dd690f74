// A study's expansion and its full check before anything runs: a 100 × 100 grid on box_press and
// on rrmc_circle (two variants, so three scenarios loaded per run). Issue bar: 10,000 runs expand
// and check in seconds. Against it, one run's check with a fresh CheckScenarioInputs (the MJCF
// compiled and the URDF read again), what the study's shared ScenarioInputsChecker avoids.
//   build/tests/bench/study_bench --benchmark_repetitions=3
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <string>

#include "app/model/source_tree.h"
#include "app/run/scenario_inputs_check.h"
#include "app/scenario/scenario_loader.h"
#include "app/study/study_expansion.h"
#include "app/study/study_loader.h"

namespace teleop::app {
namespace {

const char* const kScenarios[] = {"box_press", "rrmc_circle"};

std::string Path(int index) {
  return SourceTreeRoot() + "/scenarios/" + kScenarios[index] + ".yaml";
}

Study Grid10000(int index) {
  Study study = SuiteStudy({Path(index)});
  AddGridOption("haptics.stiffness_n_per_m=range(100, 1100, 10)", &study);
  AddGridOption("faults.latency_s=range(0, 0.1, 0.001)", &study);
  return study;
}

void BM_Expand10000(benchmark::State& state) {
  const Study study = Grid10000(0);
  for (auto _ : state) benchmark::DoNotOptimize(ExpandStudy(study).size());
}
BENCHMARK(BM_Expand10000)->Unit(benchmark::kMillisecond);

void BM_ExpandAndCheck10000(benchmark::State& state) {
  const Study study = Grid10000(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const std::vector<StudyRun> runs = ExpandStudy(study);
    benchmark::DoNotOptimize(CheckStudyRuns(study, runs).size());
  }
  state.SetLabel(kScenarios[state.range(0)]);
}
BENCHMARK(BM_ExpandAndCheck10000)->DenseRange(0, 1)->Unit(benchmark::kSecond)->Iterations(1);

void BM_FreshInputsCheckOfOneRun(benchmark::State& state) {
  const Scenario scenario = LoadScenario(Path(static_cast<int>(state.range(0))));
  for (auto _ : state) CheckScenarioInputs(scenario);
  state.SetLabel(kScenarios[state.range(0)]);
}
BENCHMARK(BM_FreshInputsCheckOfOneRun)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace teleop::app

BENCHMARK_MAIN();
