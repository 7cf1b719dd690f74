#include "app/render/scene_decorations.h"

#include <algorithm>

namespace teleop::app {
namespace {

mjvGeom* NextGeom(mjvScene* scene) {
  return scene->ngeom < scene->maxgeom ? &scene->geoms[scene->ngeom++] : nullptr;
}

// an arrow from `from` along `force`, `metres_per_newton` long per newton (mjv_makeConnector,
// mujoco.h: the geom's other properties come from mjv_initGeom)
void AddArrow(const Eigen::Vector3d& from, const Eigen::Vector3d& force, double metres_per_newton,
              double width_m, const float rgba[4], mjvScene* scene) {
  const double magnitude = force.norm();
  if (magnitude <= 1e-6) return;
  mjvGeom* g = NextGeom(scene);
  if (g == nullptr) return;
  mjv_initGeom(g, mjGEOM_ARROW, nullptr, nullptr, nullptr, rgba);
  const double length = std::min(kArrowMaxLength_m, metres_per_newton * magnitude);
  const Eigen::Vector3d tip = from + length * force / magnitude;
  mjv_makeConnector(g, mjGEOM_ARROW, width_m, from.x(), from.y(), from.z(), tip.x(), tip.y(),
                    tip.z());
  g->category = mjCAT_DECOR;
}

}  // namespace

void AddDecorations(const FrameDecorations& d, mjvScene* scene) {
  if (d.show_target) {
    if (mjvGeom* g = NextGeom(scene)) {
      const mjtNum size[3] = {0.012, 0, 0};
      const mjtNum pos[3] = {d.p_target_B.x(), d.p_target_B.y(), d.p_target_B.z()};
      const float rgba[4] = {0.2f, 0.6f, 1.0f, 0.45f};
      mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, rgba);
      g->category = mjCAT_DECOR;
    }
  }
  if (d.show_contact) {
    const float red[4] = {0.95f, 0.15f, 0.1f, 1.0f};
    AddArrow(d.p_contact_B, d.f_contact_B, kContactArrowMetresPerNewton, 0.008, red, scene);
  }
  if (d.show_feedback) {
    // thinner than the contact arrow, so it stays visible where the two point the same way
    const float orange[4] = {1.0f, 0.65f, 0.0f, 1.0f};
    AddArrow(d.p_contact_B, d.f_feedback_B, kFeedbackArrowMetresPerNewton, 0.005, orange, scene);
  }
}

}  // namespace teleop::app
