#pragma once
/// Runs a scenario headless in lock step and writes its outputs (DESIGN §6):
///   <out>/scenario.resolved.yaml   every value used
///   <out>/log.csv                  one row per logged tick (TickLog's columns)
///   <out>/summary.json             the figures, variants and expectations
///   <out>/video.mp4                with rendering: H.264 at render.fps of simulated time
///   <out>/plots/*.png              tracking, tracking error, forces, joints (unless plots off)
/// Each file is written under a temporary name and renamed when complete; outputs of an earlier
/// run in the same directory are removed first, so a failed run never leaves a file that looks
/// like its result.
///
/// One tick at haptic_hz: read the stylus, read the arm, TeleopPipeline::Step, write the command
/// to the arm, the force to the stylus, log, then advance physics by whole steps to the next tick.

#include <ostream>
#include <string>
#include <vector>

#include "app/run/run_metrics.h"
#include "app/scenario/scenario.h"
#include "core/pipeline.h"

namespace teleop::app {

struct RunOptions {
  std::string out_dir;       ///< default: <source tree>/renders/<scenario name>
  bool write_outputs{true};  ///< false: figures only (variants, benchmarks)
  bool render{false};        ///< also write video.mp4 (as render.enabled does)
  bool plots{true};          ///< draw plots/*.png from the log (gnuplot)
  /// udp://A.B.C.D:PORT: stream every telemetry_every-th tick's log row as a JSON datagram
  std::string telemetry_url;
  int telemetry_every{10};
  std::ostream* progress{nullptr};  ///< a terminal to draw a progress line on, or null
  /// If set, the stylus samples the pipeline read are written there as a recorded trace
  /// (t, x, y, z, clutch, button2), ready for master.source: recorded.
  std::string trace_path;
};

struct ExpectationResult {
  Expectation expectation;
  double value;
  bool ok;
};

struct RunResult {
  std::string out_dir;
  Figures figures;  ///< real_time_factor, wall_s, ticks and RunMetrics' figures
  std::vector<std::pair<std::string, Figures>> variants;
  std::vector<ExpectationResult> expectations;
  bool all_expectations_met{true};
};

/// The pipeline configuration a scenario asks for, with the servo model of the rig.
PipelineConfig MakePipelineConfig(const Scenario& scenario, const JointVector& servo_stiffness,
                                  const JointVector& servo_damping);

/// Runs `scenario` (and its variants). Throws ScenarioError, MujocoLoadError, TraceError,
/// DeviceError or OutputError; nothing looks complete in the output directory if it does.
/// With robot.backend hardware the loop is paced on the wall clock (real_time_factor ≈ 1) and
/// rendering is refused (ScenarioError: it needs the simulation). A robot Read or Write that
/// returns kFailed ends the run: the robot is deactivated (it holds) and a DeviceError names what
/// failed (RobotBackend::DescribeFailure, e.g. the port and the servo ID).
RunResult RunScenario(const Scenario& scenario, const RunOptions& options);

}  // namespace teleop::app
