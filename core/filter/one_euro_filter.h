#pragma once
/// The 1€ filter (Casiez, Roussel, Vogel, "1€ Filter: A Simple Speed-Based Low-Pass Filter for
/// Noisy Input in Interactive Systems", CHI 2012): exponential smoothing whose cutoff rises with
/// the filtered speed, so a still stylus is steady and a fast one does not lag.
///
/// Each sample i ≥ 1, with Te the time since the previous sample:
///   α(fc) = 1 / (1 + τ/Te),  τ = 1 / (2π fc)
///   dxᵢ  = (xᵢ − x̂ᵢ₋₁) / Te              (against the previous FILTERED value)
///   dx̂ᵢ = dx̂ᵢ₋₁ + α(d_cutoff)·(dxᵢ − dx̂ᵢ₋₁)
///   fcᵢ  = min_cutoff + β·|dx̂ᵢ|
///   x̂ᵢ  = x̂ᵢ₋₁ + α(fcᵢ)·(xᵢ − x̂ᵢ₋₁)
/// The first sample (after construction or Reset()) initialises: x̂₀ = x₀, dx̂₀ = 0.
/// The update is written as x̂ + α(x − x̂), the same as the paper's αx + (1 − α)x̂ up to rounding
/// (≤ 2.2e-16 on the reference vectors); this form passes a constant input through exactly.
///
/// Te comes from one of two sources, fixed at construction:
///   - timestamps: the caller passes t_s [s] with every sample and Te = tᵢ − tᵢ₋₁; a timestamp
///     not after the previous one is rejected (kStaleInput).
///   - a fixed rate [Hz]: Te = 1/rate_hz, the caller passes no time (the reference
///     implementation's "freq, no timestamps").
///
/// The per-sample calls are noexcept, allocate nothing and never throw. A rejected sample
/// (non-finite x or t, a stale timestamp, a call for the other time source) leaves the state
/// untouched and writes the last good output; before the first accepted sample there is none and
/// the output is left as it was.

#include <Eigen/Core>
#include <string>

#include "core/status.h"

namespace teleop {

/// Parameters of one 1€ filter. β multiplies a speed, so it depends on the unit of x: β for a
/// position in metres is 1000 × β for the same signal in millimetres.
struct OneEuroParams {
  double min_cutoff_hz{1.0};  ///< cutoff at rest; lower = less jitter, more lag
  double beta{0.007};         ///< cutoff gained per unit/s of filtered speed [Hz·s/unit]
  double d_cutoff_hz{1.0};    ///< cutoff of the derivative low-pass
  /// Empty if valid, otherwise what is wrong.
  std::string Validate() const;
};

/// A scalar 1€ filter.
class OneEuroFilter {
 public:
  /// Timestamped filter: call Filter(t_s, x, &x_hat). Throws std::invalid_argument if
  /// params.Validate() is not empty.
  explicit OneEuroFilter(const OneEuroParams& params = {});
  /// Fixed-rate filter: call Filter(x, &x_hat), Te = 1/rate_hz. Throws std::invalid_argument if
  /// params.Validate() is not empty or rate_hz is not finite and > 0.
  OneEuroFilter(const OneEuroParams& params, double rate_hz);

  /// Filters the sample x taken at t_s [s] (timestamped filter only). Writes x̂ to *x_hat.
  /// kNonFiniteInput for a NaN/inf x or t_s, kStaleInput if t_s is not after the previous
  /// accepted sample, kFailed on a fixed-rate filter.
  Status Filter(double t_s, double x, double* x_hat) noexcept;
  /// Filters the next sample x, 1/rate_hz after the previous one (fixed-rate filter only).
  /// kNonFiniteInput for a NaN/inf x, kFailed on a timestamped filter.
  Status Filter(double x, double* x_hat) noexcept;
  /// Forgets every sample: the next one initialises the filter again.
  void Reset() noexcept;

  const OneEuroParams& params() const { return params_; }
  /// The fixed rate [Hz], or 0 for a timestamped filter.
  double rate_hz() const { return rate_hz_; }
  /// True once a sample has been accepted since construction or Reset().
  bool initialized() const { return initialized_; }
  /// The last output x̂ (0 before the first sample).
  double value() const { return x_hat_; }
  /// The last filtered derivative dx̂ [unit/s].
  double derivative() const { return dx_hat_; }
  /// The last unfiltered derivative dx = (x − x̂ prev)/Te [unit/s].
  double instantaneous_derivative() const { return dx_; }
  /// The last cutoff fc [Hz].
  double cutoff_hz() const { return cutoff_hz_; }
  /// The last smoothing factor α(fc). At the first sample of a timestamped filter there is no Te
  /// yet and it is 1 (the sample passes through); a fixed-rate filter reports α(min_cutoff).
  double alpha() const { return alpha_; }

 private:
  Status Update(double x, double te_s, double* x_hat) noexcept;

  OneEuroParams params_;
  double rate_hz_{0.0};
  bool initialized_{false};
  double last_t_s_{0.0};
  double x_hat_{0.0};
  double dx_{0.0};
  double dx_hat_{0.0};
  double cutoff_hz_{0.0};
  double alpha_{0.0};
};

/// How OneEuroFilter3 sets its cutoff.
enum class OneEuroVectorMode {
  /// Every axis is an independent scalar 1€ filter (the reference behaviour): each axis' cutoff
  /// follows that axis' own speed.
  kPerAxis,
  /// One cutoff for all axes, fc = min_cutoff + β·‖dx̂‖, driven by the norm of the filtered
  /// velocity vector (each axis' derivative is low-passed as usual). All axes are smoothed by the
  /// same α, so a motion is not bent toward the axis that moves least, and the result does not
  /// depend on how the frame is rotated.
  kSharedCutoff,
};

struct OneEuroParams3 {
  OneEuroParams axis;  ///< the same parameters on every axis
  OneEuroVectorMode mode{OneEuroVectorMode::kPerAxis};
  /// Empty if valid, otherwise what is wrong.
  std::string Validate() const;
};

/// A 1€ filter on a 3-vector (a stylus position). The time source, the contracts and the
/// rejections are those of OneEuroFilter; a vector with any non-finite component is rejected as
/// a whole. In kPerAxis mode the outputs equal three OneEuroFilters fed one axis each, bit for
/// bit.
class OneEuroFilter3 {
 public:
  /// Timestamped filter. Throws std::invalid_argument if params.Validate() is not empty.
  explicit OneEuroFilter3(const OneEuroParams3& params = {});
  /// Fixed-rate filter, Te = 1/rate_hz. Throws std::invalid_argument on bad params or rate.
  OneEuroFilter3(const OneEuroParams3& params, double rate_hz);

  /// See OneEuroFilter::Filter(t_s, x, x_hat).
  Status Filter(double t_s, const Eigen::Vector3d& x, Eigen::Vector3d* x_hat) noexcept;
  /// See OneEuroFilter::Filter(x, x_hat).
  Status Filter(const Eigen::Vector3d& x, Eigen::Vector3d* x_hat) noexcept;
  void Reset() noexcept;

  const OneEuroParams3& params() const { return params_; }
  double rate_hz() const { return rate_hz_; }
  bool initialized() const { return initialized_; }
  const Eigen::Vector3d& value() const { return x_hat_; }
  const Eigen::Vector3d& derivative() const { return dx_hat_; }
  const Eigen::Vector3d& instantaneous_derivative() const { return dx_; }
  /// Per axis; in kSharedCutoff mode the three entries are equal.
  const Eigen::Vector3d& cutoff_hz() const { return cutoff_hz_; }
  const Eigen::Vector3d& alpha() const { return alpha_; }

 private:
  Status Update(const Eigen::Vector3d& x, double te_s, Eigen::Vector3d* x_hat) noexcept;

  OneEuroParams3 params_;
  double rate_hz_{0.0};
  bool initialized_{false};
  double last_t_s_{0.0};
  Eigen::Vector3d x_hat_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d dx_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d dx_hat_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d cutoff_hz_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d alpha_{Eigen::Vector3d::Zero()};
};

}  // namespace teleop
