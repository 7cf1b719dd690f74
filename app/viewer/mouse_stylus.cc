#include "app/viewer/mouse_stylus.h"

#include <algorithm>
#include <cmath>

#include "core/haptics/saturate_norm.h"

namespace teleop::app {

MouseStylus::MouseStylus(const Eigen::Matrix3d& R_BD, double scale, const HapticDeviceSpec& spec)
    : R_BD_(R_BD), scale_(scale), spec_(spec) {
  Publish();
}

bool MouseStylus::Read(double t_s, StylusSample* out) noexcept {
  pose_.Read(&read_);
  *out = StylusSample{};
  out->t_s = t_s;  // the pointer is where it is now: never stale
  out->p_DS = Eigen::Vector3d(read_.p_DS[0], read_.p_DS[1], read_.p_DS[2]);
  out->clutch = read_.clutch;
  out->valid = true;
  return true;
}

void MouseStylus::WriteForce(double /*t_s*/, const Eigen::Vector3d& f_D) noexcept {
  // nothing to render on a mouse; the force is checked as a device would and shown by the window
  force_D_ = f_D.allFinite() ? f_D : Eigen::Vector3d::Zero();
  SaturateNorm(spec_.max_force_n, &force_D_);
}

void MouseStylus::Move(const Eigen::Vector3d& dp_D) {
  if (!dp_D.allFinite()) return;
  for (int i = 0; i < 3; ++i) {
    const double limit = spec_.workspace_m[i];
    current_.p_DS[i] = std::clamp(current_.p_DS[i] + dp_D[i], -limit, limit);
  }
  Publish();
}

void MouseStylus::MoveInRobotFrame(const Eigen::Vector3d& dp_B) {
  // the inverse of the mapping's p_B = R_BD·(S·p_D) + p_BD, for a displacement
  Move(R_BD_.transpose() * dp_B / scale_);
}

void MouseStylus::SetClutch(bool held) {
  current_.clutch = held;
  Publish();
}

}  // namespace teleop::app
