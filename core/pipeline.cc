#include "core/pipeline.h"

#include <cmath>
#include <stdexcept>

#include "core/dynamics/gravity.h"

namespace teleop {
namespace {

int Severity(StatusCode code) {
  switch (code) {
    case StatusCode::kOk:
      return 0;
    case StatusCode::kNearSingular:
      return 1;
    case StatusCode::kLimited:
      return 2;
    case StatusCode::kStaleInput:
      return 3;
    case StatusCode::kNonFiniteInput:
      return 4;
    case StatusCode::kFailed:
      return 5;
  }
  return 5;
}

Status MostSevere(std::initializer_list<Status> statuses) {
  Status worst;
  for (const Status& s : statuses) {
    if (Severity(s.code) > Severity(worst.code)) worst = s;
  }
  return worst;
}

CommandStreamParams WithChainLimits(CommandStreamParams params, const SerialChain& chain) {
  params.lower_rad = chain.lower_limits();
  params.upper_rad = chain.upper_limits();
  return params;
}

VirtualCouplingParams WithMapping(VirtualCouplingParams params, const FrameMappingParams& mapping) {
  params.R_BD = mapping.R_BD;
  params.force_scale = mapping.force_scale;
  return params;
}

// the configured IK stage, after the whole configuration has been checked
std::unique_ptr<PipelineIk> MakePipelineIk(const PipelineConfig& config, const SerialChain& chain) {
  if (const std::string error = config.Validate(); !error.empty()) {
    throw std::invalid_argument("PipelineConfig: " + error);
  }
  switch (config.ik_solver) {
    case IkSolverKind::kSeiko:
      return std::make_unique<SeikoPipelineIk>(chain, config.seiko, config.seiko_contact,
                                               config.gravity_B);
    case IkSolverKind::kResolvedRate:
      break;
  }
  ResolvedRateStageParams params;
  params.ik = config.ik;
  params.feedback = config.ik_feedback;
  params.position_only = config.position_only;
  params.gravity_compensation = config.gravity_compensation;
  params.gravity_B = config.gravity_B;
  return std::make_unique<ResolvedRatePipelineIk>(chain, params);
}

}  // namespace

std::string PipelineConfig::Validate() const {
  if (std::string e = filter.Validate(); !e.empty()) return "filter: " + e;
  if (std::string e = mapping.Validate(); !e.empty()) return "mapping: " + e;
  if (std::string e = ik.Validate(); !e.empty()) return "ik: " + e;
  if (std::string e = seiko.Validate(); !e.empty()) return "seiko: " + e;
  if (std::string e = seiko_contact.Validate(); !e.empty()) return "seiko contact: " + e;
  if (std::string e = command.Validate(); !e.empty()) return "command: " + e;
  if (std::string e = WithMapping(coupling, mapping).Validate(); !e.empty()) return "haptics: " + e;
  if (std::string e = passivity.Validate(); !e.empty()) return "passivity: " + e;
  if (!(servo_stiffness_n_m_per_rad.array() > 0.0).all() ||
      !servo_stiffness_n_m_per_rad.allFinite()) {
    return "servo stiffness must be finite and > 0 on every joint";
  }
  if (!(servo_damping_n_m_s_per_rad.array() >= 0.0).all() ||
      !servo_damping_n_m_s_per_rad.allFinite()) {
    return "servo damping must be finite and >= 0 on every joint";
  }
  if (!gravity_B.allFinite()) return "gravity must be finite";
  if (!(std::isfinite(stale_after_s) && stale_after_s > 0.0)) return "stale_after_s must be > 0";
  return {};
}

TeleopPipeline::TeleopPipeline(const PipelineConfig& config, const SerialChain& chain)
    : config_(config),
      chain_(chain),
      filter_(config.filter),
      mapping_(config.mapping),
      ik_(MakePipelineIk(config, chain)),
      stream_(WithChainLimits(config.command, chain)),
      coupling_expected_(WithMapping(config.coupling, config.mapping)),
      coupling_raw_(WithMapping(config.coupling, config.mapping)),
      passivity_(config.passivity) {}

JointVector TeleopPipeline::Goal() const noexcept {
  JointVector torque = ik_->FeedForwardTorque(q_ik_);
  if (config_.velocity_compensation)
    torque += config_.servo_damping_n_m_s_per_rad.cwiseProduct(qdot_ik_);
  return q_ik_ + (torque.array() / config_.servo_stiffness_n_m_per_rad.array()).matrix();
}

void TeleopPipeline::Reset(double t_s, const RobotState& robot) noexcept {
  q_ik_ = robot.q;
  // project a joint resting past its stop into the range
  q_ik_ = q_ik_.cwiseMax(chain_.lower_limits()).cwiseMin(chain_.upper_limits());
  qdot_ik_.setZero();
  ik_->Reset(q_ik_);
  stream_.Reset(t_s, Goal());
  filter_.Reset();
  coupling_expected_.Reset();
  coupling_raw_.Reset();
  passivity_.Reset();
  X_target_ = robot.X_BE;
  anchored_ = !config_.anchor_at_start;
  have_sample_ = false;
  started_ = true;
  t_previous_s_ = t_s;
}

Status TeleopPipeline::Step(double t_s, const StylusSample& sample, const RobotState& robot,
                            PipelineOutput* out) noexcept {
  out->t_s = t_s;
  const double dt_s = t_s - t_previous_s_;
  t_previous_s_ = t_s;

  // 1. is the input usable: a recent, finite stylus sample and a valid robot state
  const double age_s = t_s - sample.t_s;
  const bool sample_fresh = sample.valid && std::isfinite(sample.t_s) && sample.p_DS.allFinite() &&
                            sample.R_DS.allFinite() && age_s >= -1e-9 &&
                            age_s <= config_.stale_after_s;
  const bool robot_fresh = robot.valid && robot.q.allFinite() && robot.X_BE.matrix().allFinite();
  out->fresh = sample_fresh && robot_fresh;

  // 2. filter the stylus position (a repeated sample is not new information)
  out->filter_status = Status::Ok();
  if (sample_fresh && !(have_sample_ && sample.t_s <= t_sample_previous_s_)) {
    if (config_.filter_enabled) {
      // the velocity is that of the filtered position (the filter's own derivative estimate is
      // taken against the lagging output and overstates the speed by design)
      const Eigen::Vector3d p_before = p_filtered_;
      out->filter_status = filter_.Filter(sample.t_s, sample.p_DS, &p_filtered_);
      v_filtered_ =
          out->filter_status.ok() && have_sample_
              ? Eigen::Vector3d((p_filtered_ - p_before) / (sample.t_s - t_sample_previous_s_))
              : Eigen::Vector3d::Zero();
    } else {
      // unfiltered: the source's exact velocity if it has one, else the difference
      if (sample.has_velocity && sample.v_DS.allFinite()) {
        v_filtered_ = sample.v_DS;
      } else {
        v_filtered_ = have_sample_ ? Eigen::Vector3d((sample.p_DS - p_raw_previous_) /
                                                     (sample.t_s - t_sample_previous_s_))
                                   : Eigen::Vector3d::Zero();
      }
      p_filtered_ = sample.p_DS;
    }
    p_raw_previous_ = sample.p_DS;
    t_sample_previous_s_ = sample.t_s;
    have_sample_ = true;
  }
  if (!sample_fresh) v_filtered_.setZero();
  out->p_DS_filtered = p_filtered_;
  out->v_DS_filtered = v_filtered_;

  // 3. map into the robot frame; the first fresh sample anchors onto the arm's present pose
  out->mapping_status = Status::Ok();
  if (sample_fresh && have_sample_) {
    if (!anchored_) {
      const Eigen::Isometry3d X_anchor =
          config_.ik_feedback == IkFeedback::kMeasured ? robot.X_BE : chain_.Forward(q_ik_);
      mapping_.Anchor(p_filtered_, sample.R_DS, X_anchor);
      anchored_ = true;
    }
    out->mapping_status = mapping_.Map(p_filtered_, sample.R_DS, sample.clutch, &X_target_);
  }
  out->X_BE_target = X_target_;

  // 4. one IK step of the IK state, only on fresh input (otherwise the arm holds)
  out->ik_status = Status::Ok();
  if (out->fresh && dt_s > 0.0) {
    JointVector q_next = q_ik_;
    PipelineIkInput input;
    input.dt_s = dt_s;
    input.q_ik = q_ik_;
    input.X_BE_target = X_target_;
    input.robot = &robot;
    // the stylus velocity is the target's feed-forward, unless the target is held or clamped
    if (!sample.clutch && out->mapping_status.ok()) {
      input.V_BE_feedforward.head<3>() = mapping_.VelocityToRobot(v_filtered_);
    }
    out->ik_status = ik_->Step(input, &q_next, out);
    qdot_ik_ = (q_next - q_ik_) / dt_s;
    q_ik_ = q_next;
  } else {
    qdot_ik_.setZero();
  }
  out->q_ik = q_ik_;
  ik_->Report(out);

  // 5. the servo goal, streamed at the command rate with the moving_time profile
  out->q_goal = Goal();
  out->command_status = stream_.Update(t_s, out->q_goal, out->fresh, &out->command);

  // 6. where an unblocked arm would be: the profile setpoint minus the servo's static sag
  JointVector q_setpoint, qdot_setpoint;
  stream_.Evaluate(t_s, &q_setpoint, &qdot_setpoint);
  const JointVector sag_torque = GravityTorques(chain_, q_setpoint, config_.gravity_B) +
                                 config_.servo_damping_n_m_s_per_rad.cwiseProduct(qdot_setpoint);
  out->q_expected =
      q_setpoint - (sag_torque.array() / config_.servo_stiffness_n_m_per_rad.array()).matrix();
  out->p_BE_expected = chain_.Forward(out->q_expected).translation();

  // 7. force feedback against both references; the configured one is sent
  CouplingInput input;
  input.t_s = t_s;
  input.p_actual_B =
      robot_fresh ? Eigen::Vector3d(robot.X_BE.translation()) : Eigen::Vector3d::Zero();
  input.v_stylus_D = v_filtered_;
  input.clutch_held = sample.clutch;
  input.input_fresh = out->fresh;
  CouplingOutput expected, raw;
  input.p_ref_B = out->p_BE_expected;
  const Status expected_status = coupling_expected_.Compute(input, &expected);
  input.p_ref_B = X_target_.translation();
  const Status raw_status = coupling_raw_.Compute(input, &raw);
  const bool use_raw = config_.reference == CouplingReference::kRaw;
  const CouplingOutput& sent = use_raw ? raw : expected;
  out->coupling_status = use_raw ? raw_status : expected_status;
  out->f_D_raw = raw.f_D;
  out->f_D_expected = expected.f_D;
  out->f_D = sent.f_D;
  out->saturated = sent.saturated;
  out->ramp = sent.ramp;

  // 8. optional time-domain passivity: damping only while the observed energy is negative
  out->passivity_status = Status::Ok();
  if (config_.passivity_enabled) {
    out->passivity_status = passivity_.Apply(t_s, v_filtered_, &out->f_D);
    out->passivity_alpha_ns_per_m = passivity_.alpha_ns_per_m();
  }
  out->f_B = config_.mapping.force_scale * (config_.mapping.R_BD * out->f_D);

  return MostSevere({out->filter_status, out->mapping_status, out->ik_status, out->command_status,
                     out->coupling_status, out->passivity_status});
}

}  // namespace teleop
