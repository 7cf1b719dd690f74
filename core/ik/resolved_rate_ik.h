#pragma once
/// ResolvedRateIk: resolved-rate motion control (RRMC: Whitney, IEEE Trans. Man-Machine Systems
/// 10(2), 1969; in the form of Haviland & Corke, "Manipulator Differential Kinematics, Part I",
/// IEEE RAM 2023) as an IkSolver.
///
/// One Solve, all in the base frame B with twists [v; ω]:
///   1. e = [p* − p; log(R*·Rᵀ)] at the present joints q (position only: e = p* − p)
///   2. ν = ν* + K·e,  K = diag(k_t·I₃, k_r·I₃)
///   3. cap: ν ← c·ν with c = min(1, v_max/‖v‖, ω_max/‖ω‖) (the whole twist, direction kept)
///   4. q̇ = J#·ν by damped least squares on the weighted Jacobian W^½·J (W = diag(w_p·I₃,
///      w_o·I₃); position only: the three linear rows), with the σ_min-based schedule of
///      damped_least_squares.h: it minimises (Jq̇ − ν)ᵀW(Jq̇ − ν) + λ²‖q̇‖²
///   5. Δq = q̇·dt, then one factor s ∈ [0, 1] for the whole step (direction kept) so that every
///      joint stays within its velocity limit (|Δqᵢ| ≤ q̇maxᵢ·dt) and its position range; a joint
///      at its stop that the step pushes further out therefore holds the whole arm (s = 0)
///   6. q_goal = q + s·Δq, finally clamped into both boxes (it moves only rounding errors)
///
/// A measured q outside its range (a joint resting past a stop) is first projected into the
/// range; the step starts from there. Limits come from the SerialChain.
///
/// Status of Solve, most important first:
///   kNonFiniteInput  q, X_BE_target, V_BE_feedforward or dt_s held NaN/inf: q_goal = q
///                    (projected) if q is finite, else untouched. Position only, the target
///                    rotation and ω of ν* are not used and not checked.
///   kFailed          dt_s ≤ 0, or the step overflowed (inputs near the limits of double):
///                    q_goal = q
///   kLimited         s < 1: a velocity or position limit shortened the step (the twist cap of
///                    step 3 is part of the law and not reported)
///   kNearSingular    σ_min < ε: the damping was active
///   kOk              otherwise
/// Diagnostics of the last step (σ_min, manipulability, λ, both scale factors, the errors) are
/// kept for logging.
///
/// RT-safety: Solve and JointVelocity are noexcept, allocation-free and deterministic. The solver
/// keeps a reference to the chain, which must outlive it.

#include <string>

#include "core/ik/damped_least_squares.h"
#include "core/ik/ik_solver.h"
#include "core/kinematics/serial_chain.h"

namespace teleop {

/// Gains: the error decays by (1 − k·dt) a step (forward Euler of ė = −k·e), so keep k·dt ≪ 2 (at
/// 40 Hz, k of 2–8 1/s).
struct ResolvedRateIkParams {
  double k_t_per_s{4.0};              ///< translational gain k_t, in [0, 1000] 1/s
  double k_r_per_s{4.0};              ///< rotational gain k_r, in [0, 1000] 1/s
  double max_linear_m_per_s{1.0};     ///< cap on ‖v‖, in (0, 100] m/s
  double max_angular_rad_per_s{3.0};  ///< cap on ‖ω‖, in (0, 1000] rad/s
  double damping{0.02};               ///< λ_max, in (0, 10]; units of σ
  double sigma_threshold{0.05};       ///< ε, in (0, 10]; units of σ
  /// Which singular values λ acts on; kBelowThreshold reproduces KDL's ChainIkSolverVel_wdls.
  DampingScope damping_scope{DampingScope::kAllSingularValues};
  double position_weight{1.0};     ///< w_p of the task weight W, in (0, 1e6]
  double orientation_weight{1.0};  ///< w_o of W, in (0, 1e6] (not used position only)
  /// Empty if valid, otherwise what is wrong.
  std::string Validate() const;
};

/// What the last step computed, for logging.
struct ResolvedRateIkDiagnostics {
  /// Smallest singular value of the weighted task Jacobian W^½·J (what the schedule sees).
  double sigma_min{0.0};
  /// Yoshikawa's √det(J_t·J_tᵀ) of the unweighted task Jacobian J_t (6×6: |det J|; position
  /// only: the three linear rows) [m³ for the position task; mixed units for the full pose].
  double manipulability{0.0};
  double damping{0.0};                ///< the λ applied
  int num_damped{0};                  ///< how many singular values λ acted on
  double twist_scale{1.0};            ///< the cap factor c of step 3 (1: not capped)
  double step_scale{1.0};             ///< the limit factor s of step 5 (1: not limited)
  double position_error_m{0.0};       ///< ‖p* − p‖ at the present joints
  double orientation_error_rad{0.0};  ///< ‖log(R*·Rᵀ)‖ (0 position only)
};

class ResolvedRateIk final : public IkSolver {
 public:
  /// Throws std::invalid_argument if params.Validate() fails or a joint of `chain` has a velocity
  /// limit that is not finite and positive.
  explicit ResolvedRateIk(const SerialChain& chain, const ResolvedRateIkParams& params = {});

  /// One RRMC step (see the file comment).
  Status Solve(const IkProblem& problem, JointVector* q_goal) noexcept override;

  /// The velocity IK alone: q̇ = J#(q)·V_BE [rad/s] for the full-pose twist V_BE = [v; ω] [m/s,
  /// rad/s], with this solver's weights and damping, no cap, no limits (the counterpart of KDL's
  /// ChainIkSolverVel_wdls::CartToJnt). kNonFiniteInput leaves *qdot untouched; kNearSingular
  /// when the damping was active.
  Status JointVelocity(const JointVector& q, const Vector6d& V_BE, JointVector* qdot) noexcept;

  const ResolvedRateIkParams& params() const { return params_; }
  const ResolvedRateIkDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  // q̇ for the task twist nu (first `R` rows used) at the Jacobian J; fills the DLS diagnostics.
  template <int R>
  bool TaskVelocity(const Jacobian6d& J, const Vector6d& nu, JointVector* qdot) noexcept;

  const SerialChain& chain_;
  ResolvedRateIkParams params_;
  DampingSchedule schedule_;
  ResolvedRateIkDiagnostics diagnostics_;
};

}  // namespace teleop
