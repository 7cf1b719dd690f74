#pragma once
/// VirtualCoupling: position-error force feedback for the haptic master (a position–position
/// virtual coupling: Colgate, Stanley & Brown, IROS 1995; Adams & Hannaford, IEEE T-RA 15(3),
/// 1999), the force the stylus renders when the slave end effector does not follow its reference.
///
///   e     = p_actual_B − p_ref_B                                   robot base frame B [m]
///   e_db  = 0 if |e| ≤ δ, else (|e| − δ)·e/|e|                     continuous radial deadband
///   f_D   = R_BDᵀ·(K·e_db) / force_scale − c·B·v_stylus_D          device frame D [N]
///   c     = clamp((|e| − δ)/δ, 0, 1)                               damping engagement
///   f_D  ← f_D·min(1, max_force_n/|f_D|)                           norm saturation, direction kept
///   f_D  ← ramp·f_D,  ramp = clamp((t_s − t_engage_s)/ramp_time_s, 0, 1)
///
/// Frames: B is the robot base (+X forward, +Y left, +Z up), D the OpenHaptics device frame (+X
/// right, +Y up, +Z toward the user); R_BD maps device vectors into B (v_B = R_BD·v_D), so forces
/// go back with R_BDᵀ (core/mapping/frame_mapping.h). f_D is the force the device applies to the
/// operator's hand.
///
/// Sign: e points from the reference to the actual position. When the operator pushes forward
/// (+X_B) and the slave is blocked, the reference runs ahead, e points along −X_B and the stylus is
/// pushed back toward the user (+Z_D). An error along +X_B pushes along −Z_D, +Y_B along −X_D, +Z_B
/// along +Y_D.
///
/// The damping is part of the coupling, not a drag on free motion: it engages with the spring,
/// from nothing at the deadband edge to full strength one deadband width further out (c = 1
/// everywhere when δ = 0), so the stylus moves force-free inside the deadband and the force is
/// continuous.
///
/// Units: the spring works in robot units (K in robot N per robot m) and force_scale (robot N per
/// device N) brings it to the device. The damping is device-side: B is the damping felt at the
/// stylus (device N per device m/s) and is not divided by force_scale. In robot-frame terms the
/// damping is −force_scale·B·R_BD·v_stylus_D; with force_scale = 1 that is −B·v_stylus_B.
///
/// The reference is the caller's choice: the raw mapped target (pure position–position coupling)
/// or the position an unblocked arm would have reached by now (so the command-stream lag is not
/// felt as drag in free motion). This class only uses the difference.
///
/// The ramp restarts (from 0) on the first rendering tick after construction, Reset() or a clutch
/// release. Stale or non-finite ticks render zero force but do not restart the ramp.

#include <Eigen/Core>
#include <string>

#include "core/kinematics/touch_kinematics.h"
#include "core/status.h"

namespace teleop {

struct VirtualCouplingParams {
  double stiffness_n_per_m{200.0};  ///< K [robot N per robot m], [0, 1e5]
  double deadband_m{0.004};      ///< δ, radius of the force-free ball around p_ref [m], [0, 0.1]
  double damping_ns_per_m{2.0};  ///< B at the stylus [device N·s/m], [0, 100]
  /// Cap on |f_D| [device N], (0, 100]; the default is the Touch's peak force, 3.3 N (its data
  /// sheet, core/haptics/haptic_device_spec.h). Keep it at or below HapticDeviceSpec::max_force_n.
  double max_force_n{3.3};
  double force_scale{1.0};  ///< robot N per device N, [1e-6, 1e6]
  double ramp_time_s{0.5};  ///< 0 → 1 ramp after start and clutch release [s], [0, 60]; 0 = none
  /// Device → robot rotation, orthonormal with det +1. Default: operator behind the robot looking
  /// the same way (FrameMapping's "touch_to_robot", core/mapping/frame_mapping.h): robot X = −Z_D,
  /// robot Y = −X_D, robot Z = +Y_D.
  Eigen::Matrix3d R_BD{(Eigen::Matrix3d() << 0, 0, -1, -1, 0, 0, 0, 1, 0).finished()};

  /// Empty if valid, otherwise the field that is wrong and the expected range.
  std::string Validate() const;
};

/// One haptic tick's input.
struct CouplingInput {
  double t_s{0.0};                                      ///< time of this tick [s]
  Eigen::Vector3d p_actual_B{Eigen::Vector3d::Zero()};  ///< slave end effector, measured [m]
  Eigen::Vector3d p_ref_B{Eigen::Vector3d::Zero()};     ///< where it should be [m] (see above)
  Eigen::Vector3d v_stylus_D{Eigen::Vector3d::Zero()};  ///< stylus velocity in D [m/s]
  bool clutch_held{false};  ///< the operator holds the clutch: master decoupled, zero force
  bool input_fresh{true};   ///< false when the pipeline judged the robot state or stylus stale
};

/// One haptic tick's output.
struct CouplingOutput {
  Eigen::Vector3d f_D{Eigen::Vector3d::Zero()};  ///< force to send to the device, in D [N]
  /// The same rendered force in B and robot units: force_scale·R_BD·f_D [N].
  Eigen::Vector3d f_B{Eigen::Vector3d::Zero()};
  double error_m{0.0};    ///< |p_actual_B − p_ref_B| before the deadband [m]
  bool saturated{false};  ///< the force was capped at max_force_n (before the ramp)
  double ramp{0.0};       ///< factor applied this tick, in [0, 1]; 0 when the force was zeroed
};

class VirtualCoupling {
 public:
  /// Throws std::invalid_argument if params.Validate() is not empty.
  explicit VirtualCoupling(const VirtualCouplingParams& params = {});

  /// Computes this tick's force. RT-safe: no allocation, no throw.
  /// Returns kOk (also while the clutch is held: zero force), kLimited when the force was
  /// saturated, kStaleInput when !input.input_fresh (zero force), kNonFiniteInput when any number
  /// in the input is NaN or inf (zero force, state untouched), kFailed for a null out.
  /// Every output is finite and |out->f_D| ≤ max_force_n for any input.
  Status Compute(const CouplingInput& input, CouplingOutput* out) noexcept;

  /// Forgets the ramp: the next rendering tick starts a new ramp from 0.
  void Reset() noexcept { ramp_anchored_ = false; }

  /// The continuous radial deadband: 0 if |e| ≤ deadband_m, else (|e| − deadband_m)·e/|e|.
  /// Pure; finite for any finite e; deadband_m ≥ 0.
  static Eigen::Vector3d Deadband(const Eigen::Vector3d& e, double deadband_m) noexcept;

  const VirtualCouplingParams& params() const { return params_; }

 private:
  VirtualCouplingParams params_;
  bool ramp_anchored_{false};  ///< a ramp is running (or done) since ramp_start_s_
  double ramp_start_s_{0.0};
};

/// For logging: the Touch motor torques τ = Jᵀ(θ)·f_D [N·m] that render f_D [N] at joint angles
/// θ [rad] (TouchKinematics::MotorTorques). RT-safe. Non-finite θ or f_D → τ = 0 and
/// kNonFiniteInput; null tau_n_m → kFailed.
Status TouchMotorTorques(const TouchKinematics& touch, const Eigen::Vector3d& theta_rad,
                         const Eigen::Vector3d& f_D, Eigen::Vector3d* tau_n_m) noexcept;

}  // namespace teleop
