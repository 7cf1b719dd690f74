#pragma once
/// SeikoContactSwitch: when the teleoperated SEIKO presses, and how hard (the contact switching and
/// "push mode" of Rouxel, Ivaldi & Mouret, IEEE RA-L 2024, supplementary §E, and of
/// SEIKOWrapper.cpp in hucebot/seiko_controller_code, for one point contact of the end effector).
///
///   free ──(measured contact force ≥ onset_force_n)──▶ contact
///   contact ──(the mapped target ≥ release_margin_m above the surface)──▶ free
///   re-armed only once the measured force has fallen below onset_force_n / 2
///
/// At the onset the contact frame C is fixed in the world: its normal n is the direction of the
/// measured force on the robot (from the box toward the robot) and the contact point p* is the
/// measured end effector. In contact the operator's push becomes the target normal force,
///
///   d  = n·(p* − p_BE_target)                  how far the target lies beyond the surface [m]
///   f* = clamp(k_push·(d − δ_push), 0, f_max)  [N]
///
/// so with k_push and δ_push equal to the coupling's stiffness and deadband, the force SEIKO asks
/// of the arm is the force the raw coupling renders to the operator.
///
/// The servos realise SEIKO's force only as well as the model of their stiffness and of the
/// contact allows (a soft contact gives way, the arm settles). An integral loop on the measured
/// normal force closes that gap, as the SEIKO controller's force feedback does (RA-L 2024,
/// eq. 10): while f* > 0, c ← clamp(c + k_i·(f* − f_measured)·dt, ±c_max), and SEIKO is asked for
/// f* + c (never below 0); c restarts at 0 with each contact and whenever f* is 0. The loop
/// integrates only while SEIKO's own force λ_z has caught up with what it is asked for (within
/// 0.1 N): while λ_z is still rate-limited the measured force lags for that reason alone, and
/// integrating it would wind up. SEIKO's torque
/// limits and friction pyramid still bound whatever it is asked for. Leaving the contact,
/// SeikoIk releases the remaining force at its rate limit. The contact point sticks (friction is
/// SeikoIk's pyramid); sliding along the surface is not modelled.
///
/// Update() is noexcept and allocation-free; non-finite measurements never enable a contact.

#include <string>

#include "core/ik/seiko_ik.h"
#include "core/io_types.h"

namespace teleop {

struct SeikoContactSwitchParams {
  double onset_force_n{0.5};             ///< measured |f| that starts a contact [N]
  double push_stiffness_n_per_m{400.0};  ///< k_push [N/m]
  double push_deadband_m{0.003};         ///< δ_push [m]
  double max_target_force_n{20.0};       ///< f_max [N]
  double release_margin_m{0.002};        ///< target this far above the surface ends it [m]
  double force_gain_per_s{2.0};          ///< k_i of the force loop [1/s] (0 = open loop)
  double max_force_correction_n{2.0};    ///< c_max [N]
  std::string Validate() const;
};

class SeikoContactSwitch {
 public:
  /// Throws std::invalid_argument if params.Validate() is not empty.
  explicit SeikoContactSwitch(const SeikoContactSwitchParams& params);

  void Reset() noexcept;

  /// One tick of dt_s [s] from the measured arm and the mapped target; fills the request for
  /// SeikoIk (its target_normal_force_n includes the force loop's correction).
  /// lambda_z_n is SEIKO's present normal force λ_z [N].
  void Update(double dt_s, const RobotState& robot, const Eigen::Vector3d& p_BE_target,
              double lambda_z_n, SeikoContact* request) noexcept;

  bool in_contact() const { return in_contact_; }
  /// How far the target lies beyond the surface [m] (0 when free).
  double depth_m() const { return depth_m_; }
  /// The operator's target normal force f* [N], before the force loop's correction.
  double target_normal_force_n() const { return target_n_; }
  /// The measured normal force n·f_contact_B [N] (0 when free).
  double measured_normal_force_n() const { return measured_n_; }
  const SeikoContactSwitchParams& params() const { return params_; }

 private:
  SeikoContactSwitchParams params_;
  bool in_contact_{false};
  bool armed_{true};
  Eigen::Matrix3d R_BC_{Eigen::Matrix3d::Identity()};
  Eigen::Vector3d p_BC_{Eigen::Vector3d::Zero()};
  double depth_m_{0.0};
  double target_n_{0.0};
  double measured_n_{0.0};
  double correction_n_{0.0};
};

}  // namespace teleop
