#include "core/ik/pipeline_ik.h"

#include "core/dynamics/gravity.h"

namespace teleop {
namespace {

void AddXyz(const std::string& group, std::vector<std::string>* columns) {
  for (const char* axis : {"x", "y", "z"}) columns->push_back(group + "/" + axis);
}

}  // namespace

// ---- resolved rate -------------------------------------------------------------------------

ResolvedRatePipelineIk::ResolvedRatePipelineIk(const SerialChain& chain,
                                               const ResolvedRateStageParams& params)
    : chain_(chain), params_(params), ik_(chain, params.ik) {}

void ResolvedRatePipelineIk::Reset(const JointVector& /*q_ik*/) noexcept {}

Status ResolvedRatePipelineIk::Step(const PipelineIkInput& input, JointVector* q_next,
                                    PipelineOutput* /*out*/) noexcept {
  IkProblem problem;
  problem.dt_s = input.dt_s;
  problem.q = input.q_ik;
  problem.X_BE_target = input.X_BE_target;
  problem.position_only = params_.position_only;
  problem.V_BE_feedforward = input.V_BE_feedforward;
  if (params_.feedback == IkFeedback::kMeasured) {
    problem.X_BE_measured = input.robot->X_BE;
    problem.error_from_measured = true;
  }
  return ik_.Solve(problem, q_next);
}

JointVector ResolvedRatePipelineIk::FeedForwardTorque(const JointVector& q_ik) const noexcept {
  JointVector torque = JointVector::Zero();
  if (params_.gravity_compensation) torque += GravityTorques(chain_, q_ik, params_.gravity_B);
  return torque;
}

void ResolvedRatePipelineIk::Report(PipelineOutput* out) const noexcept {
  out->ik_sigma_min = ik_.diagnostics().sigma_min;
}

std::vector<std::string> ResolvedRatePipelineIk::LogColumns(const SerialChain& /*chain*/) const {
  return {};
}

double* ResolvedRatePipelineIk::FillLog(const PipelineOutput& /*out*/, double* row) const noexcept {
  return row;
}

// ---- SEIKO ---------------------------------------------------------------------------------

SeikoPipelineIk::SeikoPipelineIk(const SerialChain& chain, const SeikoParams& params,
                                 const SeikoContactSwitchParams& contact,
                                 const Eigen::Vector3d& gravity_B)
    : chain_(chain), seiko_(chain, params), contact_(contact), gravity_B_(gravity_B) {}

void SeikoPipelineIk::Reset(const JointVector& q_ik) noexcept {
  seiko_.Reset(q_ik);
  contact_.Reset();
  tau_ = GravityTorques(chain_, q_ik, gravity_B_);
}

Status SeikoPipelineIk::Step(const PipelineIkInput& input, JointVector* q_next,
                             PipelineOutput* out) noexcept {
  contact_.Update(input.dt_s, *input.robot, input.X_BE_target.translation(), seiko_.lambda_C().z(),
                  &out->seiko_contact);
  const Status status = seiko_.Step(input.X_BE_target, out->seiko_contact, &out->seiko);
  *q_next = out->seiko.q_d;
  if (status.ok()) tau_ = out->seiko.tau_d;
  return status;
}

JointVector SeikoPipelineIk::FeedForwardTorque(const JointVector& /*q_ik*/) const noexcept {
  return tau_;
}

void SeikoPipelineIk::Report(PipelineOutput* out) const noexcept {
  // SEIKO has no DLS: its σ_min column reads 0
  out->ik_sigma_min = 0.0;
  out->seiko_depth_m = contact_.depth_m();
  out->seiko_target_n = contact_.target_normal_force_n();
  out->seiko_measured_n = contact_.measured_normal_force_n();
}

std::vector<std::string> SeikoPipelineIk::LogColumns(const SerialChain& chain) const {
  std::vector<std::string> columns;
  for (const RevoluteJoint& j : chain.joints()) columns.push_back("seiko/q/" + j.name);
  for (const RevoluteJoint& j : chain.joints()) columns.push_back("seiko/tau/" + j.name);
  AddXyz("seiko/lambda", &columns);
  for (const char* c : {"seiko/target_n", "seiko/request_n", "seiko/measured_n", "seiko/contact",
                        "seiko/depth_m", "seiko/residual_n_m"}) {
    columns.push_back(c);
  }
  return columns;
}

double* SeikoPipelineIk::FillLog(const PipelineOutput& out, double* p) const noexcept {
  for (int i = 0; i < kNumArmJoints; ++i) *p++ = out.seiko.q_d[i];
  for (int i = 0; i < kNumArmJoints; ++i) *p++ = out.seiko.tau_d[i];
  for (int i = 0; i < 3; ++i) *p++ = out.seiko.lambda_C[i];
  *p++ = out.seiko_target_n;
  *p++ = out.seiko_contact.target_normal_force_n;
  *p++ = out.seiko_measured_n;
  *p++ = out.seiko_contact.enabled ? 1.0 : 0.0;
  *p++ = out.seiko_depth_m;
  *p++ = out.seiko.equilibrium_residual_n_m;
  return p;
}

}  // namespace teleop
