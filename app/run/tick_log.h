#pragma once
/// The per-tick log: which columns log.csv has (DESIGN §6, SI units, '/'-grouped names that
/// PlotJuggler and spreadsheets read directly) and how one tick fills them. The only place that
/// knows the column order.
///
///   t, stylus/x|y|z, stylus_filtered/x|y|z, target/x|y|z, expected/x|y|z, ee/x|y|z,
///   q/<joint>, q_cmd/<joint>, contact/fx|fy|fz, contact/in, feedback/x|y|z, feedback_raw/x|y|z,
///   feedback/saturated, feedback/ramp, clutch, fresh, ik/sigma_min, status/<stage>
/// and, with the SEIKO solver,
///   seiko/q/<joint>, seiko/tau/<joint>, seiko/lambda/x|y|z (in the contact frame C),
///   seiko/target_n (the operator's), seiko/request_n (with the force loop), seiko/measured_n,
///   seiko/contact, seiko/depth_m, seiko/residual_n_m

#include <string>
#include <vector>

#include "core/io_types.h"
#include "core/kinematics/serial_chain.h"
#include "core/pipeline.h"

namespace teleop::app {

class TickLog {
 public:
  /// `seiko`: add the SEIKO columns.
  explicit TickLog(const SerialChain& chain, bool seiko = false);

  const std::vector<std::string>& columns() const { return columns_; }
  /// Fills `row` (columns().size() values) for one tick. Allocation-free.
  void Fill(const StylusSample& sample, const RobotState& robot, const PipelineOutput& out,
            double* row) const noexcept;

 private:
  std::vector<std::string> columns_;
  bool seiko_{false};
};

}  // namespace teleop::app
