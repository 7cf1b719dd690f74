#pragma once
/// SeikoIk: Sequential Equilibrium Inverse Kinematic Optimization for the fixed-base arm
/// (the SEIKO Retargeting QP of Rouxel, Ivaldi & Mouret, IEEE RA-L 2024, eq. 9, fixed base as in
/// SEIKOBimanual.cpp of Leph/leph_robot_stuff). One QP per control tick solves joint steps Δq and
/// contact-force steps Δλ together, under the linearised static equilibrium of the arm,
///
///   τ⁺ = τ0 + A_τ·x,   τ0 = g(q) − J_pᵀ·R_c·λ,   A_τ = [G(q) − K_F(q), −J_pᵀ·R_c],   x = [Δq; Δλ],
///
/// with joint position and step limits, torque limits |τ⁺| ≤ τ_max, a friction pyramid on the
/// contact force λ⁺ = λ + Δλ (expressed in the world-fixed contact frame C = [t1 t2 n], n the
/// surface normal from the box to the robot, so λ_z ≥ 0 is a push), and a force-rate limit.
/// Costs: in free mode the end-effector pose (clamped error) and λ → 0; in contact mode the
/// contact point is held on the surface (equality), the orientation kept, and λ driven to the
/// target normal force; always a posture term, Δq and Δλ regularisation and torque minimisation.
///
/// The state (q_d, λ) is integrated by SEIKO itself, not reset from measurements (one SQP step
/// per tick on its own state, RA-L 2024 §IV-B). The torque τ_d of the equilibrium is what the
/// position servos must add: θ_cmd = q_d + K⁻¹·τ_d (the joint flexibility model
/// τ = K·(θ_cmd − θ) of RA-L 2024, eqs. 3–7), which the pipeline applies.
///
/// Step() is noexcept and allocation-free (the QP is preallocated). `chain` must outlive it.

#include <string>

#include "core/ik/qp/dense_qp.h"
#include "core/kinematics/serial_chain.h"
#include "core/status.h"

namespace teleop {

struct SeikoParams {
  double dt_s{0.001};              ///< control period [s]
  double position_weight{1000.0};  ///< free end-effector position
  /// end-effector orientation (both modes): position_weight × (0.1 m)², so 1 cm and 0.1 rad of
  /// error cost alike. Higher, a level gripper moved sideways would hold its yaw (which needs
  /// large wrist motions there) instead of following the target
  double orientation_weight{10.0};
  double posture_weight{0.01};
  double step_weight{10.0};  ///< Δq regularisation per tick (1e4·dt, as SEIKOBimanual.cpp)
  double torque_weight{1e-4};
  double force_tangent_weight{1.0};  ///< λ_x, λ_y toward the target (0)
  double force_normal_weight{1e4};   ///< λ_z toward the target normal force ("push mode")
  double force_step_weight{10.0};    ///< Δλ regularisation
  /// per-tick error clamps: they bound each step (0.2 m/s and 2 rad/s at 1 kHz; the SEIKO
  /// retargeting rate-limits its input to 0.2 m/s, SEIKOTalos.hpp in
  /// hucebot/seiko_controller_code), which keeps the linearisation's residual small and the motion
  /// smooth
  double position_clamp_m{2e-4};
  /// how far the contact point may be moved back onto its target in one tick [m]
  double contact_clamp_m{5e-5};
  double orientation_clamp_rad{2e-3};
  double posture_clamp_rad{0.1};
  double friction_coefficient{0.5};
  double min_normal_force_n{0.0};
  double max_normal_force_n{20.0};
  double force_rate_n_per_s{20.0};     ///< |Δλ| ≤ dt·rate on each axis
  double torque_limit_fraction{0.65};  ///< τ_max = fraction × URDF effort limit
  JointVector posture_rad{(JointVector() << 0, -0.5, 0.9, 0, 0.3, 0).finished()};
  std::string Validate() const;
};

/// The contact request of one tick.
struct SeikoContact {
  bool enabled{false};
  Eigen::Matrix3d R_BC{Eigen::Matrix3d::Identity()};     ///< columns t1, t2, n in B (world-fixed)
  Eigen::Vector3d p_BC_target{Eigen::Vector3d::Zero()};  ///< where the contact point must stay
  double target_normal_force_n{0.0};
};

struct SeikoOutput {
  JointVector q_d{JointVector::Zero()};               ///< the integrated joint state [rad]
  JointVector tau_d{JointVector::Zero()};             ///< the equilibrium torques [N·m]
  Eigen::Vector3d lambda_C{Eigen::Vector3d::Zero()};  ///< contact force on the robot, in C [N]
  /// max |g(q_d) − τ_d − J_pᵀ·R_c·λ| after the step [N·m]: the linearisation's own error
  double equilibrium_residual_n_m{0.0};
  int qp_iterations{0};
};

class SeikoIk {
 public:
  /// Throws std::invalid_argument if params.Validate() is not empty.
  SeikoIk(const SerialChain& chain, const SeikoParams& params);

  /// Starts from q with no contact force.
  void Reset(const JointVector& q) noexcept;

  /// One SQP step toward X_BE_target under `contact`. kFailed (with the QP's reason) or
  /// kNonFiniteInput leave the state unchanged; `out` then reports the held state.
  Status Step(const Eigen::Isometry3d& X_BE_target, const SeikoContact& contact,
              SeikoOutput* out) noexcept;

  const JointVector& q_d() const { return q_d_; }
  const Eigen::Vector3d& lambda_C() const { return lambda_C_; }
  const SeikoParams& params() const { return params_; }
  /// The QP of the last Step() (views into SEIKO's own storage, valid until the next Step), for
  /// benchmarks and cross-checks against another solver.
  QpProblem last_problem() const {
    return {H_, c_, A_eq_.topRows(num_eq_), b_eq_.head(num_eq_), A_in_, b_in_};
  }

 private:
  static constexpr int kN = 9, kEq = 3, kIn = 36;
  // H += Aᵀ·W·A, c −= Aᵀ·W·b for a block of weighted least-squares rows A·x ≈ b
  template <int R>
  void AddCost(const Eigen::Matrix<double, R, kN>& A, const Eigen::Matrix<double, R, 1>& b,
               const Eigen::Matrix<double, R, 1>& w) noexcept {
    H_.noalias() += A.transpose() * w.asDiagonal() * A;
    c_.noalias() -= A.transpose() * w.asDiagonal() * b;
  }

  const SerialChain& chain_;
  SeikoParams params_;
  DenseQpSolver qp_;
  JointVector q_d_{JointVector::Zero()};
  Eigen::Vector3d lambda_C_{Eigen::Vector3d::Zero()};
  Eigen::Matrix3d R_BC_{Eigen::Matrix3d::Identity()};
  // the QP, preallocated
  Eigen::Matrix<double, kN, kN> H_;
  Eigen::Matrix<double, kN, 1> c_;
  Eigen::Matrix<double, kEq, kN> A_eq_;
  Eigen::Matrix<double, kEq, 1> b_eq_;
  Eigen::Matrix<double, kIn, kN> A_in_;
  Eigen::Matrix<double, kIn, 1> b_in_;
  Eigen::Matrix<double, kN, 1> x_;
  int num_eq_{0};
};

}  // namespace teleop
