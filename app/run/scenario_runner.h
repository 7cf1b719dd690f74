#pragma once
/// Runs a scenario headless and writes its outputs:
///   <out>/scenario.resolved.yaml   every value used
///   <out>/log.csv                  one row per logged tick (TickLog's columns)
///   <out>/run.mcap                 the same rows as ROS 2 topics (app/run/run_mcap.h), with
///                                  the summary's figures in its "teleop.summary" metadata
///   <out>/summary.json             the figures, warnings, variants and expectations; with
///                                  "interrupted": true when a signal ended the run early
///   <out>/video.mp4                with rendering: H.264 at render.fps of simulated time
///   <out>/plots/*.png              tracking, tracking error, forces, joints (unless plots off)
///   <out>/report.html              the page of all of it (app/report/html_report.h), last
/// The folder is replaced whole (AtomicFolder, app/report/atomic_file.h): every file is written
/// into a staging folder beside <out> and, once all are complete, the staging folder is swapped
/// with <out> in one step, so a run that fails or is killed at any moment leaves <out> as the
/// earlier run's complete folder or this run's (never a mix, never a partial file under a final
/// name). What else <out> holds (not a run's output) is carried over; a non-empty <out> holding
/// none of a run's outputs is refused (ScenarioError) before anything is written. A run that fails
/// removes the parent folders it created.
///
/// The run: RigModel::Build (every file read), one Session over it, then the tick loop: read the
/// stylus, read the arm, TeleopPipeline::Step, write the command to the arm and the force to the
/// stylus, advance physics to the next tick, hand the tick to the sinks (app/run/tick_sinks.h).

#include <atomic>
#include <cmath>
#include <csignal>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "app/report/mcap_writer.h"
#include "app/report/plots.h"
#include "app/run/rig_model.h"
#include "app/run/run_metrics.h"
#include "app/run/session.h"
#include "app/run/tick_sink.h"
#include "app/scenario/scenario.h"

namespace teleop::app {

struct RunOptions {
  std::string out_dir;       ///< default: <source tree>/renders/<scenario name>
  bool write_outputs{true};  ///< false: figures only (variants, benchmarks)
  bool render{false};        ///< also write video.mp4 (as render.enabled does)
  /// false: no video.mp4 even with render.enabled (a study keeping summaries or logs only)
  bool video{true};
  bool write_log{true};  ///< false: no log.csv, and so no plots (a study keeping summaries)
  bool plots{true};      ///< draw plots/*.png from the log (gnuplot)
  bool report{true};     ///< write report.html (app/report/html_report.h), even without a log
  bool mcap{true};       ///< also write run.mcap beside log.csv (--no-mcap: not)
  McapCompression mcap_compression{McapCompression::kZstd};  ///< its chunks' compression
  /// udp://A.B.C.D:PORT: stream every telemetry_every-th tick's log row as a JSON datagram
  std::string telemetry_url;
  int telemetry_every{10};
  std::ostream* progress{nullptr};  ///< a terminal to draw a progress line on, or null
  /// If set, the stylus samples the pipeline read are written there as a recorded trace
  /// (t, x, y, z, clutch, button2), ready for master.source: recorded; parent folders are
  /// created.
  std::string trace_path;
  /// A signal count (app/run/interrupt.h), read once per tick: above 0 the run stops at the next
  /// tick and finishes as interrupted; at 2 or more the video and plots still to do are dropped.
  /// Null: not interruptible.
  const std::atomic<int>* interrupts{nullptr};
  /// A live window on the run (app/viewer/viewer_window.h): the tick loop runs in its own thread
  /// while the window draws on this one; closing it ends the run as a signal does. Simulation
  /// only; a scene the viewer cannot open (no display) is a ViewerError before anything is
  /// written.
  bool view{false};
  int view_width{960};  ///< the window's size [screen pixels] (--view-size)
  int view_height{540};
  double view_max_fps{60.0};  ///< the window's frame-rate cap (--view-fps)
  /// The pace of a simulated run on the wall clock (--speed), simulated s per wall s; +inf: as
  /// fast as it can. NaN: unpaced, or 1 with `view`. A live device always runs at 1.
  double speed{std::numeric_limits<double>::quiet_NaN()};
};

/// An absent bound of an expectation (the loader's ±1e300 default) is written and printed as
/// null.
bool HasBound(double bound);

struct ExpectationResult {
  Expectation expectation;
  double value;
  bool ok;
  /// Why it failed: "not measured" (the figure does not apply to this run), "below min",
  /// "above max"; empty when ok.
  std::string reason;
};

struct RunResult {
  std::string out_dir;
  Figures figures;  ///< the sinks' figures, in summary order
  std::vector<std::string> warnings;
  bool interrupted{false};
  std::vector<std::pair<std::string, Figures>> variants;
  std::vector<ExpectationResult> expectations;
  bool all_expectations_met{true};
};

/// Runs one session of `model` through the tick loop with `sinks` (in order) and returns what
/// they report: duration_s of ticks, or until stopped when it is infinite. A signal counted in
/// `interrupts` or `stop_requested` (the viewer's window closed) ends it at the next tick, as an
/// interrupted run. Throws DeviceError if the arm fails (it holds first).
RunReport RunTicks(Session* session, const std::vector<TickSink*>& sinks,
                   const std::atomic<int>* interrupts = nullptr,
                   const std::atomic<bool>* stop_requested = nullptr);

/// What a run's plots and report draw that its log does not hold: the coupling's deadband and
/// force limit, the arm's joint limits.
PlotSpec PlotSpecOf(const Scenario& scenario, const RigModel& model);

/// The t of the first and the last row a whole run of `scenario` logs (RunTicks's t of tick k is
/// k / haptic_hz; a row every log_every ticks from the first), bit for bit; none for a live run
/// (duration_s: .inf) or one of no tick. A run stopped early logs a shorter span.
std::optional<std::pair<double, double>> PlannedLogSpan(const Scenario& scenario);

/// One session's figures with nothing written (a variant's, a test's): RunTicks with the figure
/// sinks of every run (clock, metrics, interaction, SEIKO's when on, devices), then `extra_sinks`.
RunReport RunFiguresOnly(Session* session, const std::vector<TickSink*>& extra_sinks = {});

/// Runs `scenario` (and its variants). Throws ScenarioError, ModelError, MujocoLoadError,
/// TraceError, DeviceError, RenderError or OutputError; the output directory is then as it was.
/// Before anything is written, what the run will write must fit on the output folder's file
/// system and its plots in memory (app/run/output_estimate.h), else ScenarioError with the
/// estimate; a write that fails later (a full disk) is an OutputError or RenderError naming the
/// file.
/// With robot.backend hardware the loop is paced on the wall clock (real_time_factor ≈ 1) and
/// rendering is refused (ScenarioError: it needs the simulation). A robot Read or Write that
/// returns kFailed ends the run: the robot is deactivated (it holds) and a DeviceError names what
/// failed (RobotBackend::DescribeFailure, e.g. the port and the servo ID).
RunResult RunScenario(const Scenario& scenario, const RunOptions& options);

/// The expectations `result` failed, one clause each joined by "; ":
/// "feedback.max_force_n = 0 (below min 0.5); contact.first_contact_s = not measured".
std::string FailedExpectationsMessage(const RunResult& result);

/// What `teleop run` prints after a run: the headline, an interruption, the warnings and one line
/// per expectation ("not measured" for a figure that does not apply, null for an absent bound).
void PrintRunResult(const Scenario& scenario, const RunResult& result, std::ostream& out);

}  // namespace teleop::app
