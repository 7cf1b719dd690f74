#pragma once
/// The figures a run is judged by (summary.json), accumulated tick by tick as streaming
/// statistics: the memory used does not grow with the length of the run.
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
///              delayed by lag_s (what the filter leaves besides its lag). Streaming: a ring of the
///              last 250 ms of the intention and one sum of squares per candidate delay, summed
///              in tick order (the same values as over the stored run).
///   timing     tick_us_p50, tick_us_p99 (wall time of one pipeline step [µs]): from a histogram
///              of 1 %-wide logarithmic bins from 0.01 µs to 1 s; the figure is the geometric
///              centre of the bin holding the order statistic, within 0.5 % of it
///   input      stale_fraction: the fraction of ticks whose input was stale or invalid (the arm
///              held and the force was zero on them)
/// A figure that does not apply (no contact, no intention, no tick) is NaN: "not measured",
/// null in JSON.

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
  bool fresh{true};  ///< the pipeline's input was usable (PipelineOutput::fresh)
  Eigen::Vector3d p_stylus_D, p_filtered_D;
  bool has_intended{false};
  Eigen::Vector3d p_intended_D;
};

/// Dotted figure names and values, in a fixed order.
using Figures = std::vector<std::pair<std::string, double>>;

class RunMetrics {
 public:
  /// `haptic_hz` sizes the lag search's ring buffer (250 ms of ticks).
  explicit RunMetrics(double haptic_hz);

  /// Allocation-free.
  void Add(const TickRecord& tick);
  void AddStepTime(double step_us);

  /// The figures, named as FigureNames() and in its order.
  Figures Finish() const;
  static const std::vector<std::string>& FigureNames();

  long ticks() const { return n_; }
  long stale_ticks() const { return stale_; }

 private:
  // tracking and contact
  long n_{0};
  double track_ss_{0.0}, track_max_{0.0}, track_late_ss_{0.0};
  long track_late_n_{0};
  bool touched_{false};
  double first_contact_{0.0}, last_contact_{0.0}, contact_max_{0.0};
  long contact_ticks_{0};
  // feedback
  double f_max_{0.0}, free_ss_{0.0}, free_raw_ss_{0.0}, contact_sum_{0.0}, rise_{0.0};
  bool risen_{false};
  long free_n_{0}, saturated_{0};
  double final_f_{0.0};
  long stale_{0};
  // the filter against the intention
  bool intended_{false};
  double t_first_{0.0}, t_last_{0.0};
  double raw_ss_{0.0};
  std::vector<Eigen::Vector3d> recent_intended_;  // ring: intention of the last ticks
  std::vector<double> shift_ss_;  // Σ |filtered_i − intended_{i−s}|² per shift s
  // the step-time histogram
  std::vector<long> step_bins_;
  long steps_{0};
};

/// The value of `name` in `figures`; NaN if absent.
double FigureValue(const Figures& figures, const std::string& name);

}  // namespace teleop::app
