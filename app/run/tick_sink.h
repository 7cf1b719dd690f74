#pragma once
/// TickSink: what the tick loop (app/run/scenario_runner.cc) hands every tick to — the log, the
/// metrics, telemetry, the trace recorder, the video, the progress line, the device figures. A
/// sink declares the summary figures it can write (a static FigureNames(), gathered by
/// FigureCatalog() in app/run/figure_catalog.h, which is what `expect:` accepts) and, if it
/// writes the log, its columns.
///
/// Lifecycle: Start once with the state the pipeline was reset on; OnTick after each tick's
/// physics advance; Finish once after the last tick that ran (all ticks, or fewer when
/// interrupted). OnTick must not allocate on the hot path beyond what the sink's output needs.

#include <string>
#include <vector>

#include "app/run/run_metrics.h"
#include "core/io_types.h"
#include "core/pipeline_output.h"

namespace teleop::app {

/// One tick as the sinks see it: what the pipeline read and produced. `t_s` is the tick's time;
/// physics has already advanced to t_s + dt_s.
struct TickView {
  long index{0};
  double t_s{0.0};
  double dt_s{0.0};
  const StylusSample* sample{nullptr};
  const RobotState* robot{nullptr};
  const PipelineOutput* out{nullptr};
  double step_us{0.0};  ///< wall time of TeleopPipeline::Step [µs]
};

/// What a run reports besides its files: the figures (in sink order) and the warnings.
struct RunReport {
  Figures figures;
  std::vector<std::string> warnings;
  bool interrupted{false};
  long ticks_run{0};
};

class TickSink {
 public:
  virtual ~TickSink() = default;
  virtual void Start(const RobotState& /*robot*/) {}
  virtual void OnTick(const TickView& tick) = 0;
  /// Adds the sink's figures and warnings to *report.
  virtual void Finish(RunReport* /*report*/) {}
};

}  // namespace teleop::app
