#pragma once
/// The scene a scenario simulates, as far as a user changes it without editing an MJCF: today the
/// fixed box the arm presses (world: in a scenario file). LoadSceneModel (app/sim/scene_model.h)
/// applies it to the compiled model; the defaults are the box of models/scene_box.xml, so a
/// scenario without world: simulates exactly that file.

#include <Eigen/Core>
#include <cmath>
#include <string>

namespace teleop::app {

/// world.box.contact: how the box's contacts are made soft.
enum class BoxContact {
  /// The solref/solimp written on the box geom in the MJCF (models/scene_box.xml: MuJoCo's
  /// defaults, solref 0.02 1, solimp 0.9 0.95 0.001). It has no single stiffness in N/m: MuJoCo's
  /// impedance rises from 0.9 to 0.95 over the first millimetre and the force per millimetre
  /// depends on the touching body (scene_model.h).
  kMjcf,
  /// A linear spring-damper per contact point: stiffness_n_per_m and damping_ns_per_m.
  kSpring,
};

struct BoxConfig {
  /// Centre of the box in the world frame (= base_link, at the world origin) [m].
  Eigen::Vector3d center_m{0.40, 0.0, 0.05};
  /// Full edge lengths along the world axes [m] (MuJoCo's geom size is half of these).
  Eigen::Vector3d size_m{0.10, 0.10, 0.10};
  /// kSpring when stiffness_n_per_m or damping_ns_per_m is given in the scenario.
  BoxContact contact{BoxContact::kMjcf};
  /// kSpring: static normal force per metre of penetration at each contact point [N/m]. The
  /// default matches the MJCF's contact at the finger pads beyond 1 mm of penetration (≈ 4.9e3).
  double stiffness_n_per_m{5000.0};
  /// kSpring: normal force per m/s of penetration speed at each contact point [N·s/m] (the MJCF's
  /// at the finger pads: ≈ 2e2).
  double damping_ns_per_m{200.0};
  /// Coulomb (sliding) friction coefficient of every contact with the box. The box's contacts are
  /// condim 3, which uses only this one (MuJoCo's torsional and rolling coefficients stay the
  /// MJCF's and have no effect).
  double friction{1.0};
};

struct WorldConfig {
  BoxConfig box;

  /// The base's footprint on the floor, from models/vx300s/vx300s.xml (geom base_plate, pos
  /// −0.035 0 0.003, half sizes 0.09 0.075) plus 1 cm: the box may not overlap it.
  static constexpr double kBaseMinX_m = -0.135, kBaseMaxX_m = 0.065, kBaseHalfY_m = 0.085;

  /// Empty if valid, otherwise what is wrong: sizes finite and > 0, the centre finite, the box's
  /// bottom at or above the floor (z = 0), its footprint clear of the robot's base.
  std::string Validate() const {
    const BoxConfig& b = box;
    if (!b.center_m.allFinite() || !b.size_m.allFinite()) return "box: expected finite numbers";
    if ((b.size_m.array() <= 0.0).any()) return "box.size_m: every edge must be > 0";
    const Eigen::Vector3d lo = b.center_m - 0.5 * b.size_m, hi = b.center_m + 0.5 * b.size_m;
    if (lo.z() < -1e-9) {
      return "box: its bottom (center_m z − size_m z / 2 = " + std::to_string(lo.z()) +
             " m) is below the floor (z = 0)";
    }
    if (lo.x() < kBaseMaxX_m && hi.x() > kBaseMinX_m && lo.y() < kBaseHalfY_m &&
        hi.y() > -kBaseHalfY_m) {
      return "box: overlaps the robot's base (x in [-0.135, 0.065], y in [-0.085, 0.085] m)";
    }
    if (!(std::isfinite(b.stiffness_n_per_m) && b.stiffness_n_per_m > 0.0)) {
      return "box.stiffness_n_per_m: expected a number > 0";
    }
    if (!(std::isfinite(b.damping_ns_per_m) && b.damping_ns_per_m >= 0.0)) {
      return "box.damping_ns_per_m: expected a number >= 0";
    }
    if (!(std::isfinite(b.friction) && b.friction >= 0.0)) {
      return "box.friction: expected a number >= 0";
    }
    return "";
  }
};

}  // namespace teleop::app
