#pragma once
/// The viewer's camera arithmetic, free of GLFW and OpenGL so it can be tested: how a pointer drag
/// in the window becomes a stylus motion in robot axes, and the order Tab cycles the cameras in.
///
/// Drag: MuJoCo's OpenGL camera (mjvGLCamera, mjvisualize.h: pos, forward, up, frustum_near,
/// frustum_top, frustum_bottom, all in the scene's world, here the robot base B) sees, at a depth
/// d along `forward`, a slab (frustum_top − frustum_bottom)·d/frustum_near metres high across the
/// viewport's height. A drag of (dx, dy) pixels (screen y down) therefore moves a point at that
/// depth by scale·(dx·right − dy·up), scale = that height / viewport pixels, right = forward × up:
/// the point stays under the pointer.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>

namespace teleop::app {

/// The eye of the scene's camera, in B (from mjvScene::camera[0] after mjv_updateScene).
struct CameraEye {
  Eigen::Vector3d pos{Eigen::Vector3d::Zero()};
  Eigen::Vector3d forward{Eigen::Vector3d::UnitX()};  ///< unit
  Eigen::Vector3d up{Eigen::Vector3d::UnitZ()};       ///< unit, orthogonal to forward
  double frustum_near{0.0};                           ///< [m]; 0: no scene drawn yet
  double frustum_top{0.0};
  double frustum_bottom{0.0};
};

/// The motion dp_B [m] that keeps `p_B` (the target) under a pointer dragged by (dx_px, dy_px)
/// screen pixels in a viewport `viewport_height_px` high (screen y grows downwards). A point
/// closer than the near plane is taken at the near plane. Zero if the eye or viewport is unset.
inline Eigen::Vector3d ImagePlaneDrag(const CameraEye& eye, const Eigen::Vector3d& p_B,
                                      double dx_px, double dy_px, double viewport_height_px) {
  if (eye.frustum_near <= 0.0 || viewport_height_px <= 0.0) return Eigen::Vector3d::Zero();
  const double depth = std::max(eye.frustum_near, (p_B - eye.pos).dot(eye.forward));
  const double metres_per_px =
      (eye.frustum_top - eye.frustum_bottom) / eye.frustum_near * depth / viewport_height_px;
  const Eigen::Vector3d right = eye.forward.cross(eye.up);
  return metres_per_px * (dx_px * right - dy_px * eye.up);
}

/// A wheel notch with Ctrl held moves the stylus this far along the view direction.
inline constexpr double kDepthPerNotch_m = 0.01;

/// The motion dp_B [m] for `notches` wheel notches (GLFW's scroll yoffset; + moves into the scene).
inline Eigen::Vector3d DepthDrag(const CameraEye& eye, double notches) {
  return kDepthPerNotch_m * notches * eye.forward;
}

/// Tab's order: the free camera (-1), then the model's named cameras 0 … ncam−1, then the free one
/// again; `step` +1 forwards (Tab), −1 backwards (Shift+Tab).
inline int NextCamera(int current, int ncam, int step) {
  const int n = ncam + 1;  // the free camera and the named ones
  return ((current + 1 + step) % n + n) % n - 1;
}

}  // namespace teleop::app
