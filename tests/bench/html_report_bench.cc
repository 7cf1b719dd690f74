// What writing report.html costs a run: WriteRunReport on the folder of box_press as shipped
// (8.5 s, 8,500 log rows; the run made once, outside the timing), reading log.csv, decimating
// and writing the page. CPU time, so other loads on the machine matter less than for the wall
// time tests/bench/report_bench.sh takes.
//   build/tests/bench/html_report_bench --benchmark_repetitions=5
//   --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "app/model/source_tree.h"
#include "app/report/html_report.h"
#include "app/run/rig_model.h"
#include "app/run/scenario_runner.h"
#include "app/scenario/scenario_loader.h"

namespace teleop::app {
namespace {

void BM_WriteRunReportBoxPress(benchmark::State& state) {
  const Scenario scenario = LoadScenario(SourceTreeRoot() + "/scenarios/box_press.yaml");
  const std::string dir =
      (std::filesystem::temp_directory_path() / "teleop_html_report_bench").string();
  RunOptions options;
  options.out_dir = dir;
  options.plots = false;
  options.report = false;
  RunScenario(scenario, options);
  RunReportSpec spec;
  spec.run_dir = dir;
  spec.plot = PlotSpecOf(scenario, *RigModel::Build(scenario));
  for (auto _ : state) WriteRunReport(spec);
  state.counters["bytes"] =
      static_cast<double>(std::filesystem::file_size(dir + "/" + ReportFileName()));
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_WriteRunReportBoxPress)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace teleop::app

BENCHMARK_MAIN();
