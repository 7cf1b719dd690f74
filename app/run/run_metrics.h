#pragma once
/// The figures a run is judged by (summary.json, DESIGN §6), accumulated tick by tick.
///
///   tracking   target − measured end effector [m]: rmse_m, max_m, rmse_after_1s_m
///   contact    first_contact_s, max_force_n (|force on the robot from the box|), ticks
///   feedback   |f_D| [N]: max_force_n, free_space_rms_n (no contact now or in the last 0.5 s),
///              raw_free_space_rms_n (what the raw-target law would have sent there),
///              contact_mean_n, saturated_ticks, rise_after_contact_s (first contact to
///              |f_D| ≥ 0.5 N), final_n (at the last tick)
///   filter     with a synthetic intention: lag_s, the delay that best aligns the filtered stylus
///              with the intended trace (0–250 ms); raw_jitter_m, the RMS distance of the raw
///              stylus to the intention; filtered_jitter_m, that of the filtered stylus once
///              delayed by lag_s (what the filter leaves besides its lag)
///   timing     tick_us_p50, tick_us_p99 (wall time of one pipeline step [µs])
/// A figure that does not apply (no contact, no intention) is NaN and becomes null in JSON.

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace teleop::app {

struct TickRecord {
  double t_s{0.0};
  Eigen::Vector3d p_target_B, p_ee_B;
  bool in_contact{false};
  Eigen::Vector3d f_contact_B, f_D, f_D_raw;
  bool saturated{false};
  Eigen::Vector3d p_stylus_D, p_filtered_D;
  bool has_intended{false};
  Eigen::Vector3d p_intended_D;
};

/// Dotted figure names and values, in a fixed order.
using Figures = std::vector<std::pair<std::string, double>>;

class RunMetrics {
 public:
  /// `ticks` sizes the stored series (the filter lag needs the whole run).
  explicit RunMetrics(std::size_t ticks);

  void Add(const TickRecord& tick);
  void AddStepTime(double step_us) { step_us_.push_back(step_us); }

  /// The figures (every name of the file comment, tracking/contact/feedback/filter/timing).
  Figures Finish() const;

 private:
  std::vector<TickRecord> ticks_;
  std::vector<double> step_us_;
};

/// The value of `name` in `figures`; NaN if absent.
double FigureValue(const Figures& figures, const std::string& name);

}  // namespace teleop::app
