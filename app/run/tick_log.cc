#include "app/run/tick_log.h"

namespace teleop::app {
namespace {

void AddXyz(const std::string& group, std::vector<std::string>* columns) {
  for (const char* axis : {"x", "y", "z"}) columns->push_back(group + "/" + axis);
}

double* PutXyz(const Eigen::Vector3d& v, double* p) {
  for (int i = 0; i < 3; ++i) *p++ = v[i];
  return p;
}

double* PutJoints(const JointVector& q, double* p) {
  for (int i = 0; i < kNumArmJoints; ++i) *p++ = q[i];
  return p;
}

}  // namespace

TickLog::TickLog(const SerialChain& chain, bool seiko) : seiko_(seiko) {
  columns_.push_back("t");
  AddXyz("stylus", &columns_);
  AddXyz("stylus_filtered", &columns_);
  AddXyz("target", &columns_);
  AddXyz("expected", &columns_);
  AddXyz("ee", &columns_);
  for (const RevoluteJoint& j : chain.joints()) columns_.push_back("q/" + j.name);
  for (const RevoluteJoint& j : chain.joints()) columns_.push_back("q_cmd/" + j.name);
  for (const char* c : {"contact/fx", "contact/fy", "contact/fz", "contact/in"}) {
    columns_.push_back(c);
  }
  AddXyz("feedback", &columns_);
  AddXyz("feedback_raw", &columns_);
  for (const char* c :
       {"feedback/saturated", "feedback/ramp", "clutch", "fresh", "ik/sigma_min", "status/filter",
        "status/mapping", "status/ik", "status/command", "status/coupling"}) {
    columns_.push_back(c);
  }
  if (!seiko_) return;
  for (const RevoluteJoint& j : chain.joints()) columns_.push_back("seiko/q/" + j.name);
  for (const RevoluteJoint& j : chain.joints()) columns_.push_back("seiko/tau/" + j.name);
  AddXyz("seiko/lambda", &columns_);
  for (const char* c : {"seiko/target_n", "seiko/request_n", "seiko/measured_n", "seiko/contact",
                        "seiko/depth_m", "seiko/residual_n_m"}) {
    columns_.push_back(c);
  }
}

void TickLog::Fill(const StylusSample& sample, const RobotState& robot, const PipelineOutput& out,
                   double* row) const noexcept {
  double* p = row;
  *p++ = out.t_s;
  p = PutXyz(sample.p_DS, p);
  p = PutXyz(out.p_DS_filtered, p);
  p = PutXyz(out.X_BE_target.translation(), p);
  p = PutXyz(out.p_BE_expected, p);
  p = PutXyz(robot.X_BE.translation(), p);
  p = PutJoints(robot.q, p);
  p = PutJoints(out.command.q_goal, p);
  p = PutXyz(robot.f_contact_B, p);
  *p++ = robot.in_contact ? 1.0 : 0.0;
  p = PutXyz(out.f_D, p);
  p = PutXyz(out.f_D_raw, p);
  *p++ = out.saturated ? 1.0 : 0.0;
  *p++ = out.ramp;
  *p++ = sample.clutch ? 1.0 : 0.0;
  *p++ = out.fresh ? 1.0 : 0.0;
  *p++ = out.ik_sigma_min;
  for (const Status* s : {&out.filter_status, &out.mapping_status, &out.ik_status,
                          &out.command_status, &out.coupling_status}) {
    *p++ = static_cast<double>(s->code);
  }
  if (!seiko_) return;
  p = PutJoints(out.seiko.q_d, p);
  p = PutJoints(out.seiko.tau_d, p);
  p = PutXyz(out.seiko.lambda_C, p);
  *p++ = out.seiko_target_n;
  *p++ = out.seiko_contact.target_normal_force_n;
  *p++ = out.seiko_measured_n;
  *p++ = out.seiko_contact.enabled ? 1.0 : 0.0;
  *p++ = out.seiko_depth_m;
  *p++ = out.seiko.equilibrium_residual_n_m;
}

}  // namespace teleop::app
