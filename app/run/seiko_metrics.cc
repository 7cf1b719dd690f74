#include "app/run/seiko_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace teleop::app {
namespace {

constexpr double kSteadyMinTarget_n = 0.5;
constexpr double kSteadyBand_n = 0.01;
constexpr double kSteadyWindow_s = 0.5;

}  // namespace

SeikoMetrics::SeikoMetrics(const JointVector& effort_n_m, double torque_limit_fraction,
                           double haptic_hz)
    : tau_max_(torque_limit_fraction * effort_n_m),
      effort_(effort_n_m),
      dt_s_(1.0 / haptic_hz),
      window_ticks_(static_cast<std::size_t>(std::lround(kSteadyWindow_s * haptic_hz))) {}

void SeikoMetrics::Add(const PipelineOutput& out, const RobotState& robot) {
  max_residual_ = std::max(max_residual_, out.seiko.equilibrium_residual_n_m);
  max_torque_ratio_ =
      std::max(max_torque_ratio_, (out.seiko.tau_d.array().abs() / tau_max_.array()).maxCoeff());
  if (robot.valid) {
    max_effort_ratio_ =
        std::max(max_effort_ratio_, (robot.effort.array().abs() / effort_.array()).maxCoeff());
  }
  if (out.ik_status.code == StatusCode::kFailed) ++qp_failures_;
  if (out.seiko_contact.enabled) ++contact_ticks_;
  const double target = out.seiko_target_n;
  max_target_ = std::max(max_target_, target);

  // steady state: the target has held still for the whole window
  recent_targets_.push_back(target);
  if (recent_targets_.size() > window_ticks_ + 1) recent_targets_.pop_front();
  if (!out.seiko_contact.enabled || target < kSteadyMinTarget_n ||
      recent_targets_.size() <= window_ticks_) {
    return;
  }
  const auto [lo, hi] = std::minmax_element(recent_targets_.begin(), recent_targets_.end());
  if (*hi - *lo > kSteadyBand_n) return;
  ++steady_ticks_;
  const double error = std::abs(out.seiko_measured_n - target);
  steady_error_ = std::max(steady_error_, error);
  const double excess = error - std::max(0.1 * target, 0.3);
  steady_excess_ = steady_ticks_ == 1 ? excess : std::max(steady_excess_, excess);
}

const std::vector<std::string>& SeikoMetrics::FigureNames() {
  static const std::vector<std::string> names = {"seiko.max_residual_n_m",
                                                 "seiko.max_torque_ratio",
                                                 "seiko.max_effort_ratio",
                                                 "seiko.qp_failures",
                                                 "seiko.contact_s",
                                                 "seiko.max_target_n",
                                                 "seiko.steady_ticks",
                                                 "seiko.steady_force_error_n",
                                                 "seiko.steady_force_excess_n"};
  return names;
}

Figures SeikoMetrics::Finish() const {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const bool steady = steady_ticks_ > 0;
  const double values[] = {max_residual_,
                           max_torque_ratio_,
                           max_effort_ratio_,
                           static_cast<double>(qp_failures_),
                           contact_ticks_ * dt_s_,
                           max_target_,
                           static_cast<double>(steady_ticks_),
                           steady ? steady_error_ : nan,
                           steady ? steady_excess_ : nan};
  const std::vector<std::string>& names = FigureNames();
  Figures figures;
  for (std::size_t i = 0; i < names.size(); ++i) figures.push_back({names[i], values[i]});
  return figures;
}

}  // namespace teleop::app
