#pragma once
/// PipelineIk: the IK stage of the teleoperation pipeline (core/pipeline.h) behind one interface.
/// The pipeline holds one and never asks which solver it is; a new solver is a new class here
/// (and a case in MakePipelineIk), not a branch in TeleopPipeline's Step, Goal, Reset or the log.
///
///   ResolvedRatePipelineIk   damped-least-squares resolved rate (ResolvedRateIk, an IkSolver);
///                            the goal adds the gravity feed-forward K⁻¹·g(q) when configured
///   SeikoPipelineIk          SEIKO (SeikoIk) with its contact switch (SeikoContactSwitch); the
///                            goal is the flexibility feed-forward θ_cmd = q_d + K⁻¹·τ_d
///                            (τ_d holds gravity and the push; see core/ik/seiko_ik.h)
///
/// Each stage also declares the log columns it adds after the pipeline's own (none for the
/// resolved rate) and fills them. Reset, Step, FeedForwardTorque and FillLog are noexcept and
/// allocation-free.

#include <memory>
#include <string>
#include <vector>

#include "core/ik/resolved_rate_ik.h"
#include "core/ik/seiko_contact_switch.h"
#include "core/ik/seiko_ik.h"
#include "core/kinematics/serial_chain.h"
#include "core/pipeline_output.h"

namespace teleop {

/// One IK step's input, from the pipeline.
struct PipelineIkInput {
  double dt_s{0.0};                       ///< since the last step, > 0
  JointVector q_ik{JointVector::Zero()};  ///< the IK's joint state now [rad]
  Eigen::Isometry3d X_BE_target{Eigen::Isometry3d::Identity()};
  /// The target's feed-forward twist [v; ω] in B (zero when held or clamped).
  Vector6d V_BE_feedforward{Vector6d::Zero()};
  const RobotState* robot{nullptr};  ///< the measured arm, non-null
};

class PipelineIk {
 public:
  virtual ~PipelineIk() = default;

  /// Restarts from the joint state q_ik (within the joint range).
  virtual void Reset(const JointVector& q_ik) noexcept = 0;
  /// One step: writes the next joint state to *q_next and the stage's part of *out (ik_sigma_min,
  /// the SEIKO fields). Returns the stage's status.
  virtual Status Step(const PipelineIkInput& input, JointVector* q_next,
                      PipelineOutput* out) noexcept = 0;
  /// The torque the servo goal adds through K⁻¹ at the IK state q_ik [N·m] (the pipeline adds
  /// the damping term K⁻¹·D·q̇ when configured).
  virtual JointVector FeedForwardTorque(const JointVector& q_ik) const noexcept = 0;
  /// Diagnostics written every tick, stepped or not (the SEIKO contact switch's state).
  virtual void Report(PipelineOutput* out) const noexcept = 0;

  /// The log columns this stage adds, by name ('/'-grouped, SI units).
  virtual std::vector<std::string> LogColumns(const SerialChain& chain) const = 0;
  /// Fills LogColumns().size() values from `out`; returns the position after them.
  virtual double* FillLog(const PipelineOutput& out, double* row) const noexcept = 0;
};

/// The gravity feed-forward and the solver of the resolved-rate stage.
struct ResolvedRateStageParams {
  ResolvedRateIkParams ik;
  IkFeedback feedback{IkFeedback::kModel};
  bool position_only{false};
  bool gravity_compensation{true};
  Eigen::Vector3d gravity_B{0.0, 0.0, -9.81};
};

class ResolvedRatePipelineIk final : public PipelineIk {
 public:
  /// `chain` must outlive the stage. Throws std::invalid_argument on bad params.
  ResolvedRatePipelineIk(const SerialChain& chain, const ResolvedRateStageParams& params);

  void Reset(const JointVector& q_ik) noexcept override;
  Status Step(const PipelineIkInput& input, JointVector* q_next,
              PipelineOutput* out) noexcept override;
  JointVector FeedForwardTorque(const JointVector& q_ik) const noexcept override;
  void Report(PipelineOutput* out) const noexcept override;
  std::vector<std::string> LogColumns(const SerialChain& chain) const override;
  double* FillLog(const PipelineOutput& out, double* row) const noexcept override;

 private:
  const SerialChain& chain_;
  ResolvedRateStageParams params_;
  ResolvedRateIk ik_;
};

class SeikoPipelineIk final : public PipelineIk {
 public:
  /// `chain` must outlive the stage; params.dt_s must be the tick period. Throws
  /// std::invalid_argument on bad params.
  SeikoPipelineIk(const SerialChain& chain, const SeikoParams& params,
                  const SeikoContactSwitchParams& contact, const Eigen::Vector3d& gravity_B);

  void Reset(const JointVector& q_ik) noexcept override;
  Status Step(const PipelineIkInput& input, JointVector* q_next,
              PipelineOutput* out) noexcept override;
  JointVector FeedForwardTorque(const JointVector& q_ik) const noexcept override;
  void Report(PipelineOutput* out) const noexcept override;
  /// seiko/q/<joint> (q_d), seiko/tau/<joint> (τ_d), seiko/lambda/x|y|z (in C), seiko/target_n,
  /// seiko/request_n, seiko/measured_n, seiko/contact, seiko/depth_m, seiko/residual_n_m
  std::vector<std::string> LogColumns(const SerialChain& chain) const override;
  double* FillLog(const PipelineOutput& out, double* row) const noexcept override;

 private:
  const SerialChain& chain_;
  SeikoIk seiko_;
  SeikoContactSwitch contact_;
  Eigen::Vector3d gravity_B_;
  JointVector tau_{JointVector::Zero()};  // τ_d of the last successful step
};

}  // namespace teleop
