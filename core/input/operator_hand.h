#pragma once
/// A model of the operator's hand holding the stylus, so force feedback changes the stylus motion
/// and the loop is closed in simulation. The stylus tip (with the hand's effective mass) is pulled
/// toward the intended trace by a spring-damper, and the device's feedback force acts on it:
///
///   m·ẍ = K_h·(x_intended − x) + B_h·(ẋ_intended − ẋ) + f_D
///
/// All in the device frame D [m, m/s, N]; f_D is the force the device applies to the hand.
/// Integrated by semi-implicit Euler; noexcept and allocation-free.

#include <Eigen/Core>
#include <string>

#include "core/status.h"

namespace teleop {

struct OperatorHandParams {
  double mass_kg{0.25};             ///< hand and stylus, moving together
  double stiffness_n_per_m{300.0};  ///< grip stiffness toward the intended trace
  double damping_ns_per_m{5.0};
  std::string Validate() const;
};

class OperatorHand {
 public:
  /// Throws std::invalid_argument if params.Validate() is not empty.
  explicit OperatorHand(const OperatorHandParams& params);

  /// Puts the stylus at p_D, at rest.
  void Reset(const Eigen::Vector3d& p_D);

  /// Advances by dt_s. Non-finite inputs or dt ≤ 0 leave the state unchanged (kNonFiniteInput).
  Status Step(double dt_s, const Eigen::Vector3d& p_intended_D, const Eigen::Vector3d& v_intended_D,
              const Eigen::Vector3d& f_D) noexcept;

  const Eigen::Vector3d& position_D() const { return p_D_; }
  const Eigen::Vector3d& velocity_D() const { return v_D_; }
  const OperatorHandParams& params() const { return params_; }

 private:
  OperatorHandParams params_;
  Eigen::Vector3d p_D_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d v_D_{Eigen::Vector3d::Zero()};
};

}  // namespace teleop
