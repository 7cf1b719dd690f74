#include "app/run/scenario_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <thread>

#include "app/build_info.h"
#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/render/osmesa_context.h"
#include "app/report/atomic_file.h"
#include "app/report/csv_log_writer.h"
#include "app/report/html_report.h"
#include "app/report/json_writer.h"
#include "app/report/plots.h"
#include "app/report/udp_telemetry.h"
#include "app/run/output_estimate.h"
#include "app/run/realtime_priority.h"
#include "app/run/run_mcap.h"
#include "app/run/tick_log.h"
#include "app/run/tick_sinks.h"
#include "app/scenario/scenario_loader.h"
#include "app/viewer/viewer_window.h"

namespace teleop::app {
namespace {

using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

// a robot that can no longer read or move ends the run: it holds, and the error names what failed
[[noreturn]] void StopOnRobotFailure(RobotBackend* robot, const Status& status) {
  std::string what = robot->DescribeFailure();
  if (what.empty()) what = status.detail;
  robot->Deactivate();
  throw DeviceError(what);
}

// The folders a run creates for its outputs: if the run fails, those it created and left empty
// are removed again, so a failed run leaves no empty output folder behind.
class CreatedFolders {
 public:
  CreatedFolders() = default;
  CreatedFolders(const CreatedFolders&) = delete;
  CreatedFolders& operator=(const CreatedFolders&) = delete;
  ~CreatedFolders() {
    if (kept_) return;
    std::error_code error;
    for (auto it = created_.rbegin(); it != created_.rend(); ++it) {
      if (fs::is_empty(*it, error)) fs::remove(*it, error);
    }
  }
  // creates `dir` and its missing parents, remembering which were missing
  void Create(const std::string& dir) {
    std::vector<fs::path> missing;
    std::error_code error;
    for (fs::path p = fs::absolute(dir, error); !p.empty() && !fs::exists(p, error);
         p = p.parent_path()) {
      missing.push_back(p);
      if (p == p.parent_path()) break;
    }
    CreateDirectories(dir);
    created_.insert(created_.end(), missing.rbegin(), missing.rend());
  }
  void Keep() { kept_ = true; }

 private:
  std::vector<fs::path> created_;
  bool kept_{false};
};

// The files a run writes into its folder (scenario_runner.h), relative to it: an earlier run's
// are replaced by this run's or dropped; anything else in the folder is kept.
bool IsRunOutput(const std::string& relative) {
  static const std::vector<std::string> kFiles = [] {
    std::vector<std::string> files = {"scenario.resolved.yaml", "log.csv",   "run.mcap",
                                      "summary.json",           "video.mp4", ReportFileName()};
    for (const std::string& plot : PlotFileNames()) files.push_back("plots/" + plot);
    return files;
  }();
  const std::string partial = ".partial";  // what a writer killed outright left (AtomicFile)
  return std::find(kFiles.begin(), kFiles.end(), relative) != kFiles.end() ||
         (relative.size() > partial.size() &&
          relative.compare(relative.size() - partial.size(), partial.size(), partial) == 0);
}

// A run replaces its whole folder: refused (before anything is written) when that folder exists
// and holds things but none of a run's outputs, e.g. --out . or --out ~ by mistake.
void CheckIsRunFolder(const std::string& out_dir) {
  std::error_code error;
  if (!fs::is_directory(out_dir, error)) return;
  std::string other;
  for (fs::directory_iterator it(out_dir, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name == "plots" || IsRunOutput(name)) return;
    if (other.empty()) other = name;
  }
  if (other.empty()) return;
  throw ScenarioError(out_dir + ": not a run's folder (it holds " + other +
                      " and none of a run's outputs); a run replaces its whole folder when it "
                      "ends, so the output folder must be new, empty or an earlier run's");
}

// `message` with the staging folder's path replaced by the final folder's (`out_dir` as given)
std::string NamingFinalFolder(std::string message, const std::string& staging,
                              std::string out_dir) {
  while (out_dir.size() > 1 && out_dir.back() == '/') out_dir.pop_back();
  if (staging.empty()) return message;
  for (std::size_t at = message.find(staging); at != std::string::npos;
       at = message.find(staging, at + out_dir.size())) {
    message.replace(at, staging.size(), out_dir);
  }
  return message;
}

// the run's folder by default: renders/<scenario name> in the source tree
std::string OutDirOf(const Scenario& scenario, const RunOptions& options) {
  return options.out_dir.empty() ? SourceTreeRoot() + "/renders/" + scenario.name : options.out_dir;
}

// `path` inside the folder `dir` (both resolved): its path relative to `dir`, else ""
std::string RelativeInside(const std::string& path, const std::string& dir) {
  std::error_code error;
  const fs::path resolved = fs::weakly_canonical(fs::absolute(path, error), error);
  if (error) return "";
  const fs::path relative = resolved.lexically_relative(dir);
  if (relative.empty() || relative == "." || *relative.begin() == "..") return "";
  return relative.string();
}

// the text of a file the model has read already (the URDF, for /robot_description)
std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw ModelError(path + ": cannot read");
  return text;
}

// run.mcap's "teleop.summary" metadata: the figures as shortest round-trip text
McapMetadata SummaryMetadata(const Scenario& scenario, const RunResult& result) {
  McapMetadata summary = {{"scenario", scenario.name},
                          {"version", BuildVersion()},
                          {"interrupted", result.interrupted ? "true" : "false"}};
  for (const auto& [name, value] : result.figures) {
    std::string text;
    AppendNumber(value, &text);
    summary.emplace_back(name, std::move(text));
  }
  return summary;
}

// {"a.b": 1, "a.c": 2, "d": 3} → {"a": {"b": 1, "c": 2}, "d": 3}: consecutive figures share groups
void WriteFigures(const Figures& figures, JsonWriter* json) {
  std::string group;
  for (const auto& [name, value] : figures) {
    const std::size_t dot = name.find('.');
    const std::string g = dot == std::string::npos ? "" : name.substr(0, dot);
    if (g != group) {
      if (!group.empty()) json->EndObject();
      if (!g.empty()) json->Key(g).BeginObject();
      group = g;
    }
    json->Key(dot == std::string::npos ? name : name.substr(dot + 1)).Number(value);
  }
  if (!group.empty()) json->EndObject();
}

void Bound(double bound, JsonWriter* json) {
  if (HasBound(bound)) {
    json->Number(bound);
  } else {
    json->Null();
  }
}

std::string SummaryJson(const Scenario& scenario, const RunResult& result) {
  JsonWriter json(2);
  json.BeginObject();
  json.Key("scenario").String(scenario.name);
  json.Key("version").String(BuildVersion());
  json.Key("commit").String(BuildCommit());
  json.Key("duration_s").Number(scenario.duration_s);
  json.Key("interrupted").Bool(result.interrupted);
  WriteFigures(result.figures, &json);
  json.Key("warnings").BeginArray();
  for (const std::string& w : result.warnings) json.String(w);
  json.EndArray();
  json.Key("variants").BeginObject();
  for (const auto& [name, figures] : result.variants) {
    json.Key(name).BeginObject();
    WriteFigures(figures, &json);
    json.EndObject();
  }
  json.EndObject();
  json.Key("expectations").BeginArray();
  for (const ExpectationResult& e : result.expectations) {
    json.BeginObject();
    json.Key("name").String(e.expectation.metric);
    json.Key("value").Number(e.value);
    json.Key("min");
    Bound(e.expectation.min, &json);
    json.Key("max");
    Bound(e.expectation.max, &json);
    json.Key("ok").Bool(e.ok);
    if (!e.ok) json.Key("reason").String(e.reason);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  return json.str() + "\n";
}

ExpectationResult Judge(const Expectation& e, const Figures& figures) {
  const double value = FigureValue(figures, e.metric);
  if (!std::isfinite(value)) return {e, value, false, "not measured"};
  if (value < e.min) return {e, value, false, "below min"};
  if (value > e.max) return {e, value, false, "above max"};
  return {e, value, true, ""};
}

}  // namespace

RunReport RunFiguresOnly(Session* session, const std::vector<TickSink*>& extra_sinks) {
  const RigModel& model = session->model();
  const Scenario& s = model.scenario();
  ClockSink clock;
  MetricsSink metrics(s.rates.haptic_hz, session->intention(), s.master.stale_after_s);
  InteractionSink interaction(model.pipeline_config(), s.rates.haptic_hz);
  std::unique_ptr<SeikoSink> seiko;
  DeviceSink device(session);
  std::vector<TickSink*> sinks = {&clock, &metrics, &interaction};
  if (s.ik.solver == IkSolverKind::kSeiko) {
    seiko = std::make_unique<SeikoSink>(model.robot_table().effort_n_m,
                                        s.ik.seiko.torque_limit_fraction, s.rates.haptic_hz);
    sinks.push_back(seiko.get());
  }
  sinks.push_back(&device);
  sinks.insert(sinks.end(), extra_sinks.begin(), extra_sinks.end());
  return RunTicks(session, sinks);
}

namespace {

// A viewed run: the window was opened before anything was written; the loop runs in its own
// thread (the window must stay on this one) and never waits for it. The window closes when the
// loop ends; closing it first, or a signal, stops the loop at its next tick.
RunReport RunViewed(Session* session, const std::vector<TickSink*>& sinks, LiveView* live,
                    std::unique_ptr<ViewerWindow> window,
                    const std::atomic<int>* interrupts) {
  live->pacer = session->pacer();
  live->mouse = session->mouse();
  RunReport report;
  std::exception_ptr failure;
  std::thread loop([&] {
    try {
      report = RunTicks(session, sinks, interrupts, &live->stop_requested);
    } catch (...) {
      failure = std::current_exception();
    }
    live->loop_finished = true;
  });
  try {
    window->Run(interrupts);
  } catch (...) {
    // the window failed: the loop stops as if it had been closed
    live->stop_requested = true;
    if (live->pacer != nullptr) live->pacer->Release();
    loop.join();
    throw;
  }
  loop.join();
  window.reset();  // gone before the plots are drawn
  if (failure) std::rethrow_exception(failure);
  return report;
}

SessionPacing PacingOf(const RunOptions& options) {
  SessionPacing pacing;
  pacing.wall_clock = options.view || !std::isnan(options.speed);
  pacing.speed = std::isnan(options.speed) ? 1.0 : options.speed;
  return pacing;
}

// the viewer's window on `model`, checked before anything is written (ViewerError: exit 2)
std::unique_ptr<ViewerWindow> OpenViewer(const RigModel& model, const RunOptions& options,
                                         LiveView* live) {
  const Scenario& scenario = model.scenario();
  if (scenario.robot.backend == RobotBackendKind::kHardware) {
    throw ScenarioError("--view: the viewer shows the simulation, and robot.backend is hardware");
  }
  ViewerConfig config;
  config.title = "teleop: " + scenario.name;
  config.width = options.view_width;
  config.height = options.view_height;
  config.max_fps = options.view_max_fps;
  // the free camera of render: (a named camera is one Tab away), so the mouse orbits at once
  config.camera.azimuth_deg = scenario.render.azimuth_deg;
  config.camera.elevation_deg = scenario.render.elevation_deg;
  config.camera.distance_m = scenario.render.distance_m;
  config.camera.lookat_m = scenario.render.lookat_m;
  return std::make_unique<ViewerWindow>(*model.visual_model(), config, live);
}

}  // namespace

bool HasBound(double bound) { return std::isfinite(bound) && std::abs(bound) < 1e300; }

PlotSpec PlotSpecOf(const Scenario& scenario, const RigModel& model) {
  PlotSpec spec;
  spec.deadband_m = scenario.haptics.coupling.deadband_m;
  spec.max_force_n = scenario.haptics.coupling.max_force_n;
  spec.lower_rad = model.robot_table().lower_rad;
  spec.upper_rad = model.robot_table().upper_rad;
  return spec;
}

namespace {

// the ticks RunTicks runs unless it is stopped: a live run (duration_s: .inf) runs until then
long PlannedTicks(const Scenario& scenario) {
  return std::isfinite(scenario.duration_s)
             ? std::lround(scenario.duration_s * scenario.rates.haptic_hz)
             : std::numeric_limits<long>::max();
}

}  // namespace

std::optional<std::pair<double, double>> PlannedLogSpan(const Scenario& scenario) {
  const long ticks = PlannedTicks(scenario);
  if (!std::isfinite(scenario.duration_s) || ticks <= 0) return std::nullopt;
  // RunTicks's t of tick k is k * dt (0 for the first); LogSink logs the ticks whose k is a
  // multiple of log_every
  const double dt = 1.0 / scenario.rates.haptic_hz;
  const long every = scenario.rates.log_every;
  const long last = (ticks - 1) / every * every;
  return std::make_pair(0.0, last * dt);
}

RunReport RunTicks(Session* session, const std::vector<TickSink*>& sinks,
                   const std::atomic<int>* interrupts,
                   const std::atomic<bool>* stop_requested) {
  const Scenario& scenario = session->model().scenario();
  TeleopPipeline& pipeline = session->pipeline();
  RobotBackend& robot = session->robot();
  StylusSource& stylus = session->stylus();
  HapticDevice& device = session->device();
  const double dt = 1.0 / scenario.rates.haptic_hz;
  const long ticks = PlannedTicks(scenario);

  // a loop on the wall clock wakes on time even on a busy machine (app/run/realtime_priority.h)
  std::optional<RealtimePriority> priority;
  if (WallClockPacer* pacer = session->pacer(); pacer != nullptr && std::isfinite(pacer->speed())) {
    priority.emplace();
    pacer->set_realtime(priority->raised());
  }

  RobotState state;
  if (const Status s = robot.Read(0.0, &state); s.code == StatusCode::kFailed) {
    StopOnRobotFailure(&robot, s);
  }
  pipeline.Reset(0.0, state);
  for (TickSink* sink : sinks) sink->Start(state);

  StylusSample sample;
  PipelineOutput out;
  TickView view;
  view.dt_s = dt;
  view.sample = &sample;
  view.robot = &state;
  view.out = &out;
  long k = 0;
  for (; k < ticks; ++k) {
    if (interrupts != nullptr && *interrupts > 0) break;
    if (stop_requested != nullptr && stop_requested->load(std::memory_order_relaxed)) break;
    const double t = k * dt;
    stylus.Read(t, &sample);
    if (const Status s = robot.Read(t, &state); s.code == StatusCode::kFailed) {
      StopOnRobotFailure(&robot, s);
    }
    const Clock::time_point before = Clock::now();
    pipeline.Step(t, sample, state, &out);
    view.step_us = std::chrono::duration<double, std::micro>(Clock::now() - before).count();
    if (const Status s = robot.Write(t, out.command); s.code == StatusCode::kFailed) {
      StopOnRobotFailure(&robot, s);
    }
    device.WriteForce(t, out.f_D);
    session->AdvanceTo(t + dt);
    view.index = k;
    view.t_s = t;
    for (TickSink* sink : sinks) sink->OnTick(view);
  }

  RunReport report;
  report.ticks_run = k;
  report.interrupted = k < ticks;
  report.warnings = session->model().warnings();
  for (TickSink* sink : sinks) sink->Finish(&report);
  // the arm holds where it is, the stylus force goes to zero
  session->Stop(k * dt);
  return report;
}

namespace {

// RunScenario; *staging is set to the staging folder once it exists
RunResult WriteRun(const Scenario& scenario, const RunOptions& options, std::string* staging) {
  RunResult result;
  if (options.render && scenario.robot.backend == RobotBackendKind::kHardware) {
    throw ScenarioError("--render: rendering needs the simulation, and robot.backend is hardware");
  }
  if (options.view && options.render) {
    throw ScenarioError(
        "--view and --render: MuJoCo's renderer keeps one set of OpenGL function pointers per "
        "process (its glad loader), so the window (GLX) and the video (OSMesa) cannot both draw; "
        "record the video in a run without --view");
  }
  if (scenario.master.source == MasterSource::kMouse && !options.view) {
    throw ScenarioError("master.source: mouse: the stylus is moved in the viewer; run with --view");
  }
  // every file the run reads, read before anything is written
  const std::shared_ptr<const RigModel> model = RigModel::Build(scenario);
  const std::vector<std::string>& columns = model->log_columns();
  result.out_dir = OutDirOf(scenario, options);
  // what the run will write must fit (app/run/output_estimate.h): refused now, not after hours
  CheckOutputsFit(EstimateOutputs(scenario, options, columns.size()), result.out_dir,
                  FreeDiskBytes(result.out_dir), AvailableMemoryBytes());
  if (options.write_outputs) CheckIsRunFolder(result.out_dir);
  // live telemetry: checked before anything is written
  std::unique_ptr<UdpTelemetry> telemetry;
  if (!options.telemetry_url.empty()) {
    try {
      telemetry = std::make_unique<UdpTelemetry>(
          options.telemetry_url, TelemetrySink::Columns(columns), options.telemetry_every);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(std::string("--telemetry: ") + e.what());
    }
  }

  // the viewer: a display that refuses is bad input, found before anything is written
  std::unique_ptr<LiveView> live;
  std::unique_ptr<ViewerWindow> window;
  if (options.view) {
    live = std::make_unique<LiveView>();
    window = OpenViewer(*model, options, live.get());
  }

  const bool write_mcap = options.write_outputs && options.write_log && options.mcap;
  RunMcapConfig mcap_config;
  if (write_mcap) {
    mcap_config.robot_description = ReadText(scenario.robot.urdf);
    mcap_config.link_frames = UrdfChildLinks(mcap_config.robot_description, model->chain());
    mcap_config.writer.library = std::string("teleop ") + BuildVersion();
    mcap_config.writer.compression = options.mcap_compression;
  }

  // The outputs go to a staging folder beside the final one, swapped in whole at the end
  // (AtomicFolder): a run killed at any moment leaves the earlier complete folder or none, never
  // a mix of its files and the earlier run's.
  CreatedFolders folders;
  std::unique_ptr<AtomicFolder> folder;
  std::string dir;  // where this run writes: the staging folder
  if (options.write_outputs) {
    fs::path out = fs::absolute(result.out_dir).lexically_normal();
    if (out.filename().empty()) out = out.parent_path();
    folders.Create(out.parent_path().string());
    folder = std::make_unique<AtomicFolder>(result.out_dir, IsRunOutput);
    dir = *staging = folder->staging();
  }
  // the plots before the log, so destroyed after it: the log's thread shows them its rows until
  // the log is committed or destroyed
  std::unique_ptr<RunPlots> plots;
  std::unique_ptr<CsvLogWriter> log;
  std::unique_ptr<RunMcap> mcap;
  if (options.write_outputs && options.write_log) {
    log = std::make_unique<CsvLogWriter>(dir + "/log.csv", columns);
  }
  if (write_mcap) {
    mcap = std::make_unique<RunMcap>(dir + "/run.mcap", model->chain(), columns,
                                     std::move(mcap_config));
  }
  std::unique_ptr<CsvLogWriter> trace;
  if (!options.trace_path.empty()) {
    // a trace recorded into the run's folder is one of the folder's files, swapped in with them
    const std::string inside = folder ? RelativeInside(options.trace_path, folder->path()) : "";
    const std::string path = inside.empty() ? options.trace_path : dir + "/" + inside;
    const fs::path parent = fs::path(path).parent_path();
    if (!inside.empty()) {
      CreateDirectories(parent.string());
    } else if (!parent.empty()) {
      folders.Create(parent.string());
    }
    trace = std::make_unique<CsvLogWriter>(path, TraceSink::Columns());
  }

  // run.mcap's compression runs beside the loop, paced or not: a paced loop must not wait for
  // it, and an unpaced run ends sooner with it on another core (tests/bench/mcap_bench.sh)
  if (mcap) mcap->WriteInBackground();

  // the plots' gnuplots start now and load their libraries and fonts while the run goes on, and
  // the plots decimate the log's rows as the log's thread writes them
  if (log && options.plots && options.write_outputs) {
    plots = std::make_unique<RunPlots>(PlotSpecOf(scenario, *model));
    if (const auto span = PlannedLogSpan(scenario)) {
      log->ObserveRows(plots->ObserveRows(columns, span->first, span->second));
    }
  }

  // the run: one session, its sinks in summary order
  Session session(model, PacingOf(options));
  // the log's numbers are formatted and written beside the loop, paced or not: shortest
  // round-trip text costs a quarter of a tick's physics (tests/bench/tick_bench.cc), and a loop
  // on the wall clock must not wait for the disk
  if (log) log->WriteInBackground();
  if (trace && session.paced()) trace->WriteInBackground();
  const TickLog tick_log(model->chain(), &session.pipeline().ik());
  const double hz = scenario.rates.haptic_hz;
  ClockSink clock;
  MetricsSink metrics(hz, session.intention(), scenario.master.stale_after_s);
  InteractionSink interaction(model->pipeline_config(), hz);
  std::unique_ptr<SeikoSink> seiko;
  std::unique_ptr<VideoSink> video;
  DeviceSink device(&session);
  std::unique_ptr<TelemetrySink> telemetry_sink;
  std::unique_ptr<LogSink> log_sink;
  std::unique_ptr<TraceSink> trace_sink;
  std::unique_ptr<ProgressSink> progress;
  std::unique_ptr<ViewerSink> viewer;
  std::vector<TickSink*> sinks = {&clock, &metrics, &interaction};
  if (scenario.ik.solver == IkSolverKind::kSeiko) {
    seiko = std::make_unique<SeikoSink>(model->robot_table().effort_n_m,
                                        scenario.ik.seiko.torque_limit_fraction, hz);
    sinks.push_back(seiko.get());
  }
  // the window and the video cannot share the process's OpenGL (see --render above)
  const bool render = (options.render || scenario.render.enabled) && options.video && !options.view;
  if (render && options.write_outputs) {
    video = std::make_unique<VideoSink>(*session.world(), model->visual_model(), scenario.render,
                                        scenario.duration_s, dir + "/video.mp4",
                                        model->pipeline_config().mapping.R_BD);
    sinks.push_back(video.get());
  }
  sinks.push_back(&device);
  if (telemetry) {
    telemetry_sink = std::make_unique<TelemetrySink>(tick_log, telemetry.get());
    sinks.push_back(telemetry_sink.get());
  }
  if (log) {
    log_sink =
        std::make_unique<LogSink>(tick_log, log.get(), mcap.get(), scenario.rates.log_every);
    sinks.push_back(log_sink.get());
  }
  if (trace) {
    trace_sink = std::make_unique<TraceSink>(trace.get());
    sinks.push_back(trace_sink.get());
  }
  if (options.progress != nullptr) {
    progress = std::make_unique<ProgressSink>(options.progress, scenario.name, scenario.duration_s);
    sinks.push_back(progress.get());
  }
  if (window) {
    viewer = std::make_unique<ViewerSink>(live.get(), session.world(),
                                          model->pipeline_config().mapping.R_BD,
                                          session.device().spec().max_force_n);
    sinks.push_back(viewer.get());
  }
  RunReport report =
      window ? RunViewed(&session, sinks, live.get(), std::move(window), options.interrupts)
             : RunTicks(&session, sinks, options.interrupts);
  if (options.view && scenario.render.enabled && options.video) {
    report.warnings.push_back(
        "render.enabled: no video.mp4 with --view (the window and the video cannot share the "
        "process's OpenGL); record it in a run without --view");
  }
  result.figures = std::move(report.figures);
  result.warnings = std::move(report.warnings);
  result.interrupted = report.interrupted;
  const std::function<bool()> abandoning = [interrupts = options.interrupts] {
    return interrupts != nullptr && *interrupts > 1;
  };

  // the log is complete now (its thread has written and shown the plots every row): the plots
  // are drawn from here on, beside the variants, the video's end and the other files
  if (log) log->Commit();
  const bool plotting = plots && !abandoning();
  if (plotting) plots->Start(dir + "/log.csv", dir + "/plots");

  // variants: the same scenario with some values changed, figures only (not after an interrupt)
  if (!result.interrupted) {
    for (const Variant& variant : scenario.variants) {
      // loaded and checked with the main scenario (Variant::scenario); a hand-built one is loaded
      std::shared_ptr<const Scenario> changed = variant.scenario;
      if (!changed) {
        std::vector<std::string> overrides = scenario.overrides;
        overrides.insert(overrides.end(), variant.set.begin(), variant.set.end());
        Scenario loaded = LoadScenario(scenario.source_path, overrides);
        loaded.variants.clear();
        changed = std::make_shared<const Scenario>(std::move(loaded));
      }
      Session session(RigModel::Build(*changed));
      result.variants.emplace_back(variant.name, RunFiguresOnly(&session).figures);
    }
  }

  for (const Expectation& e : scenario.expect) {
    result.expectations.push_back(Judge(e, result.figures));
    result.all_expectations_met = result.all_expectations_met && result.expectations.back().ok;
  }

  // the video first: a failed encoding fails the run before anything is written after it (after
  // an interrupt it is dropped instead, and a second signal drops it unencoded)
  if (video) {
    if (result.interrupted) {
      try {
        video->Complete(abandoning());
      } catch (const std::exception&) {
        video->Complete(true);
      }
    } else {
      video->Complete(false);
    }
  }

  if (trace) trace->Commit();
  if (options.write_outputs) {
    // every other file complete in the staging folder (run.mcap first: its writes all happen
    // beside the loop, so a full disk is found here), then the folder swapped in whole: a failure
    // anywhere before the swap leaves the final folder as it was
    if (mcap) mcap->Commit(SummaryMetadata(scenario, result));
    WriteFileAtomically(dir + "/scenario.resolved.yaml", ResolvedYaml(scenario));
    WriteFileAtomically(dir + "/summary.json", SummaryJson(scenario, result));
    // the report last, of what is in the folder now (an interrupted run's too; a second signal
    // drops it as it drops the plots)
    if (options.report && !abandoning()) {
      RunReportSpec report;
      report.run_dir = dir;
      report.plot = PlotSpecOf(scenario, *model);
      WriteRunReport(report);
    }
    if (plotting) {
      try {
        plots->Finish(abandoning);
      } catch (const PlotsCancelled&) {
        // a second signal: no plots for this run, and no report
        plots.reset();
        std::error_code error;
        if (fs::is_empty(dir + "/plots", error)) fs::remove(dir + "/plots", error);
        fs::remove(dir + "/report.html", error);
      }
    }
    folder->Commit();
  }
  folders.Keep();
  return result;
}

}  // namespace

RunResult RunScenario(const Scenario& scenario, const RunOptions& options) {
  // the writers name the files they write, in the staging folder: the errors name them in the
  // final folder, where the user looks
  std::string staging;
  try {
    return WriteRun(scenario, options, &staging);
  } catch (const OutputError& e) {
    if (staging.empty()) throw;
    throw OutputError(NamingFinalFolder(e.what(), staging, OutDirOf(scenario, options)));
  } catch (const RenderError& e) {
    if (staging.empty()) throw;
    throw RenderError(NamingFinalFolder(e.what(), staging, OutDirOf(scenario, options)));
  }
}

namespace {

std::string Format(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

std::string FormatBound(double bound) { return HasBound(bound) ? Format(bound) : "null"; }

}  // namespace

std::string FailedExpectationsMessage(const RunResult& result) {
  std::string message;
  for (const ExpectationResult& e : result.expectations) {
    if (e.ok) continue;
    if (!message.empty()) message += "; ";
    message += e.expectation.metric + " = " +
               (std::isfinite(e.value) ? Format(e.value) : std::string("not measured"));
    if (e.reason == "below min") message += " (below min " + Format(e.expectation.min) + ")";
    if (e.reason == "above max") message += " (above max " + Format(e.expectation.max) + ")";
  }
  return message;
}

void PrintRunResult(const Scenario& scenario, const RunResult& result, std::ostream& out) {
  const double ticks = FigureValue(result.figures, "ticks");
  if (result.interrupted && !std::isfinite(scenario.duration_s)) {
    out << scenario.name << ": stopped after " << Format(ticks / scenario.rates.haptic_hz)
        << " s -> " << result.out_dir << "\n";
  } else if (result.interrupted) {
    out << scenario.name << ": interrupted after " << Format(ticks / scenario.rates.haptic_hz)
        << " of " << Format(scenario.duration_s) << " s -> " << result.out_dir << "\n";
  } else {
    out << scenario.name << ": " << Format(scenario.duration_s) << " s simulated at "
        << Format(FigureValue(result.figures, "real_time_factor")) << "x real time -> "
        << result.out_dir << "\n";
  }
  for (const std::string& w : result.warnings) out << "  warning: " << w << "\n";
  for (const ExpectationResult& e : result.expectations) {
    out << (e.ok ? "  ok    " : "  FAIL  ") << e.expectation.metric << " = "
        << (std::isfinite(e.value) ? Format(e.value) : "not measured") << "  (min "
        << FormatBound(e.expectation.min) << ", max " << FormatBound(e.expectation.max) << ")\n";
  }
}

}  // namespace teleop::app
