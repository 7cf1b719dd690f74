#include "core/input/synthetic_trace.h"

#include <cmath>
#include <stdexcept>

namespace teleop {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// minimum-jerk blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ on τ ∈ [0, 1], and ds/dτ
double MinJerk(double tau) { return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau)); }
double MinJerkRate(double tau) { return 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau); }

// where approach_and_press is at t: the phase's end points, its length and progress τ ∈ [0, 1]
struct PressPhase {
  const Eigen::Vector3d* from;
  const Eigen::Vector3d* to;
  double length_s;  // 0 before the start and after the end (at rest)
  double tau;
};

PressPhase FindPressPhase(const SyntheticTraceParams& p, double t_s) {
  const Eigen::Vector3d* from[] = {&p.start_m, &p.above_m, &p.press_m, &p.press_m, &p.above_m};
  const Eigen::Vector3d* to[] = {&p.above_m, &p.press_m, &p.press_m, &p.above_m, &p.start_m};
  const double length[] = {p.approach_s, p.descend_s, p.hold_s, p.ascend_s, p.retreat_s};
  double t = t_s - p.start_delay_s;
  if (t <= 0.0) return {&p.start_m, &p.start_m, 0.0, 0.0};
  for (int k = 0; k < 5; ++k) {
    if (t < length[k]) return {from[k], to[k], length[k], t / length[k]};
    t -= length[k];
  }
  return {&p.start_m, &p.start_m, 0.0, 0.0};
}

bool Positive(double x) { return std::isfinite(x) && x > 0.0; }
bool NonNegative(double x) { return std::isfinite(x) && x >= 0.0; }

}  // namespace

std::string TremorParams::Validate() const {
  if (!NonNegative(amplitude_m) || amplitude_m > 0.01) return "amplitude_m must be in [0, 0.01] m";
  if (!Positive(min_hz) || !Positive(max_hz) || min_hz > max_hz) {
    return "min_hz and max_hz must be > 0 with min_hz <= max_hz";
  }
  if (!NonNegative(noise_m) || noise_m > 0.01) return "noise_m must be in [0, 0.01] m";
  return {};
}

std::string SyntheticTraceParams::Validate() const {
  if (!start_m.allFinite() || !end_m.allFinite() || !above_m.allFinite() || !press_m.allFinite()) {
    return "trace points must be finite";
  }
  if (!Positive(period_s)) return "period_s must be > 0";
  if (!NonNegative(radius_m)) return "radius_m must be >= 0";
  if (!NonNegative(frequency_hz)) return "frequency_hz must be >= 0";
  if (!axis.allFinite() || axis.norm() < 1e-9) return "axis must be a non-zero vector";
  for (double d : {start_delay_s, hold_s}) {
    if (!NonNegative(d)) return "start_delay_s and hold_s must be >= 0";
  }
  for (double d : {approach_s, descend_s, ascend_s, retreat_s}) {
    if (!Positive(d)) return "approach_s, descend_s, ascend_s and retreat_s must be > 0";
  }
  return tremor.Validate();
}

SyntheticTrace::SyntheticTrace(const SyntheticTraceParams& params)
    : params_(params), noise_rng_(params.seed), noise_(0.0, 1.0) {
  if (const std::string error = params_.Validate(); !error.empty()) {
    throw std::invalid_argument("SyntheticTraceParams: " + error);
  }
  // circle plane basis: any unit u ⟂ axis, then v = axis × u
  const Eigen::Vector3d n = params_.axis.normalized();
  const Eigen::Vector3d helper =
      std::abs(n.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  circle_u_ = (helper - helper.dot(n) * n).normalized();
  circle_v_ = n.cross(circle_u_);
  // tremor: three components per axis, seeded frequencies in the band and phases
  std::mt19937_64 rng(params_.seed ^ 0x9e3779b97f4a7c15ull);
  std::uniform_real_distribution<double> hz(params_.tremor.min_hz, params_.tremor.max_hz);
  std::uniform_real_distribution<double> phase(0.0, kTwoPi);
  for (int a = 0; a < 3; ++a) {
    for (int c = 0; c < 3; ++c) {
      tremor_hz_[a][c] = hz(rng);
      tremor_phase_[a][c] = phase(rng);
    }
  }
}

double SyntheticTrace::duration_s() const {
  const SyntheticTraceParams& p = params_;
  switch (p.kind) {
    case TraceKind::kHold:
      return 0.0;
    case TraceKind::kLine:
      return p.period_s;
    case TraceKind::kCircle:
      return p.frequency_hz > 0 ? 1.0 / p.frequency_hz : 0.0;
    case TraceKind::kApproachAndPress:
      return p.start_delay_s + p.approach_s + p.descend_s + p.hold_s + p.ascend_s + p.retreat_s;
  }
  return 0.0;
}

Eigen::Vector3d SyntheticTrace::IntendedPosition(double t_s) const {
  const SyntheticTraceParams& p = params_;
  switch (p.kind) {
    case TraceKind::kHold:
      return p.start_m;
    case TraceKind::kLine: {
      // there and back, each leg a minimum-jerk move
      const double phase = std::fmod(std::max(t_s, 0.0), p.period_s) / (0.5 * p.period_s);
      const double s = phase <= 1.0 ? MinJerk(phase) : 1.0 - MinJerk(phase - 1.0);
      return p.start_m + s * (p.end_m - p.start_m);
    }
    case TraceKind::kCircle: {
      // starts on the circle at start_m + r·u, the centre is start_m
      const double angle = kTwoPi * p.frequency_hz * t_s;
      return p.start_m + p.radius_m * (std::cos(angle) * circle_u_ + std::sin(angle) * circle_v_);
    }
    case TraceKind::kApproachAndPress: {
      const PressPhase phase = FindPressPhase(p, t_s);
      return *phase.from + MinJerk(phase.tau) * (*phase.to - *phase.from);
    }
  }
  return p.start_m;
}

Eigen::Vector3d SyntheticTrace::IntendedVelocity(double t_s) const {
  const SyntheticTraceParams& p = params_;
  switch (p.kind) {
    case TraceKind::kHold:
      return Eigen::Vector3d::Zero();
    case TraceKind::kLine: {
      if (t_s < 0.0) return Eigen::Vector3d::Zero();
      const double leg = 0.5 * p.period_s;
      const double phase = std::fmod(t_s, p.period_s) / leg;
      const double rate = phase <= 1.0 ? MinJerkRate(phase) : -MinJerkRate(phase - 1.0);
      return rate / leg * (p.end_m - p.start_m);
    }
    case TraceKind::kCircle: {
      const double w = kTwoPi * p.frequency_hz;
      const double angle = w * t_s;
      return p.radius_m * w * (-std::sin(angle) * circle_u_ + std::cos(angle) * circle_v_);
    }
    case TraceKind::kApproachAndPress: {
      const PressPhase phase = FindPressPhase(p, t_s);
      if (phase.length_s == 0.0) return Eigen::Vector3d::Zero();
      return MinJerkRate(phase.tau) / phase.length_s * (*phase.to - *phase.from);
    }
  }
  return Eigen::Vector3d::Zero();
}

Eigen::Vector3d SyntheticTrace::TremorPosition(double t_s) const {
  Eigen::Vector3d p = IntendedPosition(t_s);
  const double a = params_.tremor.amplitude_m;
  if (a == 0.0) return p;
  for (int axis = 0; axis < 3; ++axis) {
    for (int c = 0; c < 3; ++c) {
      p[axis] += a / 3.0 * std::sin(kTwoPi * tremor_hz_[axis][c] * t_s + tremor_phase_[axis][c]);
    }
  }
  return p;
}

Eigen::Vector3d SyntheticTrace::Sample(double t_s) {
  Eigen::Vector3d p = TremorPosition(t_s);
  const double sigma = params_.tremor.noise_m;
  if (sigma > 0.0) {
    for (int axis = 0; axis < 3; ++axis) p[axis] += sigma * noise_(noise_rng_);
  }
  return p;
}

}  // namespace teleop
