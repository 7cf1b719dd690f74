#pragma once
/// The decorations the video (OffscreenRecorder) and the live window (ViewerWindow) draw on top of
/// a MuJoCo scene, in one place so both pictures agree: a translucent blue sphere at the mapped
/// target, the contact force on the robot as a red arrow and the rendered stylus force, in robot
/// axes, as a thinner orange arrow, both from the end effector. Only mjv_ calls (abstract scene
/// geoms, mujoco.h): no OpenGL context is needed, so it builds without OSMesa and without GLFW.

#include <mujoco/mujoco.h>

#include <Eigen/Core>

namespace teleop::app {

/// What to draw on top of the scene for one frame.
struct FrameDecorations {
  double t_s{0.0};
  bool show_target{false};
  Eigen::Vector3d p_target_B{Eigen::Vector3d::Zero()};
  bool show_contact{false};
  Eigen::Vector3d p_contact_B{Eigen::Vector3d::Zero()};  ///< where both arrows start (the EE)
  Eigen::Vector3d f_contact_B{Eigen::Vector3d::Zero()};  ///< force on the robot [N]
  double feedback_n{0.0};                                ///< |force on the stylus| [N]
  bool show_feedback{false};
  /// The rendered stylus force in robot axes, R_BD·f_D [N]; drawn from p_contact_B.
  Eigen::Vector3d f_feedback_B{Eigen::Vector3d::Zero()};
};

/// Arrow scales: a newton of contact is 15 mm of arrow, a newton at the stylus (a Touch renders
/// at most 3.3 N) 50 mm; both arrows end at 0.3 m.
inline constexpr double kContactArrowMetresPerNewton = 0.015;
inline constexpr double kFeedbackArrowMetresPerNewton = 0.05;
inline constexpr double kArrowMaxLength_m = 0.3;

/// Appends the decorations to `scene` (after mjv_updateScene, before mjr_render) as mjCAT_DECOR
/// geoms; what does not fit in scene->maxgeom is left out. Forces under 1 µN draw no arrow.
void AddDecorations(const FrameDecorations& decorations, mjvScene* scene);

}  // namespace teleop::app
