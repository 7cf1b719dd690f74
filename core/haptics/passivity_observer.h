#pragma once
/// PassivityObserver: the time-domain passivity approach of Hannaford & Ryu ("Time-domain
/// passivity control of haptic interfaces", IEEE T-RA 18(1):1–10, 2002: the passivity observer and
/// the passivity controller) on one port, the haptic device. It watches the energy the operator
/// puts into the device and, while that energy is negative (the device has been generating energy),
/// adds just enough damping to dissipate the deficit.
///
/// F is the force the device applies to the hand and v the stylus velocity, both in D; the power
/// into the device from the operator is P = −F·v. With ΔT(n) = t(n) − t(n−1):
///   E_obs(n) = E_obs(n−1) + ΔT·(−F(n)·v(n)) + ΔT·α(n−1)·|v(n−1)|²          (observer)
///   α(n)     = min(−E_obs(n)/(ΔT·|v(n)|²), alpha_max)  if E_obs(n) < 0 and |v(n)| > v_eps, else 0
///   F(n)    ← F(n) − α(n)·v(n)                                             (controller)
/// then F is re-saturated at max_force_n (direction kept). The last term of the observer is the
/// energy the previous correction dissipated; when re-saturation shortened that correction, the
/// energy actually dissipated, ΔT·(−(F_out − F)·v), is used instead, so the observer always
/// integrates the force that was really sent. The incoming F is first capped at max_force_n too.
///
/// The first call has no ΔT: it only records the time (α = 0, energy 0); so does a tick after a
/// gap longer than max_gap_s. All calls are RT-safe.

#include <Eigen/Core>
#include <string>

#include "core/status.h"

namespace teleop {

struct PassivityObserverParams {
  /// Upper bound on the controller's damping α [N·s/m], (0, 1e4]. Tuning value, not a fact: at
  /// 1 kHz a stylus tip of 45 g apparent mass (Touch data sheet) tolerates far more; 10 N·s/m
  /// turns 0.1 m/s into 1 N.
  double alpha_max_ns_per_m{10.0};
  /// Below this stylus speed no damping is added (α would blow up) [m/s], [0, 1]. Near one
  /// encoder count per servo tick of the Touch (0.055 mm at 1 kHz ≈ 0.055 m/s is the raw
  /// quantum; filtered velocities resolve well below it).
  double v_eps_m_per_s{1e-3};
  /// The corrected force is capped at this norm [N], (0, 100]; default the Touch peak 3.3 N
  /// (its data sheet, as HapticDeviceSpec::max_force_n).
  double max_force_n{3.3};
  /// A stylus speed above this is a measurement fault: the tick is rejected [m/s], (0, 1e3].
  double max_speed_m_per_s{10.0};
  /// A longer interval between ticks (a paused loop) is not integrated: the tick restarts the
  /// observation like the first one, keeping the energy [s], (0, 3600].
  double max_gap_s{1.0};

  /// Empty if valid, otherwise the field that is wrong and the expected range.
  std::string Validate() const;
};

class PassivityObserver {
 public:
  /// Throws std::invalid_argument if params.Validate() is not empty.
  explicit PassivityObserver(const PassivityObserverParams& params = {});

  /// Observes the tick at t_s with stylus velocity v_D [m/s] and the force *f_D [N] about to be
  /// sent, and replaces *f_D by the corrected force. RT-safe: no allocation, no throw.
  /// Returns kOk; kLimited when α hit alpha_max or a force was capped at max_force_n;
  /// kStaleInput when the interval exceeded max_gap_s (force passed on, capped, uncorrected);
  /// kNonFiniteInput for NaN/inf in t_s, v_D or *f_D; kFailed when t_s does not increase, the speed
  /// exceeds max_speed_m_per_s, or f_D is null. On any rejection *f_D is zeroed and the observer
  /// state is left as it was.
  Status Apply(double t_s, const Eigen::Vector3d& v_D, Eigen::Vector3d* f_D) noexcept;

  /// Back to the initial state: zero energy, no previous tick.
  void Reset() noexcept;

  /// E_obs(n) of the last accepted tick, before its correction [J].
  double energy_j() const { return energy_j_; }
  /// E_obs(n) plus what the correction of tick n dissipated: the energy actually put into the
  /// device up to and including the last sent force [J].
  double corrected_energy_j() const { return corrected_energy_j_; }
  /// α(n) of the last accepted tick [N·s/m], in [0, alpha_max_ns_per_m].
  double alpha_ns_per_m() const { return alpha_ns_per_m_; }

  const PassivityObserverParams& params() const { return params_; }

 private:
  PassivityObserverParams params_;
  bool has_previous_{false};
  double t_previous_s_{0.0};
  double energy_j_{0.0};
  double corrected_energy_j_{0.0};
  double alpha_ns_per_m_{0.0};
};

}  // namespace teleop
