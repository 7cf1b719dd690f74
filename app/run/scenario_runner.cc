#include "app/run/scenario_runner.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/report/atomic_file.h"
#include "app/report/csv_log_writer.h"
#include "app/report/json_writer.h"
#include "app/report/plots.h"
#include "app/report/udp_telemetry.h"
#include "app/run/run_rig.h"
#include "app/run/seiko_metrics.h"
#include "app/run/tick_log.h"
#include "app/run/video_recording.h"
#include "app/scenario/scenario_loader.h"

namespace teleop::app {
namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kOutputs[] = {"log.csv", "summary.json", "scenario.resolved.yaml",
                                    "video.mp4"};

// a robot that can no longer read or move ends the run: it holds, and the error names what failed
[[noreturn]] void StopOnRobotFailure(RobotBackend* robot, const Status& status) {
  std::string what = robot->DescribeFailure();
  if (what.empty()) what = status.detail;
  robot->Deactivate();
  throw DeviceError(what);
}

// the figures of one run, without writing anything but the log (when given)
Figures Simulate(const Scenario& scenario, const SerialChain& chain, CsvLogWriter* log,
                 CsvLogWriter* trace, const std::string& video_path, UdpTelemetry* telemetry,
                 std::ostream* progress) {
  RunRig rig = MakeRunRig(scenario, chain);
  TeleopPipeline pipeline(MakePipelineConfig(scenario, rig.servo_stiffness_n_m_per_rad,
                                             rig.servo_damping_n_m_s_per_rad),
                          chain);
  const TickLog tick_log(chain, scenario.ik.solver == IkSolverKind::kSeiko);
  std::vector<double> row(tick_log.columns().size());

  const double dt = 1.0 / scenario.rates.haptic_hz;
  const long ticks = std::lround(scenario.duration_s * scenario.rates.haptic_hz);
  RunMetrics metrics(static_cast<std::size_t>(ticks));
  std::unique_ptr<SeikoMetrics> seiko_metrics;
  if (scenario.ik.solver == IkSolverKind::kSeiko) {
    seiko_metrics = std::make_unique<SeikoMetrics>(chain, scenario.ik.seiko.torque_limit_fraction,
                                                   scenario.rates.haptic_hz);
  }
  RobotState state;
  if (const Status s = rig.robot->Read(0.0, &state); s.code == StatusCode::kFailed) {
    StopOnRobotFailure(rig.robot.get(), s);
  }
  pipeline.Reset(0.0, state);

  // the video, if asked for: frames due in simulated time, the first one at t = 0
  std::unique_ptr<VideoRecording> video;
  const double last_frame_t = scenario.duration_s - 0.5 / scenario.render.fps;
  FrameDecorations decorations;
  decorations.show_target = true;
  decorations.show_contact = true;
  if (!video_path.empty()) {
    video = std::make_unique<VideoRecording>(rig.world.get(), scenario.render, video_path);
    decorations.p_target_B = decorations.p_contact_B = state.X_BE.translation();
    video->Update(0.0, decorations);
  }

  StylusSample sample;
  PipelineOutput out;
  const Clock::time_point start = Clock::now();
  Clock::time_point last_progress = start;
  for (long k = 0; k < ticks; ++k) {
    const double t = k * dt;
    rig.stylus->Read(t, &sample);
    if (const Status s = rig.robot->Read(t, &state); s.code == StatusCode::kFailed) {
      StopOnRobotFailure(rig.robot.get(), s);
    }
    const Clock::time_point before = Clock::now();
    pipeline.Step(t, sample, state, &out);
    metrics.AddStepTime(std::chrono::duration<double, std::micro>(Clock::now() - before).count());
    if (const Status s = rig.robot->Write(t, out.command); s.code == StatusCode::kFailed) {
      StopOnRobotFailure(rig.robot.get(), s);
    }
    rig.device->WriteForce(t, out.f_D);

    TickRecord record;
    record.t_s = t;
    record.p_target_B = out.X_BE_target.translation();
    record.p_ee_B = state.X_BE.translation();
    record.in_contact = state.in_contact;
    record.f_contact_B = state.f_contact_B;
    record.f_D = out.f_D;
    record.f_D_raw = out.f_D_raw;
    record.saturated = out.saturated;
    record.p_stylus_D = sample.p_DS;
    record.p_filtered_D = out.p_DS_filtered;
    if (rig.intention) {
      record.has_intended = true;
      record.p_intended_D = rig.intention->IntendedPosition(t);
    }
    metrics.Add(record);
    if (seiko_metrics) seiko_metrics->Add(out, state);
    if (trace != nullptr && sample.valid) {
      const double values[] = {
          sample.t_s,      sample.p_DS.x(),           sample.p_DS.y(),
          sample.p_DS.z(), sample.clutch ? 1.0 : 0.0, sample.button2 ? 1.0 : 0.0};
      trace->WriteRow(values, 6);
    }
    const bool log_due = log != nullptr && k % scenario.rates.log_every == 0;
    if (log_due || telemetry != nullptr) tick_log.Fill(sample, state, out, row.data());
    if (log_due) log->WriteRow(row.data(), row.size());
    if (telemetry != nullptr) telemetry->Send(row.data());
    rig.advance_to(t + dt);
    if (video && t + dt <= last_frame_t) {
      decorations.t_s = t + dt;
      decorations.p_target_B = out.X_BE_target.translation();
      decorations.p_contact_B = state.X_BE.translation();
      decorations.f_contact_B = state.f_contact_B;
      decorations.feedback_n = out.f_D.norm();
      video->Update(t + dt, decorations);
    }

    if (progress != nullptr && Clock::now() - last_progress > std::chrono::milliseconds(200)) {
      last_progress = Clock::now();
      const double wall = std::chrono::duration<double>(last_progress - start).count();
      const double rate = wall > 0 ? t / wall : 0.0;
      const double eta = rate > 0 ? (scenario.duration_s - t) / rate : 0.0;
      const int filled = static_cast<int>(20.0 * t / scenario.duration_s);
      char line[200];
      std::snprintf(
          line, sizeof(line), "\r[%s] [%-20.*s] %6.2f / %.2f s  %5.1fx real time  ETA %4.1f s ",
          scenario.name.c_str(), filled, "####################", t, scenario.duration_s, rate, eta);
      *progress << line << std::flush;
    }
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  if (progress != nullptr) *progress << "\r" << std::string(60, ' ') << "\r" << std::flush;

  Figures figures = {{"ticks", static_cast<double>(ticks)},
                     {"wall_s", wall_s},
                     {"real_time_factor", wall_s > 0 ? scenario.duration_s / wall_s : 0.0}};
  const Figures measured = metrics.Finish();
  figures.insert(figures.end(), measured.begin(), measured.end());
  if (seiko_metrics) {
    const Figures seiko = seiko_metrics->Finish();
    figures.insert(figures.end(), seiko.begin(), seiko.end());
  }
  if (video) {
    video->Finish();
    const double render_s = video->render_wall_s();
    figures.push_back({"render.frames", static_cast<double>(video->frames())});
    figures.push_back({"render.fps", render_s > 0 ? video->frames() / render_s : 0.0});
  }
  if (rig.device_figures) {
    const Figures device = rig.device_figures();
    figures.insert(figures.end(), device.begin(), device.end());
  }
  if (rig.pacer) figures.push_back({"pacer.overruns", static_cast<double>(rig.pacer->overruns())});
  return figures;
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

std::string SummaryJson(const Scenario& scenario, const RunResult& result) {
  JsonWriter json(2);
  json.BeginObject();
  json.Key("scenario").String(scenario.name);
  json.Key("duration_s").Number(scenario.duration_s);
  WriteFigures(result.figures, &json);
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
    json.Key("min").Number(e.expectation.min);
    json.Key("max").Number(e.expectation.max);
    json.Key("ok").Bool(e.ok);
    json.EndObject();
  }
  json.EndArray();
  json.EndObject();
  return json.str() + "\n";
}

}  // namespace

PipelineConfig MakePipelineConfig(const Scenario& s, const JointVector& servo_stiffness,
                                  const JointVector& servo_damping) {
  PipelineConfig c;
  c.filter_enabled = s.filter.enabled;
  c.filter = s.filter.params;
  c.mapping = s.mapping.params;
  c.anchor_at_start = s.mapping.anchor_at_start;
  c.ik.k_t_per_s = s.ik.k_t_per_s;
  c.ik.k_r_per_s = s.ik.k_r_per_s;
  c.ik.damping = s.ik.damping;
  c.ik.sigma_threshold = s.ik.sigma_threshold;
  c.ik.max_linear_m_per_s = s.ik.max_linear_m_per_s;
  c.ik.max_angular_rad_per_s = s.ik.max_angular_rad_per_s;
  c.ik_solver = s.ik.solver;
  c.seiko = s.ik.seiko;
  c.seiko.dt_s = 1.0 / s.rates.haptic_hz;
  c.seiko_contact = s.ik.seiko_contact;
  c.ik_feedback = s.ik.feedback;
  c.position_only = s.ik.position_only;
  c.gravity_compensation = s.ik.gravity_compensation;
  c.velocity_compensation = s.ik.velocity_compensation;
  c.command.command_hz = s.rates.command_hz;
  c.command.profile = s.command.profile;
  c.command.stale_after_s = s.command.stale_after_s;
  c.coupling = s.haptics.coupling;
  c.reference = s.haptics.reference;
  c.passivity_enabled = s.haptics.passivity_enabled;
  c.passivity = s.haptics.passivity;
  c.servo_stiffness_n_m_per_rad = servo_stiffness;
  c.servo_damping_n_m_s_per_rad = servo_damping;
  c.stale_after_s = s.master.stale_after_s;
  return c;
}

RunResult RunScenario(const Scenario& scenario, const RunOptions& options) {
  RunResult result;
  if (options.render && scenario.robot.backend == RobotBackendKind::kHardware) {
    throw ScenarioError("--render: rendering needs the simulation, and robot.backend is hardware");
  }
  const SerialChain chain = LoadUrdfChain(scenario.robot.urdf);
  const std::vector<std::string> columns = TickLog(chain, scenario.ik.solver == IkSolverKind::kSeiko).columns();
  result.out_dir =
      options.out_dir.empty() ? SourceTreeRoot() + "/renders/" + scenario.name : options.out_dir;
  // live telemetry: checked before anything is written
  std::unique_ptr<UdpTelemetry> telemetry;
  if (!options.telemetry_url.empty()) {
    try {
      telemetry =
          std::make_unique<UdpTelemetry>(options.telemetry_url, columns, options.telemetry_every);
    } catch (const std::invalid_argument& e) {
      throw ScenarioError(std::string("--telemetry: ") + e.what());
    }
  }
  std::unique_ptr<CsvLogWriter> log;
  if (options.write_outputs) {
    CreateDirectories(result.out_dir);
    for (const char* name : kOutputs) std::filesystem::remove(result.out_dir + "/" + name);
    for (const std::string& name : PlotFileNames()) {
      std::filesystem::remove(result.out_dir + "/plots/" + name);
    }
    log = std::make_unique<CsvLogWriter>(result.out_dir + "/log.csv", columns);
  }
  std::unique_ptr<CsvLogWriter> trace;
  if (!options.trace_path.empty()) {
    trace = std::make_unique<CsvLogWriter>(
        options.trace_path, std::vector<std::string>{"t", "x", "y", "z", "clutch", "button2"});
  }
  const bool render = options.render || scenario.render.enabled;
  const std::string video_path =
      render && options.write_outputs ? result.out_dir + "/video.mp4" : std::string();
  result.figures = Simulate(scenario, chain, log.get(), trace.get(), video_path, telemetry.get(),
                            options.progress);
  if (telemetry) {
    result.figures.push_back({"telemetry.sent", static_cast<double>(telemetry->sent())});
    result.figures.push_back({"telemetry.dropped", static_cast<double>(telemetry->dropped())});
  }

  // variants: the same scenario with some values changed, figures only
  for (const Variant& variant : scenario.variants) {
    std::vector<std::string> overrides = scenario.overrides;
    overrides.insert(overrides.end(), variant.set.begin(), variant.set.end());
    Scenario changed = LoadScenario(scenario.source_path, overrides);
    changed.variants.clear();
    result.variants.emplace_back(variant.name, Simulate(changed, LoadUrdfChain(changed.robot.urdf),
                                                        nullptr, nullptr, "", nullptr, nullptr));
  }

  for (const Expectation& e : scenario.expect) {
    const double value = FigureValue(result.figures, e.metric);
    const bool ok = std::isfinite(value) && value >= e.min && value <= e.max;
    result.expectations.push_back({e, value, ok});
    result.all_expectations_met = result.all_expectations_met && ok;
  }

  if (trace) trace->Commit();
  if (options.write_outputs) {
    log->Commit();
    WriteFileAtomically(result.out_dir + "/scenario.resolved.yaml", ResolvedYaml(scenario));
    WriteFileAtomically(result.out_dir + "/summary.json", SummaryJson(scenario, result));
    if (options.plots) {
      PlotSpec spec;
      spec.deadband_m = scenario.haptics.coupling.deadband_m;
      spec.max_force_n = scenario.haptics.coupling.max_force_n;
      spec.lower_rad = chain.lower_limits();
      spec.upper_rad = chain.upper_limits();
      WritePlots(result.out_dir + "/log.csv", result.out_dir + "/plots", spec);
    }
  }
  return result;
}

}  // namespace teleop::app
