#include "core/filter/one_euro_filter.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace teleop {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

constexpr Status kNonFiniteSample{StatusCode::kNonFiniteInput, "the sample is NaN or inf"};
constexpr Status kNonFiniteTime{StatusCode::kNonFiniteInput, "the timestamp t_s is NaN or inf"};
constexpr Status kStaleTime{StatusCode::kStaleInput,
                            "the timestamp t_s is not after the previous sample's"};
constexpr Status kNeedsTime{StatusCode::kFailed,
                            "a timestamped 1€ filter needs t_s: call Filter(t_s, x, x_hat)"};
constexpr Status kHasRate{StatusCode::kFailed,
                          "a fixed-rate 1€ filter takes no t_s: call Filter(x, x_hat)"};
constexpr Status kOverflow{StatusCode::kFailed,
                           "the update overflowed (Te too small or x too large); sample rejected"};

std::string Expected(const char* field, const char* rule, double value) {
  char message[160];
  std::snprintf(message, sizeof(message), "%s must be %s, got %g", field, rule, value);
  return message;
}

void RequireValid(const char* type, const std::string& error) {
  if (!error.empty()) throw std::invalid_argument(std::string(type) + ": " + error);
}

void RequireRate(const char* type, double rate_hz) {
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) {
    throw std::invalid_argument(std::string(type) + ": " +
                                Expected("rate_hz", "finite and > 0 Hz", rate_hz));
  }
}

// the smoothing factor of a first-order low-pass with cutoff fc sampled every Te
double Alpha(double cutoff_hz, double te_s) {
  const double tau_s = 1.0 / (kTwoPi * cutoff_hz);
  return 1.0 / (1.0 + tau_s / te_s);
}

double LowPass(double previous, double x, double alpha) {
  return previous + alpha * (x - previous);
}

// Te of a timestamped sample, or why the sample is rejected
Status PeriodFromTimestamp(bool initialized, double last_t_s, double t_s, double* te_s) {
  if (!std::isfinite(t_s)) return kNonFiniteTime;
  if (!initialized) {
    *te_s = 0.0;  // the first sample initialises and needs no period
    return Status::Ok();
  }
  if (!(t_s > last_t_s)) return kStaleTime;
  *te_s = t_s - last_t_s;
  return Status::Ok();
}

}  // namespace

std::string OneEuroParams::Validate() const {
  if (!(std::isfinite(min_cutoff_hz) && min_cutoff_hz > 0.0)) {
    return Expected("min_cutoff_hz", "finite and > 0 Hz", min_cutoff_hz);
  }
  if (!(std::isfinite(beta) && beta >= 0.0)) return Expected("beta", "finite and >= 0", beta);
  if (!(std::isfinite(d_cutoff_hz) && d_cutoff_hz > 0.0)) {
    return Expected("d_cutoff_hz", "finite and > 0 Hz", d_cutoff_hz);
  }
  return {};
}

std::string OneEuroParams3::Validate() const {
  if (const std::string error = axis.Validate(); !error.empty()) return "axis." + error;
  if (mode != OneEuroVectorMode::kPerAxis && mode != OneEuroVectorMode::kSharedCutoff) {
    return "mode must be kPerAxis or kSharedCutoff";
  }
  return {};
}

// ---- scalar ----

OneEuroFilter::OneEuroFilter(const OneEuroParams& params) : params_(params) {
  RequireValid("OneEuroParams", params_.Validate());
}

OneEuroFilter::OneEuroFilter(const OneEuroParams& params, double rate_hz)
    : params_(params), rate_hz_(rate_hz) {
  RequireValid("OneEuroParams", params_.Validate());
  RequireRate("OneEuroFilter", rate_hz);
}

Status OneEuroFilter::Filter(double t_s, double x, double* x_hat) noexcept {
  Status status = rate_hz_ > 0.0 ? kHasRate : Status::Ok();
  double te_s = 0.0;
  if (status.ok()) status = PeriodFromTimestamp(initialized_, last_t_s_, t_s, &te_s);
  if (status.ok()) status = Update(x, te_s, x_hat);
  if (status.ok()) {
    last_t_s_ = t_s;
  } else if (initialized_) {
    *x_hat = x_hat_;
  }
  return status;
}

Status OneEuroFilter::Filter(double x, double* x_hat) noexcept {
  const Status status = rate_hz_ > 0.0 ? Update(x, 1.0 / rate_hz_, x_hat) : kNeedsTime;
  if (!status.ok() && initialized_) *x_hat = x_hat_;
  return status;
}

void OneEuroFilter::Reset() noexcept {
  initialized_ = false;
  last_t_s_ = x_hat_ = dx_ = dx_hat_ = cutoff_hz_ = alpha_ = 0.0;
}

Status OneEuroFilter::Update(double x, double te_s, double* x_hat) noexcept {
  if (!std::isfinite(x)) return kNonFiniteSample;
  if (!initialized_) {
    initialized_ = true;
    x_hat_ = x;
    dx_ = dx_hat_ = 0.0;
    cutoff_hz_ = params_.min_cutoff_hz;
    alpha_ = te_s > 0.0 ? Alpha(cutoff_hz_, te_s) : 1.0;
    *x_hat = x_hat_;
    return Status::Ok();
  }
  // the speed is measured against the previous filtered value (the paper's variant)
  const double dx = (x - x_hat_) / te_s;
  const double dx_hat = LowPass(dx_hat_, dx, Alpha(params_.d_cutoff_hz, te_s));
  const double cutoff_hz = params_.min_cutoff_hz + params_.beta * std::abs(dx_hat);
  const double alpha = Alpha(cutoff_hz, te_s);
  const double filtered = LowPass(x_hat_, x, alpha);
  if (!(std::isfinite(dx) && std::isfinite(dx_hat) && std::isfinite(cutoff_hz) &&
        std::isfinite(filtered))) {
    return kOverflow;
  }
  dx_ = dx;
  dx_hat_ = dx_hat;
  cutoff_hz_ = cutoff_hz;
  alpha_ = alpha;
  x_hat_ = filtered;
  *x_hat = x_hat_;
  return Status::Ok();
}

// ---- 3-vector ----

OneEuroFilter3::OneEuroFilter3(const OneEuroParams3& params) : params_(params) {
  RequireValid("OneEuroParams3", params_.Validate());
}

OneEuroFilter3::OneEuroFilter3(const OneEuroParams3& params, double rate_hz)
    : params_(params), rate_hz_(rate_hz) {
  RequireValid("OneEuroParams3", params_.Validate());
  RequireRate("OneEuroFilter3", rate_hz);
}

Status OneEuroFilter3::Filter(double t_s, const Eigen::Vector3d& x,
                              Eigen::Vector3d* x_hat) noexcept {
  Status status = rate_hz_ > 0.0 ? kHasRate : Status::Ok();
  double te_s = 0.0;
  if (status.ok()) status = PeriodFromTimestamp(initialized_, last_t_s_, t_s, &te_s);
  if (status.ok()) status = Update(x, te_s, x_hat);
  if (status.ok()) {
    last_t_s_ = t_s;
  } else if (initialized_) {
    *x_hat = x_hat_;
  }
  return status;
}

Status OneEuroFilter3::Filter(const Eigen::Vector3d& x, Eigen::Vector3d* x_hat) noexcept {
  const Status status = rate_hz_ > 0.0 ? Update(x, 1.0 / rate_hz_, x_hat) : kNeedsTime;
  if (!status.ok() && initialized_) *x_hat = x_hat_;
  return status;
}

void OneEuroFilter3::Reset() noexcept {
  initialized_ = false;
  last_t_s_ = 0.0;
  x_hat_.setZero();
  dx_.setZero();
  dx_hat_.setZero();
  cutoff_hz_.setZero();
  alpha_.setZero();
}

Status OneEuroFilter3::Update(const Eigen::Vector3d& x, double te_s,
                              Eigen::Vector3d* x_hat) noexcept {
  if (!x.allFinite()) return kNonFiniteSample;
  const OneEuroParams& p = params_.axis;
  if (!initialized_) {
    initialized_ = true;
    x_hat_ = x;
    dx_.setZero();
    dx_hat_.setZero();
    cutoff_hz_.setConstant(p.min_cutoff_hz);
    alpha_.setConstant(te_s > 0.0 ? Alpha(p.min_cutoff_hz, te_s) : 1.0);
    *x_hat = x_hat_;
    return Status::Ok();
  }
  // axis by axis with the scalar filter's arithmetic, so kPerAxis matches it bit for bit
  const double alpha_d = Alpha(p.d_cutoff_hz, te_s);
  Eigen::Vector3d dx, dx_hat, cutoff_hz, alpha, filtered;
  for (int i = 0; i < 3; ++i) {
    dx[i] = (x[i] - x_hat_[i]) / te_s;
    dx_hat[i] = LowPass(dx_hat_[i], dx[i], alpha_d);
  }
  if (params_.mode == OneEuroVectorMode::kSharedCutoff) {
    // one cutoff from the speed along the path, whatever its direction
    cutoff_hz.setConstant(p.min_cutoff_hz + p.beta * dx_hat.norm());
    alpha.setConstant(Alpha(cutoff_hz[0], te_s));
  } else {
    for (int i = 0; i < 3; ++i) {
      cutoff_hz[i] = p.min_cutoff_hz + p.beta * std::abs(dx_hat[i]);
      alpha[i] = Alpha(cutoff_hz[i], te_s);
    }
  }
  for (int i = 0; i < 3; ++i) filtered[i] = LowPass(x_hat_[i], x[i], alpha[i]);
  if (!(dx.allFinite() && dx_hat.allFinite() && cutoff_hz.allFinite() && filtered.allFinite())) {
    return kOverflow;
  }
  dx_ = dx;
  dx_hat_ = dx_hat;
  cutoff_hz_ = cutoff_hz;
  alpha_ = alpha;
  x_hat_ = filtered;
  *x_hat = x_hat_;
  return Status::Ok();
}

}  // namespace teleop
