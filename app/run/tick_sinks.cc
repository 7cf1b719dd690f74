#include "app/run/tick_sinks.h"

#include <cmath>
#include <cstdio>

#include "app/run/figure_catalog.h"
#include "app/run/wall_clock_pacer.h"
#include "app/scenario/yaml_fields.h"

namespace teleop::app {
namespace {

using Clock = std::chrono::steady_clock;

Figures Named(const std::vector<std::string>& names, std::initializer_list<double> values) {
  Figures figures;
  std::size_t i = 0;
  for (double v : values) figures.push_back({names[i++], v});
  return figures;
}

void Append(const Figures& figures, RunReport* report) { AddFigures(figures, &report->figures); }

InteractionMetricsConfig InteractionConfig(const PipelineConfig& config, double haptic_hz) {
  InteractionMetricsConfig c;
  c.haptic_hz = haptic_hz;
  c.force_scale = config.mapping.force_scale;
  c.deadband_m = config.coupling.deadband_m;
  return c;
}

std::string Format(const char* format, double a, double b = 0.0) {
  char text[160];
  std::snprintf(text, sizeof(text), format, a, b);
  return text;
}

}  // namespace

// ---- clock ---------------------------------------------------------------------------------

void ClockSink::Start(const RobotState& /*robot*/) { start_ = Clock::now(); }

void ClockSink::OnTick(const TickView& tick) {
  ++ticks_;
  simulated_s_ = tick.t_s + tick.dt_s;
}

void ClockSink::Finish(RunReport* report) {
  const double wall_s = std::chrono::duration<double>(Clock::now() - start_).count();
  Append(Named(FigureNames(),
               {static_cast<double>(ticks_), wall_s, wall_s > 0 ? simulated_s_ / wall_s : 0.0}),
         report);
}

// ---- metrics -------------------------------------------------------------------------------

MetricsSink::MetricsSink(double haptic_hz, const SyntheticTrace* intention, double stale_after_s)
    : metrics_(haptic_hz), intention_(intention), stale_after_s_(stale_after_s) {}

void MetricsSink::OnTick(const TickView& tick) {
  const PipelineOutput& out = *tick.out;
  const RobotState& state = *tick.robot;
  metrics_.AddStepTime(tick.step_us);
  TickRecord record;
  record.t_s = tick.t_s;
  record.p_target_B = out.X_BE_target.translation();
  record.p_ee_B = state.X_BE.translation();
  record.in_contact = state.in_contact;
  record.f_contact_B = state.f_contact_B;
  record.f_D = out.f_D;
  record.f_D_raw = out.f_D_raw;
  record.saturated = out.saturated;
  record.fresh = out.fresh;
  record.p_stylus_D = tick.sample->p_DS;
  record.p_filtered_D = out.p_DS_filtered;
  if (intention_ != nullptr) {
    record.has_intended = true;
    record.p_intended_D = intention_->IntendedPosition(tick.t_s);
  }
  metrics_.Add(record);
}

void MetricsSink::Finish(RunReport* report) {
  Append(metrics_.Finish(), report);
  const long ticks = metrics_.ticks();
  if (ticks > 0 && metrics_.stale_ticks() > kStaleWarningFraction * ticks) {
    report->warnings.push_back(
        Format("input: %.1f %% of the ticks were stale (no usable stylus sample younger than "
               "master.stale_after_s = %g s): the arm held and the force was zero on them",
               100.0 * metrics_.stale_ticks() / ticks, stale_after_s_));
  }
}

// ---- interaction ---------------------------------------------------------------------------

InteractionSink::InteractionSink(const PipelineConfig& config, double haptic_hz)
    : metrics_(InteractionConfig(config, haptic_hz)), reference_(config.reference) {}

void InteractionSink::OnTick(const TickView& tick) {
  const PipelineOutput& out = *tick.out;
  const RobotState& robot = *tick.robot;
  InteractionTick k;
  k.dt_s = tick.dt_s;
  k.in_contact = robot.in_contact;
  k.rendering = out.fresh && !tick.sample->clutch;
  k.saturated = out.saturated;
  k.f_contact_B = robot.f_contact_B;
  k.f_D = out.f_D;
  k.v_D = out.v_DS_filtered;
  k.p_actual_B = robot.X_BE.translation();
  // what the coupling's spring acts on (core/pipeline.cc, step 7)
  k.p_ref_B = reference_ == CouplingReference::kRaw ? Eigen::Vector3d(out.X_BE_target.translation())
                                                    : out.p_BE_expected;
  metrics_.Add(k);
}

void InteractionSink::Finish(RunReport* report) { Append(metrics_.Finish(), report); }

// ---- SEIKO ---------------------------------------------------------------------------------

SeikoSink::SeikoSink(const JointVector& effort_n_m, double torque_limit_fraction, double haptic_hz)
    : metrics_(effort_n_m, torque_limit_fraction, haptic_hz) {}

void SeikoSink::OnTick(const TickView& tick) { metrics_.Add(*tick.out, *tick.robot); }

void SeikoSink::Finish(RunReport* report) { Append(metrics_.Finish(), report); }

// ---- log, telemetry, trace -----------------------------------------------------------------

LogSink::LogSink(const TickLog& tick_log, CsvLogWriter* log, RunMcap* mcap, int log_every)
    : tick_log_(tick_log),
      log_(log),
      mcap_(mcap),
      log_every_(log_every),
      row_(tick_log.columns().size()) {}

void LogSink::OnTick(const TickView& tick) {
  if (tick.index % log_every_ != 0) return;
  tick_log_.Fill(*tick.sample, *tick.robot, *tick.out, row_.data());
  log_->WriteRow(row_.data(), row_.size());
  if (mcap_ != nullptr) mcap_->WriteRow(row_.data(), row_.size());
}

namespace {
bool Streamed(const std::string& column) {
  return column.rfind("qd/", 0) != 0 && column.rfind("effort/", 0) != 0;
}
}  // namespace

std::vector<std::string> TelemetrySink::Columns(const std::vector<std::string>& log_columns) {
  std::vector<std::string> columns;
  for (const std::string& c : log_columns) {
    if (Streamed(c)) columns.push_back(c);
  }
  return columns;
}

TelemetrySink::TelemetrySink(const TickLog& tick_log, UdpTelemetry* telemetry)
    : tick_log_(tick_log), telemetry_(telemetry), row_(tick_log.columns().size()) {
  for (std::size_t i = 0; i < tick_log.columns().size(); ++i) {
    if (Streamed(tick_log.columns()[i])) streamed_.push_back(i);
  }
  sent_.resize(streamed_.size());
}

void TelemetrySink::OnTick(const TickView& tick) {
  tick_log_.Fill(*tick.sample, *tick.robot, *tick.out, row_.data());
  for (std::size_t k = 0; k < streamed_.size(); ++k) sent_[k] = row_[streamed_[k]];
  telemetry_->Send(sent_.data());
}

void TelemetrySink::Finish(RunReport* report) {
  Append(Named(FigureNames(), {static_cast<double>(telemetry_->sent()),
                               static_cast<double>(telemetry_->dropped())}),
         report);
}

std::vector<std::string> TraceSink::Columns() { return {"t", "x", "y", "z", "clutch", "button2"}; }

void TraceSink::OnTick(const TickView& tick) {
  const StylusSample& s = *tick.sample;
  if (!s.valid) return;
  const double values[] = {s.t_s,      s.p_DS.x(),           s.p_DS.y(),
                           s.p_DS.z(), s.clutch ? 1.0 : 0.0, s.button2 ? 1.0 : 0.0};
  trace_->WriteRow(values, 6);
}

// ---- video ---------------------------------------------------------------------------------

VideoSink::VideoSink(const MujocoWorld& world, std::shared_ptr<const mjModel> drawn,
                     const RenderConfig& config, double duration_s, const std::string& path,
                     const Eigen::Matrix3d& R_BD)
    : video_(std::make_unique<VideoRecording>(world, std::move(drawn), config, path)),
      R_BD_(R_BD),
      last_frame_t_s_(duration_s - 0.5 / config.fps) {
  decorations_.show_target = true;
  decorations_.show_contact = true;
  decorations_.show_feedback = true;
}

void VideoSink::Start(const RobotState& robot) {
  // the first frame at t = 0
  decorations_.p_target_B = decorations_.p_contact_B = robot.X_BE.translation();
  video_->Update(0.0, decorations_);
}

void VideoSink::OnTick(const TickView& tick) {
  const double t = tick.t_s + tick.dt_s;
  if (t > last_frame_t_s_) return;
  decorations_.t_s = t;
  decorations_.p_target_B = tick.out->X_BE_target.translation();
  decorations_.p_contact_B = tick.robot->X_BE.translation();
  decorations_.f_contact_B = tick.robot->f_contact_B;
  decorations_.feedback_n = tick.out->f_D.norm();
  decorations_.f_feedback_B = R_BD_ * tick.out->f_D;
  video_->Update(t, decorations_);
}

void VideoSink::Finish(RunReport* report) {
  const double render_s = video_->render_wall_s();
  Append(Named(FigureNames(), {static_cast<double>(video_->frames()),
                               render_s > 0 ? video_->frames() / render_s : 0.0}),
         report);
}

void VideoSink::Complete(bool abandon) {
  if (abandon) {
    video_.reset();  // the encoder stops and removes its partial file
    return;
  }
  video_->Finish();
}

// ---- progress ------------------------------------------------------------------------------

ProgressSink::ProgressSink(std::ostream* terminal, const std::string& name, double duration_s)
    : terminal_(terminal), name_(name), duration_s_(duration_s) {}

void ProgressSink::Start(const RobotState& /*robot*/) { start_ = last_ = Clock::now(); }

void ProgressSink::OnTick(const TickView& tick) {
  const Clock::time_point now = Clock::now();
  if (now - last_ <= std::chrono::milliseconds(200)) return;
  last_ = now;
  const double t = tick.t_s;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double rate = wall > 0 ? t / wall : 0.0;
  char line[200];
  if (std::isfinite(duration_s_)) {
    const double eta = rate > 0 ? (duration_s_ - t) / rate : 0.0;
    const int filled = static_cast<int>(20.0 * t / duration_s_);
    std::snprintf(line, sizeof(line),
                  "\r[%s] [%-20.*s] %6.2f / %.2f s  %5.1fx real time  ETA %4.1f s ",
                  name_.c_str(), filled, "####################", t, duration_s_, rate, eta);
  } else {
    // a live run: no end to show
    std::snprintf(line, sizeof(line), "\r[%s] %8.2f s  %5.2fx real time  (Ctrl-C stops) ",
                  name_.c_str(), t, rate);
  }
  *terminal_ << line << std::flush;
}

void ProgressSink::Finish(RunReport* /*report*/) {
  *terminal_ << "\r" << std::string(60, ' ') << "\r" << std::flush;
}

// ---- live devices --------------------------------------------------------------------------

void DeviceSink::Finish(RunReport* report) {
  const Figures figures = session_->DeviceFigures();
  Append(figures, report);
  for (const std::string& warning : session_->DeviceWarnings()) report->warnings.push_back(warning);
  const double overruns = FigureValue(figures, "pacer.overruns");
  if (std::isfinite(overruns) && overruns > kOverrunWarningFraction * ticks_) {
    std::string warning = "pacer: " + Format("%.0f", overruns) + " of " +
                          Format("%.0f", static_cast<double>(ticks_)) +
                          " ticks more than 1 ms late";
    if (FigureValue(figures, "pacer.realtime") == 0.0) {
      warning +=
          "; the loop ran without real-time scheduling (grant rtprio, e.g. "
          "/etc/security/limits.conf: @realtime - rtprio 20, or run as root)";
    }
    report->warnings.push_back(warning);
  }
  const double received = FigureValue(figures, "udp.received");
  if (received == 0.0) {
    const UdpStylusConfig& udp = session_->model().scenario().master.udp;
    report->warnings.push_back("master.udp: no datagram arrived on " + udp.address + ":" +
                               std::to_string(udp.port) + " during the run");
  }
}

// ---- viewer --------------------------------------------------------------------------------

namespace {

void Copy3(const Eigen::Vector3d& from, double* to) {
  for (int i = 0; i < 3; ++i) to[i] = from[i];
}

// the real-time factor shown is that of the last half second of wall time
constexpr double kRealTimeWindowS = 0.5;

}  // namespace

ViewerSink::ViewerSink(LiveView* live, const MujocoWorld* world, const Eigen::Matrix3d& R_BD,
                       double max_force_n)
    : live_(live), world_(world), R_BD_(R_BD) {
  if (world->model().nq > ViewFrame::kMaxQpos) {
    throw ScenarioError("--view: the viewer draws at most " + std::to_string(ViewFrame::kMaxQpos) +
                      " generalised coordinates; the scene has " +
                      std::to_string(world->model().nq));
  }
  frame_.nq = world->model().nq;
  frame_.max_force_n = max_force_n;
}

void ViewerSink::CopyWorld() {
  const mjtNum* qpos = world_->data().qpos;
  std::copy(qpos, qpos + frame_.nq, frame_.qpos);
}

void ViewerSink::Start(const RobotState& robot) {
  start_ = window_start_ = Clock::now();
  CopyWorld();
  Copy3(robot.X_BE.translation(), frame_.p_ee_B);
  live_->frames.Publish(frame_);
}

void ViewerSink::OnTick(const TickView& tick) {
  const double t = tick.t_s + tick.dt_s;
  frame_.t_s = t;
  CopyWorld();
  frame_.has_target = true;
  Copy3(tick.out->X_BE_target.translation(), frame_.p_target_B);
  Copy3(tick.robot->X_BE.translation(), frame_.p_ee_B);
  Copy3(tick.robot->f_contact_B, frame_.f_contact_B);
  Copy3(R_BD_ * tick.out->f_D, frame_.f_feedback_B);
  frame_.feedback_n = tick.out->f_D.norm();
  frame_.clutch = tick.sample->clutch;
  if (const WallClockPacer* pacer = live_->pacer) frame_.overruns = pacer->overruns();
  const Clock::time_point now = Clock::now();
  const double window_s = std::chrono::duration<double>(now - window_start_).count();
  if (window_s >= kRealTimeWindowS) {
    frame_.real_time_factor = (t - window_start_t_s_) / window_s;
    window_start_ = now;
    window_start_t_s_ = t;
  }
  live_->frames.Publish(frame_);
}

void ViewerSink::Finish(RunReport* report) {
  const double wall_s = std::chrono::duration<double>(Clock::now() - start_).count();
  const double frames = static_cast<double>(live_->frames_drawn.load());
  const double paused_s = live_->pacer != nullptr ? live_->pacer->paused_s() : 0.0;
  Append(Named(FigureNames(), {frames, wall_s > 0 ? frames / wall_s : 0.0, paused_s}), report);
}

}  // namespace teleop::app
