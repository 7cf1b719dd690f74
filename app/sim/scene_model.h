#pragma once
/// The simulated scene as a scenario wants it: the compiled MJCF with the scenario's world: edits
/// applied to the model (never to the file). Built once; every run then simulates the const model
/// with an mjData of its own.
///
/// What ApplyWorld edits (MuJoCo 2.2.2, /usr/include/mujoco/mjmodel.h):
///   - body `box`: body_pos = center_m (the box geom sits at its body's origin, as in
///     models/scene_box.xml; the box body must be welded to the world);
///   - geom `box`: geom_size = size_m / 2 (MuJoCo's box size is half-lengths) and geom_rbound, the
///     bounding-sphere radius |size_m / 2| that the broad phase and the narrow-phase early-out
///     test; 2.2 keeps no other per-geom bounds (no AABB fields);
///   - site `box_top` (if present): site_pos = (0, 0, size_m z / 2), the centre of the top face;
///   - the contact parameters of every contact with the box (below).
///
/// Contact parameters. MuJoCo picks a contact's condim, solref, solimp and friction from the geom
/// with the higher geom_priority, and mixes them when priorities tie (MuJoCo documentation,
/// Modeling chapter, "Contact parameters"; friction then is the larger of the two). So that the
/// box alone decides how its contacts behave, every geom of a movable body (body_weldid ≠ 0, i.e.
/// the arm) that can collide with the box gets the box's friction and condim, the box contact's
/// solref/solimp, and a priority above the box's; every geom welded to the world (the floor, the
/// base) gets a priority above those, so the arm's contacts with anything else keep that thing's
/// own MJCF parameters. In the shipped scene all geoms have the same parameters, so with the
/// defaults (contact: mjcf, friction 1) nothing any contact uses changes.
///
/// The stiffness mapping (contact: spring). MuJoCo's soft constraint model (MuJoCo documentation,
/// Computation chapter, "Soft constraints"; Modeling chapter, "Solver parameters"), as 2.2.2
/// computes it per constraint row (mjdata.h efc_KBIP, efc_R, efc_diagApprox, efc_aref):
///   reference acceleration   aref = −B·v − K·d·r        (r = contact dist − margin, < 0 inside)
///   regularizer              R    = (1 − d)/d · Ã        (Ã = efc_diagApprox)
///   constraint force         f    = R⁻¹·(aref − J·a)
/// with d the impedance from solimp and, for the direct form solref = (−S, −D) ("negative
/// solref: direct stiffness and damping"), K = S/dmax² and B = D/dmax. For a contact's normal row
/// Ã = body_invweight0 (translational) of the one body plus that of the other (the box, welded to
/// the world, contributes 0). At static equilibrium nothing accelerates (J·a = 0) and v = 0, so
///   f = K·d²·(−r) / ((1 − d)·Ã)
/// exactly, whatever the true inertia J·M⁻¹·Jᵀ is. With solimp = (d0, d0, …) the impedance is d0 at
/// every depth, and f = S/((1 − d0)·Ã)·p for a penetration p = −r: a linear spring of stiffness
/// k = S/((1 − d0)·Ã); at constant penetration speed the same argument gives a damper
/// b = D/((1 − d0)·Ã). SpringSolref inverts this per touching body: S = k·(1 − d0)·Ã,
/// D = b·(1 − d0)·Ã (the finger links' Ã ≈ 10.1, the gripper bar's ≈ 1.18, so one solref on the box
/// could not give one N/m to both; that is why the touching geoms carry it).
/// What this assumes and means:
///   - k is per contact point. A flat face pressed flat onto the box touches at several points
///     (a box–box contact has up to 4 per face), which share the load: F = Σ k·pᵢ, so the face
///     sinks F/(n·k). A sphere, an edge or a tilted corner touches at one point and sinks F/k.
///   - It is exact at static equilibrium (tests/app/scene_model_test.cc: a resting weight sinks
///     m·g/k, and the arm pressing the box shows fᵢ = k·pᵢ at each contact point). While moving,
///     MuJoCo blends the unconstrained acceleration in by (1 − d0), so the transient is not that
///     of an ideal spring-damper.
///   - Ã is body_invweight0, computed by MuJoCo at qpos0; it does not follow the arm's pose, and it
///     need not: the static force depends on Ã, not on the pose-dependent true inertia.
///   - Friction rows (elliptic cone, impratio) are MuJoCo's; the mapping is about the normal force.

#include <string>

#include "app/sim/mujoco_handles.h"
#include "app/sim/world_config.h"

namespace teleop::app {

/// The impedance of a contact: spring box contact, at every depth (MuJoCo's default dmax).
inline constexpr double kSpringImpedance = 0.95;
/// solimp width of that contact [m] (irrelevant when dmin = dmax; MuJoCo's default).
inline constexpr double kSpringImpedanceWidth_m = 0.001;

/// The direct-form solref (−S, −D) that makes a contact between the fixed box and a body of
/// translational inverse weight `invweight0` (body_invweight0[2·body]) a spring of
/// `stiffness_n_per_m` and a damper of `damping_ns_per_m` per contact point, with solimp
/// (kSpringImpedance, kSpringImpedance, kSpringImpedanceWidth_m, 0.5, 2).
void SpringSolref(double stiffness_n_per_m, double damping_ns_per_m, double invweight0,
                  double solref[2]);

/// Applies `world` to `model` as described above. Throws MujocoLoadError if the model has no body
/// and geom named `box`, the geom is not a box, or the box body is not welded to the world.
void ApplyWorld(const WorldConfig& world, mjModel* model);

/// Loads and compiles `mjcf_path` (LoadMjcf, `parts` of it), then ApplyWorld. Throws
/// MujocoLoadError.
MjModelPtr LoadSceneModel(const std::string& mjcf_path, const WorldConfig& world,
                          MjcfParts parts = MjcfParts::kAll);

}  // namespace teleop::app
