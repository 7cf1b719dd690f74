#pragma once
/// SimulatedStylus: the HapticDevice of a headless run. The operator's intention is a synthetic
/// trace or a recording; without the operator model the stylus follows the intention exactly (plus
/// sensor noise) and the rendered force only gets recorded; with it, the stylus is the operator
/// hand (core/input/operator_hand.h) pulled toward the intention while the rendered force pushes
/// it, so force feedback changes the motion — the closed bilateral loop.

#include <memory>
#include <random>

#include "core/haptics/haptic_device.h"
#include "core/input/operator_hand.h"
#include "core/input/synthetic_trace.h"

namespace teleop::app {

class SimulatedStylus final : public HapticDevice {
 public:
  /// `intention` supplies the intended stylus motion (SyntheticTrace positions and velocities when
  /// `trace` is set; otherwise `recording` samples). Exactly one of them must be non-null.
  /// `hand` enables the operator model. Throws std::invalid_argument on bad parameters.
  SimulatedStylus(std::unique_ptr<SyntheticTrace> trace, std::unique_ptr<StylusSource> recording,
                  const OperatorHandParams* hand, const HapticDeviceSpec& spec);

  bool Read(double t_s, StylusSample* out) noexcept override;
  void WriteForce(double t_s, const Eigen::Vector3d& f_D) noexcept override;
  HapticDeviceSpec spec() const override { return spec_; }

  /// The last force written (clamped) [N].
  const Eigen::Vector3d& force_D() const { return f_D_; }

 private:
  std::unique_ptr<SyntheticTrace> trace_;
  std::unique_ptr<StylusSource> recording_;
  std::unique_ptr<OperatorHand> hand_;
  HapticDeviceSpec spec_;
  Eigen::Vector3d f_D_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d p_recorded_previous_{Eigen::Vector3d::Zero()};
  double t_previous_s_{0.0};
  bool started_{false};
};

}  // namespace teleop::app
