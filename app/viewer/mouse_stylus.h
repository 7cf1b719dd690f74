#pragma once
/// MouseStylus: the HapticDevice of `master.source: mouse`, a stylus moved by the viewer window's
/// mouse instead of an operator's hand, for trying the chain without a Touch. The window moves
/// the stylus tip in robot axes (what the camera shows); the stylus converts the motion into the
/// device frame D with the scenario's mapping (Δp_D = R_BDᵀ·Δp_B / S, the inverse of the
/// mapping's p_BE = R_BD·(S·p_DS) + p_BD) and keeps the tip within ±workspace_m of where it
/// started on each axis of D: twice the Touch's own reach (its workspace is workspace_m wide),
/// a bound that keeps the target near the arm without cramping a mouse.
///
/// Threads: Move, MoveInRobotFrame, SetClutch, ToggleClutch and Current belong to the window's
/// thread (the one producer); Read and WriteForce to the tick loop's (the one consumer). The
/// pose travels through a LatestValue, so neither waits for the other. The rendered force is
/// clamped to the device limit and kept for figures; the operator sees it in the window.

#include <Eigen/Core>

#include "app/hardware/latest_value.h"
#include "core/haptics/haptic_device.h"

namespace teleop::app {

class MouseStylus final : public HapticDevice {
 public:
  /// `R_BD` and `scale` are the mapping's rotation and motion scale (robot m per stylus m, > 0).
  MouseStylus(const Eigen::Matrix3d& R_BD, double scale, const HapticDeviceSpec& spec);

  // --- the loop's thread ---
  /// The newest pose the window set (at the origin until it sets one); always valid and fresh.
  bool Read(double t_s, StylusSample* out) noexcept override;
  void WriteForce(double t_s, const Eigen::Vector3d& f_D) noexcept override;
  HapticDeviceSpec spec() const override { return spec_; }

  // --- the window's thread ---
  /// Moves the tip by dp_D [m] in the device frame (then clamped to the workspace).
  void Move(const Eigen::Vector3d& dp_D);
  /// Moves the tip so that the target moves by dp_B [m] in robot axes.
  void MoveInRobotFrame(const Eigen::Vector3d& dp_B);
  void SetClutch(bool held);
  void ToggleClutch() { SetClutch(!current_.clutch); }

  struct Pose {
    double p_DS[3];
    bool clutch;
  };
  /// What the window last set.
  const Pose& Current() const { return current_; }

  /// The last force written, clamped [N] (the loop's thread).
  const Eigen::Vector3d& force_D() const { return force_D_; }

 private:
  void Publish() { pose_.Publish(current_); }

  Eigen::Matrix3d R_BD_;
  double scale_;
  HapticDeviceSpec spec_;
  Pose current_{{0.0, 0.0, 0.0}, false};  // the window's copy
  LatestValue<Pose> pose_;                // window → loop
  Pose read_{{0.0, 0.0, 0.0}, false};     // the loop's copy
  Eigen::Vector3d force_D_{Eigen::Vector3d::Zero()};
};

}  // namespace teleop::app
