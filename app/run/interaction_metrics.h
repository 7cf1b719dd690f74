#pragma once
/// The figures of the interaction between the operator, the coupling and the box, accumulated tick
/// by tick in O(1) memory (fixed rings of at most 250 ms of ticks, sized at construction; nothing
/// grows with the run). NaN for a figure that does not apply ("not measured", null in JSON).
///
/// haptics.energy_j
///     E(N) = Σₙ −f_D(n)·v_D(n)·dt: the energy the operator put into the device through the
///     coupling [J]. f_D is the force sent to the stylus (what the hand feels, after the passivity
///     controller when that is on), v_D the stylus velocity the pipeline uses
///     (PipelineOutput::v_DS_filtered), both in the device frame D. This is the passivity observer
///     E_obs of Hannaford & Ryu, "Time-domain passivity control of haptic interfaces", IEEE T-RA
///     18(1):1–10, 2002, with the convention of core/haptics/passivity_observer.h: F is the force
///     on the hand, so the power from the operator into the device is −F·v. Positive: the coupling
///     absorbed or stored energy (passive); negative: the device generated energy and delivered it
///     to the hand. Written ∫ f·v dt, f is the force the hand applies to the stylus,
///     −f_D. Equal to PassivityObserver::corrected_energy_j() over the same ticks when the first
///     tick sends no force (the observer has no interval for its first tick).
/// haptics.min_energy_j
///     min(0, minₙ E(n)), the most negative running value. A passive coupling keeps it at 0 (to
///     rounding); below 0 the device has, up to some tick, given the hand more energy than it took.
/// contact.force_oscillation_n
///     The RMS over the contact ticks of s(n) − s̄(n), s = |f_contact_B| (0 off contact) and s̄ its
///     centred moving average over 2h + 1 ticks, h = max(1, round(0.025·haptic_hz)) (51 ticks =
///     50 ms at 1 kHz). Centred, so a force rising or falling linearly leaves nothing (a trailing
///     average would leave slope × 25 ms); it needs only a ring of 2h + 1 ticks, read h ticks late.
///     Only ticks whose whole window lies within the run count (not the first and last h). A
///     contact that chatters or bounces in and out shows here; so does the step of a clean touch.
/// feedback.rendered_stiffness_n_per_m
///     The ordinary least-squares slope (with intercept) of |f_B| = force_scale·|f_D| [robot N]
///     against the penetration x = max(0, |p_actual_B − p_ref_B| − deadband_m) [robot m], p_ref
///     the coupling's reference (the mapped target with haptics.reference: raw, the expected arm
///     position with expected): what the coupling's spring acts on
///     (core/haptics/virtual_coupling.h), so K when only the spring shapes the force; damping, the
///     passivity controller and the ramp show as departures from K. Over the unsaturated rendering
///     contact ticks; NaN for fewer than 2 of them or a penetration whose standard deviation is
///     below 1 µm. Welford's update keeps the sums stable.
/// feedback.transparency
///     Σ|f_B| / Σ|f_contact_B| over the same ticks: the rendered force over the contact force
///     divided by the mapping's force scale (1 is transparent). A ratio of sums (the force-weighted
///     mean of the per-tick ratios), not a mean of ratios, which the first light touches, with a
///     contact force near 0, would dominate.
/// feedback.saturated_fraction
///     Saturated / all rendering contact ticks (PipelineOutput::saturated: the coupling capped
///     |f_D| at max_force_n): how much of the contact the two figures above leave out
///     (feedback.saturated_ticks counts saturation over the whole run).
/// feedback.force_lag_s
///     The lag L/haptic_hz, L in 0 … round(0.25·haptic_hz) ticks, maximising the normalised
///     cross-correlation of a = |f_contact_B| and b = |f_D| over all ticks:
///       r(L) = Σₙ a(n−L)·b(n) / √(Σₙ a(n−L)² · Σₙ b(n)²),  n from L to N−1,
///     the cosine of the overlapping parts (1 when b is a scaled copy of a delayed by L; a scale
///     does not change it, so a is not divided by the force scale). Streaming: a ring of the last
///     L_max + 1 values of a and one sum per lag; the normalisers are the totals minus the first L
///     values of b² (kept) and the last L of a² (in the ring). The smallest lag wins a tie; NaN
///     without contact or without rendered force.
/// "Rendering contact ticks": in contact, with usable input and the clutch released (on stale or
/// clutched ticks the coupling renders zero by design).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "app/run/run_metrics.h"

namespace teleop::app {

struct InteractionMetricsConfig {
  double haptic_hz{1000.0};  ///< sizes the rings (the 50 ms average, the 250 ms lag search)
  double force_scale{1.0};   ///< robot N per device N (the mapping's)
  double deadband_m{0.0};    ///< the coupling's deadband δ [m]
};

/// One tick as the interaction figures see it.
struct InteractionTick {
  double dt_s{0.0};  ///< the tick's length (the energy's dt) [s]
  bool in_contact{false};
  bool rendering{true};  ///< the coupling rendered: fresh input, clutch released
  bool saturated{false};
  Eigen::Vector3d f_contact_B{Eigen::Vector3d::Zero()};  ///< force on the robot from the box [N]
  Eigen::Vector3d f_D{Eigen::Vector3d::Zero()};          ///< force sent to the stylus [N]
  Eigen::Vector3d v_D{Eigen::Vector3d::Zero()};          ///< stylus velocity [m/s]
  Eigen::Vector3d p_actual_B{Eigen::Vector3d::Zero()};   ///< measured end effector [m]
  Eigen::Vector3d p_ref_B{Eigen::Vector3d::Zero()};      ///< the coupling's reference [m]
};

class InteractionMetrics {
 public:
  /// Throws std::invalid_argument for haptic_hz outside (0, 1e5], force_scale ≤ 0 or deadband < 0.
  explicit InteractionMetrics(const InteractionMetricsConfig& config);

  /// Allocation-free; a few hundred multiply-adds at 1 kHz (the lag search).
  void Add(const InteractionTick& tick);

  /// The figures, named as FigureNames() and in its order.
  Figures Finish() const;
  static const std::vector<std::string>& FigureNames();

 private:
  InteractionMetricsConfig config_;
  long n_{0};
  // energy
  double energy_j_{0.0}, min_energy_j_{0.0};
  // the oscillation: ring of |f_contact| and the contact flags, read h ticks late
  long half_{1};
  std::vector<double> window_force_;
  std::vector<char> window_contact_;
  double oscillation_ss_{0.0};
  long oscillation_n_{0};
  // stiffness and transparency (Welford), saturation
  long fit_n_{0};
  double mean_x_{0.0}, mean_y_{0.0}, m2_x_{0.0}, c_xy_{0.0};
  double rendered_sum_{0.0}, contact_sum_{0.0};
  long rendering_contact_{0}, saturated_contact_{0};
  // the lag search
  std::vector<double> recent_a_;  // ring: a of the last max_lag + 1 ticks
  std::vector<double> first_b2_;  // Σ b² of the first L ticks, L = 0 … max_lag
  std::vector<double> cross_;     // Σ a(n−L)·b(n) per lag L
  double total_a2_{0.0}, total_b2_{0.0};
  bool touched_{false};  // a was > 0 on some tick
  long last_a_{0};       // the last tick with a > 0
};

}  // namespace teleop::app
