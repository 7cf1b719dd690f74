#pragma once
/// TeleopPipeline: one haptic tick of the teleoperation chain, from a stylus sample and the
/// measured arm to a servo command and the force for the stylus.
///
///   stylus ─▶ 1€ filter ─▶ FrameMapping ─▶ ResolvedRateIk ─▶ (+ K⁻¹·g gravity feed-forward)
///                                      or SeikoIk (+ SeikoContactSwitch) ─▶ q_d + K⁻¹·τ_d
///          ─▶ CommandStream (command_hz, moving_time profile) ─▶ JointCommand
///   measured EE, reference ─▶ VirtualCoupling (─▶ PassivityObserver) ─▶ f_D for the stylus
///
/// The reference of the coupling is either the mapped target itself ("raw", the original law) or
/// the "expected" end effector: where an unblocked arm would be now — the commanded goals passed
/// through the same servo profile model, minus the servo's static sag K⁻¹·(g(q) + D·q̇), through
/// FK. Then the command-rate and moving_time lag alone make no force in free space, while a
/// blocked arm still does. Both forces are computed every tick; the unused one is reported.
///
/// The IK integrates its own joint state q_ik: each tick q_ik ← q_ik + J#·(ν* + K·e)·dt with e
/// measured either on the model (FK(q_ik), "model": converges to the IK of the target, no wind-up
/// when the arm is blocked) or on the measured end effector ("measured": closes the loop on the
/// real arm and removes its sag and lag, as the RRMC circle does).
///
/// With the SEIKO solver the IK state is SEIKO's q_d: in free space it tracks the target like the
/// resolved-rate IK; once the arm touches something (the measured contact force), the contact
/// point is held and the operator's push beyond the surface becomes a target normal force
/// (SeikoContactSwitch). The goal is the flexibility feed-forward θ_cmd = q_d + K⁻¹·τ_d
/// (core/ik/seiko_ik.h): τ_d already holds gravity and the push, so gravity_compensation does not
/// apply. The solver is a PipelineIk (core/ik/pipeline_ik.h) chosen once by ik_solver.
///
/// Safety: a stale or invalid stylus sample or robot state makes the IK stop (the arm holds its
/// goal) and the force zero; non-finite input never reaches the command or the force; commands
/// stay within the joint limits and the force within max_force_n.
///
/// Step() is noexcept and allocates nothing; the pipeline reads no clock (t_s is passed in).

#include <memory>
#include <string>

#include "core/command/command_stream.h"
#include "core/filter/one_euro_filter.h"
#include "core/haptics/passivity_observer.h"
#include "core/haptics/virtual_coupling.h"
#include "core/ik/pipeline_ik.h"
#include "core/io_types.h"
#include "core/kinematics/serial_chain.h"
#include "core/mapping/frame_mapping.h"
#include "core/pipeline_output.h"

namespace teleop {

struct PipelineConfig {
  bool filter_enabled{true};
  OneEuroParams3 filter;
  FrameMappingParams mapping;
  /// Re-anchor the mapping on the first fresh sample so it maps onto the arm's present pose.
  bool anchor_at_start{true};
  IkSolverKind ik_solver{IkSolverKind::kResolvedRate};
  ResolvedRateIkParams ik;
  SeikoParams seiko;  ///< dt_s must be the tick period
  SeikoContactSwitchParams seiko_contact;
  IkFeedback ik_feedback{IkFeedback::kModel};
  bool position_only{false};  ///< IK on position only (orientation free)
  /// Add K⁻¹·g(q_ik) to every goal so the servos' gravity sag is cancelled.
  bool gravity_compensation{true};
  /// Add K⁻¹·D·q̇_ik too, so the servos' damping lag is cancelled (needs a smooth target).
  bool velocity_compensation{false};
  CommandStreamParams command;     ///< joint limits are taken from the chain
  VirtualCouplingParams coupling;  ///< R_BD and force_scale are taken from the mapping
  CouplingReference reference{CouplingReference::kExpected};
  bool passivity_enabled{false};
  PassivityObserverParams passivity;
  /// Servo stiffness K [N·m/rad] and damping D [N·m·s/rad] per joint (the MJCF's actuator gains
  /// and joint damping; the same numbers as the real servos' position loop).
  JointVector servo_stiffness_n_m_per_rad{JointVector::Constant(48.8)};
  JointVector servo_damping_n_m_s_per_rad{JointVector::Zero()};
  Eigen::Vector3d gravity_B{0.0, 0.0, -9.81};
  /// A stylus sample older than this, or a robot state marked invalid, is stale [s].
  double stale_after_s{0.05};
  std::string Validate() const;
};

class TeleopPipeline {
 public:
  /// Throws std::invalid_argument if config.Validate() is not empty. `chain` must outlive it.
  TeleopPipeline(const PipelineConfig& config, const SerialChain& chain);

  /// Starts at t_s from the measured arm: the IK state is the measured joints, the command stream
  /// holds the pose the arm is in, filters and the coupling ramp restart.
  void Reset(double t_s, const RobotState& robot) noexcept;

  /// One tick. Returns the most severe stage status (kOk when everything was ok).
  Status Step(double t_s, const StylusSample& sample, const RobotState& robot,
              PipelineOutput* out) noexcept;

  const PipelineConfig& config() const { return config_; }
  /// The IK stage the configuration chose (its log columns: PipelineIk::LogColumns).
  const PipelineIk& ik() const { return *ik_; }

 private:
  // the servo goal of the present IK state: q_ik plus K⁻¹ times the stage's feed-forward torque
  // (and the damping term D·q̇ when configured)
  JointVector Goal() const noexcept;

  PipelineConfig config_;
  const SerialChain& chain_;
  OneEuroFilter3 filter_;
  FrameMapping mapping_;
  std::unique_ptr<PipelineIk> ik_;
  CommandStream stream_;
  VirtualCoupling coupling_expected_;
  VirtualCoupling coupling_raw_;
  PassivityObserver passivity_;
  JointVector q_ik_{JointVector::Zero()};
  JointVector qdot_ik_{JointVector::Zero()};
  Eigen::Vector3d p_filtered_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v_filtered_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d p_raw_previous_{Eigen::Vector3d::Zero()};
  double t_sample_previous_s_{0.0};
  bool have_sample_{false};
  Eigen::Isometry3d X_target_{Eigen::Isometry3d::Identity()};
  bool anchored_{false};
  double t_previous_s_{0.0};
  bool started_{false};
};

}  // namespace teleop
