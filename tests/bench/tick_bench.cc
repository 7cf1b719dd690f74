// A whole box_press tick against the physics alone, on the same compiled scene, and what the tick
// spends between the two. Issue bar: the whole tick at most 1.5x the bare mj_step.
//
//   BM_BareMjStep/0     mj_step on models/scene_box.xml as box_press compiles it for simulation
//                       (without its visual geoms, MjcfParts::kPhysics), the arm driven by the
//                       controls box_press itself gave it (recorded once, replayed): the physics
//                       limit, with the same contacts
//   BM_BareMjStep/1     the same on the whole scene, its eleven visual meshes included
//   BM_Tick/<stage>     box_press's ticks through RunTicks (app/run/scenario_runner.h) with the
//                       sinks of a run up to <stage>:
//                         0 session   stylus, pipeline, servo model and physics, no sinks
//                         1 figures   + the summary's sinks (clock, metrics, interaction, device)
//                         2 log_in_loop + log.csv, a row every tick, formatted in the loop
//                         3 log       + log.csv formatted and written on its own thread, as
//                                       in a run
//                         4 mcap      + run.mcap (compressed on its own thread, as in a run)
//                       stage 4 is a whole `teleop run`'s tick (--no-plots, no video)
//
// Each iteration is the whole 8.5 s run (8,500 ticks); the counter `per_tick` is its wall time per
// tick, and the CPU column is the whole process's (the writer threads' too), what a study running
// a run on every core pays. A run's files go to a temporary folder.
//   build/tests/bench/tick_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/model/source_tree.h"
#include "app/report/csv_log_writer.h"
#include "app/run/rig_model.h"
#include "app/run/run_mcap.h"
#include "app/run/scenario_runner.h"
#include "app/run/session.h"
#include "app/run/tick_log.h"
#include "app/run/tick_sinks.h"
#include "app/scenario/scenario_loader.h"
#include "app/sim/mujoco_world.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

const std::shared_ptr<const RigModel>& BoxPress() {
  static const std::shared_ptr<const RigModel> model =
      RigModel::Build(LoadScenario(SourceTreeRoot() + "/scenarios/box_press.yaml"));
  return model;
}

std::string TempDir() {
  const fs::path dir = fs::temp_directory_path() / ("tick_bench_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir.string();
}

void CountTicks(benchmark::State& state, long ticks) {
  state.counters["per_tick"] =
      benchmark::Counter(static_cast<double>(ticks), benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

// the controls box_press gave the arm, one set per tick, and the state it started from
struct RecordedControls {
  std::vector<double> qpos0, qvel0, ctrl;  // ctrl: nu per tick
  long ticks{0};
};

class ControlRecorder final : public TickSink {
 public:
  ControlRecorder(const mjModel& m, const mjData& d, RecordedControls* out)
      : m_(m), d_(d), out_(out) {}
  void OnTick(const TickView& /*tick*/) override {
    out_->ctrl.insert(out_->ctrl.end(), d_.ctrl, d_.ctrl + m_.nu);
    ++out_->ticks;
  }

 private:
  const mjModel& m_;
  const mjData& d_;
  RecordedControls* out_;
};

const RecordedControls& BoxPressControls() {
  static const RecordedControls recorded = [] {
    RecordedControls r;
    Session session(BoxPress());
    const mjModel& m = session.world()->model();
    const mjData& d = session.world()->data();
    r.qpos0.assign(d.qpos, d.qpos + m.nq);
    r.qvel0.assign(d.qvel, d.qvel + m.nv);
    ControlRecorder recorder(m, d, &r);
    RunTicks(&session, {&recorder});
    return r;
  }();
  return recorded;
}

void BM_BareMjStep(benchmark::State& state) {
  const RecordedControls& recorded = BoxPressControls();
  const std::shared_ptr<const mjModel> model =
      state.range(0) == 0 ? BoxPress()->mj_model() : BoxPress()->visual_model();
  const mjModel& m = *model;
  mjData* d = mj_makeData(&m);
  const int nu = m.nu;
  for (auto _ : state) {
    state.PauseTiming();
    mj_resetData(&m, d);
    std::copy(recorded.qpos0.begin(), recorded.qpos0.end(), d->qpos);
    std::copy(recorded.qvel0.begin(), recorded.qvel0.end(), d->qvel);
    state.ResumeTiming();
    for (long k = 0; k < recorded.ticks; ++k) {
      std::copy(&recorded.ctrl[k * nu], &recorded.ctrl[(k + 1) * nu], d->ctrl);
      mj_step(&m, d);
    }
    benchmark::DoNotOptimize(d->qpos[0]);
  }
  mj_deleteData(d);
  state.SetLabel(state.range(0) == 0 ? "simulated scene" : "drawn scene");
  CountTicks(state, recorded.ticks);
}
BENCHMARK(BM_BareMjStep)
    ->DenseRange(0, 1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

const char* const kStages[] = {"session", "figures", "log_in_loop", "log", "mcap"};

void BM_Tick(benchmark::State& state) {
  const int stage = static_cast<int>(state.range(0));
  const std::shared_ptr<const RigModel>& model = BoxPress();
  const Scenario& scenario = model->scenario();
  const double hz = scenario.rates.haptic_hz;
  const std::string dir = TempDir();
  long ticks = 0;
  for (auto _ : state) {
    state.PauseTiming();
    // what WriteRun (app/run/scenario_runner.cc) makes for a run, in its order
    Session session(model);
    const TickLog tick_log(model->chain(), &session.pipeline().ik());
    ClockSink clock;
    MetricsSink metrics(hz, session.intention(), scenario.master.stale_after_s);
    InteractionSink interaction(model->pipeline_config(), hz);
    DeviceSink device(&session);
    std::unique_ptr<CsvLogWriter> log;
    std::unique_ptr<RunMcap> mcap;
    std::unique_ptr<LogSink> log_sink;
    std::vector<TickSink*> sinks;
    if (stage >= 1) sinks = {&clock, &metrics, &interaction, &device};
    if (stage >= 2) {
      log = std::make_unique<CsvLogWriter>(dir + "/log.csv", tick_log.columns());
      if (stage >= 3) log->WriteInBackground();
    }
    if (stage >= 4) {
      mcap = std::make_unique<RunMcap>(dir + "/run.mcap", model->chain(), tick_log.columns(),
                                       RunMcapConfig{});
      mcap->WriteInBackground();
    }
    if (log) {
      log_sink =
          std::make_unique<LogSink>(tick_log, log.get(), mcap.get(), scenario.rates.log_every);
      sinks.push_back(log_sink.get());
    }
    state.ResumeTiming();
    ticks = RunTicks(&session, sinks).ticks_run;
    // the writer threads' last chunks count
    if (mcap) mcap->Commit({});
    if (log) log->Commit();
  }
  fs::remove_all(dir);
  state.SetLabel(kStages[stage]);
  CountTicks(state, ticks);
}
BENCHMARK(BM_Tick)
    ->DenseRange(0, 4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace
}  // namespace teleop::app

BENCHMARK_MAIN();
