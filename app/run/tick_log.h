#pragma once
/// The per-tick log: which columns log.csv has (README.md, "log.csv"; SI units, '/'-grouped names
/// that PlotJuggler and spreadsheets read directly) and how one tick fills them. The only place
/// that knows the column order.
///
///   t, stylus/x|y|z, stylus_filtered/x|y|z, target/x|y|z, expected/x|y|z, ee/x|y|z,
///   q/<joint>, q_cmd/<joint>, qd/<joint>, effort/<joint>, contact/fx|fy|fz, contact/in, feedback/x|y|z, feedback_raw/x|y|z,
///   feedback/saturated, feedback/ramp, clutch, fresh, ik/sigma_min, status/<stage>
/// and then the columns the pipeline's IK stage declares (PipelineIk::LogColumns; with the SEIKO
/// solver seiko/q/<joint>, seiko/tau/<joint>, seiko/lambda/x|y|z, seiko/target_n, ...).

#include <string>
#include <vector>

#include "core/io_types.h"
#include "core/kinematics/serial_chain.h"
#include "core/pipeline.h"

namespace teleop::app {

class TickLog {
 public:
  /// `ik`: the pipeline's IK stage, whose columns follow (it must outlive the log); null: none.
  explicit TickLog(const SerialChain& chain, const PipelineIk* ik = nullptr);

  const std::vector<std::string>& columns() const { return columns_; }
  /// Fills `row` (columns().size() values) for one tick. Allocation-free.
  void Fill(const StylusSample& sample, const RobotState& robot, const PipelineOutput& out,
            double* row) const noexcept;

 private:
  std::vector<std::string> columns_;
  const PipelineIk* ik_{nullptr};
};

}  // namespace teleop::app
