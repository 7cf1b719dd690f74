#include "app/sources/simulated_stylus.h"

#include <stdexcept>

#include "core/haptics/saturate_norm.h"

namespace teleop::app {

SimulatedStylus::SimulatedStylus(std::unique_ptr<SyntheticTrace> trace,
                                 std::unique_ptr<StylusSource> recording,
                                 const OperatorHandParams* hand, const HapticDeviceSpec& spec)
    : trace_(std::move(trace)), recording_(std::move(recording)), spec_(spec) {
  if ((trace_ == nullptr) == (recording_ == nullptr)) {
    throw std::invalid_argument("SimulatedStylus: give exactly one of a trace and a recording");
  }
  if (const std::string error = spec_.Validate(); !error.empty()) {
    throw std::invalid_argument("HapticDeviceSpec: " + error);
  }
  if (hand != nullptr) hand_ = std::make_unique<OperatorHand>(*hand);
}

bool SimulatedStylus::Read(double t_s, StylusSample* out) noexcept {
  // the intention at t: where the operator means the stylus to be (tremor included), how fast
  StylusSample sample;
  Eigen::Vector3d v_intended = Eigen::Vector3d::Zero();
  if (trace_) {
    sample.p_DS = trace_->TremorPosition(t_s);
    v_intended = trace_->IntendedVelocity(t_s);
  } else {
    if (!recording_->Read(t_s, &sample)) {
      out->valid = false;
      return false;
    }
    if (started_ && t_s > t_previous_s_) {
      v_intended = (sample.p_DS - p_recorded_previous_) / (t_s - t_previous_s_);
    }
    p_recorded_previous_ = sample.p_DS;
  }
  const Eigen::Vector3d p_intended = sample.p_DS;

  // with the operator model the stylus is where the hand is, moved by grip and rendered force
  if (hand_) {
    if (!started_) hand_->Reset(p_intended);
    if (started_ && t_s > t_previous_s_) {
      hand_->Step(t_s - t_previous_s_, p_intended, v_intended, f_D_);
    }
    sample.p_DS = hand_->position_D();
  }
  // the sensor adds its noise to whatever the stylus does
  if (trace_) sample.p_DS += trace_->Sample(t_s) - trace_->TremorPosition(t_s);
  started_ = true;
  t_previous_s_ = t_s;

  sample.t_s = t_s;
  sample.valid = true;
  // a synthetic intention has an exact velocity; the hand's own velocity replaces it
  if (trace_) {
    sample.v_DS = hand_ ? hand_->velocity_D() : v_intended;
    sample.has_velocity = true;
  }
  *out = sample;
  return true;
}

void SimulatedStylus::WriteForce(double /*t_s*/, const Eigen::Vector3d& f_D) noexcept {
  f_D_ = f_D.allFinite() ? f_D : Eigen::Vector3d::Zero();
  SaturateNorm(spec_.max_force_n, &f_D_);
}

}  // namespace teleop::app
