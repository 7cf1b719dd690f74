#pragma once
/// The tick sinks of a run (app/run/tick_sink.h), each with the figures it can write:
///
///   ClockSink        ticks, wall_s, real_time_factor
///   MetricsSink      RunMetrics (tracking, contact, feedback, filter, timing, input); warns when
///                    more than 5 % of the ticks were stale
///   InteractionSink  InteractionMetrics (haptics.*, contact.force_oscillation_n and feedback's
///                    stiffness, transparency, saturation and lag): in every run
///   SeikoSink        SeikoMetrics (seiko.*)
///   LogSink          log.csv, one row every log_every ticks (TickLog's columns), and the same
///                    rows as ROS 2 topics in run.mcap (app/run/run_mcap.h); no figures
///   TelemetrySink    the log row as a UDP datagram (telemetry.sent, telemetry.dropped)
///   TraceSink        the stylus samples as a recorded trace; no figures
///   VideoSink        video.mp4 (render.frames, render.fps); encoded by Complete()
///   ProgressSink     a progress line on a terminal; no figures
///   DeviceSink       the live devices' figures (Session::DeviceFigureNames) and the input that
///                    never arrived (a UDP stylus with no sender), a servo restarted mid-run and
///                    recovered (Session::DeviceWarnings); warns when more than
///                    kOverrunWarningFraction of a paced run's ticks were late
///   ViewerSink       the tick as a ViewFrame for the viewer window (viewer.frames, viewer.fps,
///                    viewer.paused_s)
///
/// Every sink's figures join their group (AddFigures, app/run/figure_catalog.h): a figure of a
/// group an earlier sink began goes after that group's last figure, so each group is written once.

#include <chrono>
#include <csignal>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "app/report/csv_log_writer.h"
#include "app/report/udp_telemetry.h"
#include "app/run/interaction_metrics.h"
#include "app/run/run_mcap.h"
#include "app/run/seiko_metrics.h"
#include "app/run/session.h"
#include "app/run/tick_log.h"
#include "app/run/tick_sink.h"
#include "app/run/video_recording.h"
#include "app/viewer/live_view.h"

namespace teleop::app {

/// A run with more stale ticks than this says so (summary warnings, the screen).
inline constexpr double kStaleWarningFraction = 0.05;
/// A paced run with more ticks than this more than 1 ms late says so.
inline constexpr double kOverrunWarningFraction = 0.001;

class ClockSink final : public TickSink {
 public:
  void Start(const RobotState& robot) override;
  void OnTick(const TickView& tick) override;
  void Finish(RunReport* report) override;
  static const std::vector<std::string>& FigureNames();

 private:
  std::chrono::steady_clock::time_point start_;
  long ticks_{0};
  double simulated_s_{0.0};
};

class MetricsSink final : public TickSink {
 public:
  /// `intention`: the synthetic intention for the filter figures, or null. `stale_after_s` names
  /// the limit in the warning.
  MetricsSink(double haptic_hz, const SyntheticTrace* intention, double stale_after_s);
  void OnTick(const TickView& tick) override;
  void Finish(RunReport* report) override;
  static const std::vector<std::string>& FigureNames() { return RunMetrics::FigureNames(); }

 private:
  RunMetrics metrics_;
  const SyntheticTrace* intention_;
  double stale_after_s_;
};

class InteractionSink final : public TickSink {
 public:
  /// The coupling's reference, deadband and force scale from `config`; rings sized for haptic_hz.
  InteractionSink(const PipelineConfig& config, double haptic_hz);
  void OnTick(const TickView& tick) override;
  void Finish(RunReport* report) override;
  static const std::vector<std::string>& FigureNames() { return InteractionMetrics::FigureNames(); }

 private:
  InteractionMetrics metrics_;
  CouplingReference reference_;
};

class SeikoSink final : public TickSink {
 public:
  SeikoSink(const JointVector& effort_n_m, double torque_limit_fraction, double haptic_hz);
  void OnTick(const TickView& tick) override;
  void Finish(RunReport* report) override;
  static const std::vector<std::string>& FigureNames() { return SeikoMetrics::FigureNames(); }

 private:
  SeikoMetrics metrics_;
};

class LogSink final : public TickSink {
 public:
  /// Each logged row is filled once and goes to `log` and, if not null, to `mcap`; both must
  /// outlive the sink and have `tick_log`'s columns.
  LogSink(const TickLog& tick_log, CsvLogWriter* log, RunMcap* mcap, int log_every);
  void OnTick(const TickView& tick) override;

 private:
  const TickLog& tick_log_;
  CsvLogWriter* log_;
  RunMcap* mcap_;
  int log_every_;
  std::vector<double> row_;
};

class TelemetrySink final : public TickSink {
 public:
  /// The log's columns it streams: all but qd/<joint> and effort/<joint> (they are in run.mcap's
  /// /joint_states), so a row of the longest numbers stays within a 2 kB datagram.
  static std::vector<std::string> Columns(const std::vector<std::string>& log_columns);
  /// `telemetry`'s columns must be Columns(tick_log.columns()).
  TelemetrySink(const TickLog& tick_log, UdpTelemetry* telemetry);
  void OnTick(const TickView& tick) override;
  void Finish(RunReport* report) override;
  static const std::vector<std::string>& FigureNames();

 private:
  const TickLog& tick_log_;
  UdpTelemetry* telemetry_;
  std::vector<double> row_, sent_;
  std::vector<std::size_t> streamed_;  // the log columns streamed, in order
};

class TraceSink final : public TickSink {
 public:
  /// Columns t, x, y, z, clutch, button2 (RecordedTrace reads them back).
  static std::vector<std::string> Columns();
  explicit TraceSink(CsvLogWriter* trace) : trace_(trace) {}
  void OnTick(const TickView& tick) override;

 private:
  CsvLogWriter* trace_;
};

class VideoSink final : public TickSink {
 public:
  /// Sets up the recording of `world`, drawn as `drawn` (VideoRecording), into `path`; `R_BD`
  /// turns the stylus force into robot axes for its arrow. Throws RenderError.
  VideoSink(const MujocoWorld& world, std::shared_ptr<const mjModel> drawn,
            const RenderConfig& config, double duration_s, const std::string& path,
            const Eigen::Matrix3d& R_BD);
  void Start(const RobotState& robot) override;
  void OnTick(const TickView& tick) override;
  /// The figures; the file is completed by Complete().
  void Finish(RunReport* report) override;
  /// Encodes the rest and moves video.mp4 into place; `abandon`: drop it instead (no file).
  /// Throws RenderError.
  void Complete(bool abandon);
  static const std::vector<std::string>& FigureNames();

 private:
  std::unique_ptr<VideoRecording> video_;
  Eigen::Matrix3d R_BD_;
  double last_frame_t_s_;
  FrameDecorations decorations_;
};

class ProgressSink final : public TickSink {
 public:
  ProgressSink(std::ostream* terminal, const std::string& name, double duration_s);
  void Start(const RobotState& robot) override;
  void OnTick(const TickView& tick) override;
  void Finish(RunReport* report) override;

 private:
  std::ostream* terminal_;
  std::string name_;
  double duration_s_;
  std::chrono::steady_clock::time_point start_, last_;
};

class DeviceSink final : public TickSink {
 public:
  explicit DeviceSink(const Session* session) : session_(session) {}
  void OnTick(const TickView& /*tick*/) override { ++ticks_; }
  void Finish(RunReport* report) override;
  static const std::vector<std::string>& FigureNames() { return Session::DeviceFigureNames(); }

 private:
  const Session* session_;
  long ticks_{0};
};

class ViewerSink final : public TickSink {
 public:
  /// Publishes every tick of `world` (the session's) to `live`, whose pacer, if any, gives the
  /// pause, pace and overruns. `R_BD`: the mapping's rotation, for the stylus force in robot
  /// axes; `max_force_n`: the device's limit. `live` and `world` must outlive the sink.
  ViewerSink(LiveView* live, const MujocoWorld* world, const Eigen::Matrix3d& R_BD,
             double max_force_n);
  void Start(const RobotState& robot) override;
  void OnTick(const TickView& tick) override;
  void Finish(RunReport* report) override;
  static const std::vector<std::string>& FigureNames();

 private:
  void CopyWorld();

  LiveView* live_;
  const MujocoWorld* world_;
  Eigen::Matrix3d R_BD_;
  ViewFrame frame_;
  std::chrono::steady_clock::time_point start_, window_start_;
  double window_start_t_s_{0.0};
};

}  // namespace teleop::app
