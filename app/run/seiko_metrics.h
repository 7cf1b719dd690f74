#pragma once
/// The SEIKO figures of a run (summary.json `seiko.*`), accumulated tick by tick:
///
///   max_residual_n_m        the largest equilibrium residual |g(q_d) − τ_d − J_pᵀ·R_c·λ| [N·m]
///   max_torque_ratio        max over ticks and joints of |τ_d| / τ_max (τ_max = the QP's limit)
///   max_effort_ratio        max of |measured joint torque| / the URDF effort limit
///   qp_failures             ticks on which the QP failed (the state was held)
///   contact_s               time in contact mode [s]
///   max_target_n            the largest target normal force of the operator [N]
///   steady_ticks            ticks in steady state: in contact, a target of at least 0.5 N that
///                           has stayed within 0.01 N over the last 0.5 s
///   steady_force_error_n    max |measured normal force − target| over the steady ticks [N]
///   steady_force_excess_n   max of that error minus the bar max(10 % of the target, 0.3 N);
///                           ≤ 0 means every steady tick is within the bar
/// Figures that do not apply (no steady tick) are NaN (null in JSON).

#include <deque>

#include "app/run/run_metrics.h"
#include "core/pipeline.h"

namespace teleop::app {

class SeikoMetrics {
 public:
  /// τ_max = torque_limit_fraction × the chain's effort limits.
  /// `effort_n_m`: the URDF effort limits (RobotTable::effort_n_m).
  SeikoMetrics(const JointVector& effort_n_m, double torque_limit_fraction, double haptic_hz);

  void Add(const PipelineOutput& out, const RobotState& robot);
  /// The figures, named as FigureNames() and in its order.
  Figures Finish() const;
  static const std::vector<std::string>& FigureNames();

 private:
  JointVector tau_max_, effort_;
  double dt_s_;
  std::size_t window_ticks_;
  std::deque<double> recent_targets_;  // the last window_ticks_ + 1 targets
  double max_residual_{0.0}, max_torque_ratio_{0.0}, max_effort_ratio_{0.0};
  long qp_failures_{0}, contact_ticks_{0}, steady_ticks_{0};
  double max_target_{0.0}, steady_error_{0.0}, steady_excess_{0.0};
};

}  // namespace teleop::app
