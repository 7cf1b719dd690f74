#pragma once
/// Seeded synthetic stylus motions in the device frame D [m], as pure functions of time: the
/// operator's intended trace. Kinds:
///   hold                stays at `start_m`
///   line                start_m → end_m and back, minimum-jerk, one leg per `period_s / 2`
///   circle              radius_m about start_m in the plane normal to `axis`, at frequency_hz
///   approach_and_press  start_m → above_m → press_m, holds, → above_m → start_m (minimum jerk),
///                       so that mapped into the robot the target goes into the box top and out
/// Tremor (8–12 Hz physiological tremor: three sines of seeded frequency and phase) and white
/// sensor noise can be added to any kind by TremorParams; the tremor is a function of time, the
/// noise a function of the sample index, so the same seed gives the same trace.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <random>
#include <string>

namespace teleop {

/// The shape of a synthetic trace.
enum class TraceKind { kHold, kLine, kCircle, kApproachAndPress };

struct TremorParams {
  double amplitude_m{0.0};  ///< per axis: three sines of amplitude_m / 3 each [m] (0 = off)
  double min_hz{8.0};
  double max_hz{12.0};
  double noise_m{0.0};  ///< standard deviation of white sensor noise per sample (0 = off)
  std::string Validate() const;
};

struct SyntheticTraceParams {
  TraceKind kind{TraceKind::kHold};
  Eigen::Vector3d start_m{Eigen::Vector3d::Zero()};
  // line
  Eigen::Vector3d end_m{0.05, 0.0, 0.0};
  double period_s{4.0};
  // circle
  double radius_m{0.025};
  double frequency_hz{0.2};
  Eigen::Vector3d axis{0.0, 0.0, 1.0};  ///< circle plane normal (unit)
  // approach_and_press: waypoints and the time spent on each phase
  Eigen::Vector3d above_m{0.0, 0.0, 0.0};
  Eigen::Vector3d press_m{0.0, -0.02, 0.0};
  double start_delay_s{0.5};
  double approach_s{2.0};
  double descend_s{1.5};
  double hold_s{1.5};
  double ascend_s{1.5};
  double retreat_s{1.0};
  TremorParams tremor;
  unsigned seed{7};
  std::string Validate() const;
};

class SyntheticTrace {
 public:
  /// Throws std::invalid_argument if params.Validate() is not empty.
  explicit SyntheticTrace(const SyntheticTraceParams& params);

  /// The intended position (no tremor or noise) and its velocity at t_s [m, m/s].
  Eigen::Vector3d IntendedPosition(double t_s) const;
  Eigen::Vector3d IntendedVelocity(double t_s) const;
  /// IntendedPosition plus tremor (a function of t) [m].
  Eigen::Vector3d TremorPosition(double t_s) const;
  /// TremorPosition plus one draw of sensor noise; advances the noise generator.
  Eigen::Vector3d Sample(double t_s);

  const SyntheticTraceParams& params() const { return params_; }
  /// Time at which the trace has done its motion once (approach_and_press: back at start).
  double duration_s() const;

 private:
  SyntheticTraceParams params_;
  Eigen::Vector3d circle_u_, circle_v_;  // orthonormal basis of the circle plane
  double tremor_hz_[3][3];               // [axis][component]
  double tremor_phase_[3][3];
  std::mt19937_64 noise_rng_;
  std::normal_distribution<double> noise_;
};

}  // namespace teleop
