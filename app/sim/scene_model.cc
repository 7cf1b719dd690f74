#include "app/sim/scene_model.h"

#include <algorithm>
#include <cmath>

namespace teleop::app {
namespace {

bool CanCollide(const mjModel& m, int g1, int g2) {
  return (m.geom_contype[g1] & m.geom_conaffinity[g2]) ||
         (m.geom_contype[g2] & m.geom_conaffinity[g1]);
}

}  // namespace

void SpringSolref(double stiffness_n_per_m, double damping_ns_per_m, double invweight0,
                  double solref[2]) {
  // S = k·(1 − d0)·Ã and D = b·(1 − d0)·Ã (scene_model.h)
  const double scale = (1.0 - kSpringImpedance) * invweight0;
  solref[0] = -stiffness_n_per_m * scale;
  solref[1] = -damping_ns_per_m * scale;
}

void ApplyWorld(const WorldConfig& world, mjModel* model) {
  mjModel& m = *model;
  const BoxConfig& box = world.box;
  const int body = RequireId(m, mjOBJ_BODY, "box", "body");
  const int geom = RequireId(m, mjOBJ_GEOM, "box", "geom");
  if (m.geom_type[geom] != mjGEOM_BOX || m.geom_bodyid[geom] != body) {
    throw MujocoLoadError("world.box: the geom 'box' must be a box of the body 'box'");
  }
  if (m.body_weldid[body] != 0) {
    throw MujocoLoadError("world.box: the body 'box' must be fixed to the world (no joints)");
  }

  // place and size it; the geom keeps its offset in the body (zero in models/scene_box.xml)
  for (int k = 0; k < 3; ++k) {
    m.body_pos[3 * body + k] = box.center_m[k] - m.geom_pos[3 * geom + k];
    m.geom_size[3 * geom + k] = 0.5 * box.size_m[k];
  }
  m.geom_rbound[geom] = 0.5 * box.size_m.norm();
  const int top = mj_name2id(&m, mjOBJ_SITE, "box_top");
  if (top >= 0 && m.site_bodyid[top] == body) {
    m.site_pos[3 * top + 0] = m.geom_pos[3 * geom + 0];
    m.site_pos[3 * top + 1] = m.geom_pos[3 * geom + 1];
    m.site_pos[3 * top + 2] = m.geom_pos[3 * geom + 2] + 0.5 * box.size_m.z();
  }

  // the box decides its contacts: friction, condim, solref/solimp on the geoms that touch it
  m.geom_friction[3 * geom] = box.friction;
  int top_priority = 0;
  for (int g = 0; g < m.ngeom; ++g) top_priority = std::max(top_priority, m.geom_priority[g]);
  const int box_priority = m.geom_priority[geom];
  for (int g = 0; g < m.ngeom; ++g) {
    if (g == geom) continue;
    const int b = m.geom_bodyid[g];
    if (m.body_weldid[b] == 0) {
      m.geom_priority[g] = top_priority + 2;  // the floor and the base keep their own parameters
      continue;
    }
    if (!CanCollide(m, g, geom)) continue;
    m.geom_priority[g] = std::max(top_priority, box_priority) + 1;
    m.geom_condim[g] = m.geom_condim[geom];
    for (int k = 0; k < 3; ++k) m.geom_friction[3 * g + k] = m.geom_friction[3 * geom + k];
    if (box.contact == BoxContact::kSpring) {
      const double invweight0 = m.body_invweight0[2 * b] + m.body_invweight0[2 * body];
      SpringSolref(box.stiffness_n_per_m, box.damping_ns_per_m, invweight0,
                   m.geom_solref + mjNREF * g);
      const double solimp[mjNIMP] = {kSpringImpedance, kSpringImpedance, kSpringImpedanceWidth_m,
                                     0.5, 2.0};
      std::copy(solimp, solimp + mjNIMP, m.geom_solimp + mjNIMP * g);
    } else {
      std::copy(m.geom_solref + mjNREF * geom, m.geom_solref + mjNREF * (geom + 1),
                m.geom_solref + mjNREF * g);
      std::copy(m.geom_solimp + mjNIMP * geom, m.geom_solimp + mjNIMP * (geom + 1),
                m.geom_solimp + mjNIMP * g);
    }
  }
}

MjModelPtr LoadSceneModel(const std::string& mjcf_path, const WorldConfig& world, MjcfParts parts) {
  MjModelPtr model = LoadMjcf(mjcf_path, parts);
  ApplyWorld(world, model.get());
  return model;
}

}  // namespace teleop::app
