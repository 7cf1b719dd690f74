#pragma once
/// What one TeleopPipeline tick produces (core/pipeline.h), and the choices of its configuration.
/// Plain data, no behaviour: the IK stages (core/ik/pipeline_ik.h) fill their part of it.

#include "core/ik/seiko_contact_switch.h"
#include "core/ik/seiko_ik.h"
#include "core/io_types.h"
#include "core/status.h"

namespace teleop {

enum class CouplingReference { kRaw, kExpected };
enum class IkFeedback { kModel, kMeasured };
enum class IkSolverKind { kResolvedRate, kSeiko };

struct PipelineOutput {
  double t_s{0.0};
  bool fresh{false};                                       ///< stylus and robot were both usable
  Eigen::Vector3d p_DS_filtered{Eigen::Vector3d::Zero()};  ///< filtered stylus position [m]
  Eigen::Vector3d v_DS_filtered{Eigen::Vector3d::Zero()};  ///< its velocity [m/s]
  Eigen::Isometry3d X_BE_target{Eigen::Isometry3d::Identity()};  ///< mapped target
  JointVector q_ik{JointVector::Zero()};                         ///< the IK's joint state [rad]
  JointVector q_goal{JointVector::Zero()};      ///< with the gravity feed-forward [rad]
  JointCommand command;                         ///< issued = true on command ticks
  JointVector q_expected{JointVector::Zero()};  ///< expected measured joints [rad]
  Eigen::Vector3d p_BE_expected{Eigen::Vector3d::Zero()};
  Eigen::Vector3d f_D{Eigen::Vector3d::Zero()};           ///< force for the stylus [N]
  Eigen::Vector3d f_B{Eigen::Vector3d::Zero()};           ///< the same in B [N]
  Eigen::Vector3d f_D_raw{Eigen::Vector3d::Zero()};       ///< what the raw-target law gives [N]
  Eigen::Vector3d f_D_expected{Eigen::Vector3d::Zero()};  ///< what the expected law gives [N]
  bool saturated{false};
  double ramp{0.0};
  double passivity_alpha_ns_per_m{0.0};
  double ik_sigma_min{0.0};
  /// SEIKO only: its step (q_d, τ_d, λ, residual), the contact request (with the force loop's
  /// correction), the push depth, the operator's target and the measured normal force
  SeikoOutput seiko;
  SeikoContact seiko_contact;
  double seiko_depth_m{0.0};
  double seiko_target_n{0.0};
  double seiko_measured_n{0.0};
  Status filter_status, mapping_status, ik_status, command_status, coupling_status,
      passivity_status;
};

}  // namespace teleop
