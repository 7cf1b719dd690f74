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

TickLog::TickLog(const SerialChain& chain, const PipelineIk* ik) : ik_(ik) {
  columns_.push_back("t");
  AddXyz("stylus", &columns_);
  AddXyz("stylus_filtered", &columns_);
  AddXyz("target", &columns_);
  AddXyz("expected", &columns_);
  AddXyz("ee", &columns_);
  for (const RevoluteJoint& j : chain.joints()) columns_.push_back("q/" + j.name);
  for (const RevoluteJoint& j : chain.joints()) columns_.push_back("q_cmd/" + j.name);
  for (const RevoluteJoint& j : chain.joints()) columns_.push_back("qd/" + j.name);
  for (const RevoluteJoint& j : chain.joints()) columns_.push_back("effort/" + j.name);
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
  if (ik_ == nullptr) return;
  for (std::string& c : ik_->LogColumns(chain)) columns_.push_back(std::move(c));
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
  p = PutJoints(robot.qdot, p);
  p = PutJoints(robot.effort, p);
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
  if (ik_ != nullptr) ik_->FillLog(out, p);
}

}  // namespace teleop::app
