#include "app/run/interaction_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace teleop::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kHalfWindowS = 0.025;  // the centred average spans 2·25 ms
constexpr double kMaxLagS = 0.25;
constexpr double kMinPenetrationSpreadM = 1e-6;

}  // namespace

InteractionMetrics::InteractionMetrics(const InteractionMetricsConfig& config) : config_(config) {
  if (!(config.haptic_hz > 0.0 && config.haptic_hz <= 1e5)) {
    throw std::invalid_argument("InteractionMetrics: haptic_hz must be in (0, 1e5] Hz");
  }
  if (!(config.force_scale > 0.0 && std::isfinite(config.force_scale))) {
    throw std::invalid_argument("InteractionMetrics: force_scale must be finite and > 0");
  }
  if (!(config.deadband_m >= 0.0 && std::isfinite(config.deadband_m))) {
    throw std::invalid_argument("InteractionMetrics: deadband_m must be finite and >= 0");
  }
  half_ = std::max(1L, std::lround(kHalfWindowS * config.haptic_hz));
  window_force_.assign(2 * half_ + 1, 0.0);
  window_contact_.assign(2 * half_ + 1, 0);
  const std::size_t lags = static_cast<std::size_t>(std::lround(kMaxLagS * config.haptic_hz)) + 1;
  recent_a_.assign(lags, 0.0);
  first_b2_.assign(lags, 0.0);
  cross_.assign(lags, 0.0);
}

void InteractionMetrics::Add(const InteractionTick& k) {
  // the energy into the device, and its lowest running value
  energy_j_ -= k.f_D.dot(k.v_D) * k.dt_s;
  min_energy_j_ = std::min(min_energy_j_, energy_j_);

  const double s = k.f_contact_B.norm();
  const double f = k.f_D.norm();

  // the oscillation of tick n − h about its centred average, once tick n + h is in
  const long w = static_cast<long>(window_force_.size());
  window_force_[n_ % w] = s;
  window_contact_[n_ % w] = k.in_contact ? 1 : 0;
  if (n_ >= w - 1) {
    const long centre = (n_ - half_) % w;
    if (window_contact_[centre]) {
      double sum = 0.0;
      for (double v : window_force_) sum += v;
      const double r = window_force_[centre] - sum / static_cast<double>(w);
      oscillation_ss_ += r * r;
      ++oscillation_n_;
    }
  }

  // stiffness, transparency and saturation over the rendering contact ticks
  if (k.in_contact && k.rendering) {
    ++rendering_contact_;
    if (k.saturated) {
      ++saturated_contact_;
    } else {
      const double x = std::max(0.0, (k.p_actual_B - k.p_ref_B).norm() - config_.deadband_m);
      const double y = config_.force_scale * f;
      ++fit_n_;
      const double dx = x - mean_x_;
      mean_x_ += dx / static_cast<double>(fit_n_);
      mean_y_ += (y - mean_y_) / static_cast<double>(fit_n_);
      c_xy_ += dx * (y - mean_y_);
      m2_x_ += dx * (x - mean_x_);
      rendered_sum_ += y;
      contact_sum_ += s;
    }
  }

  // the lag search: tick n adds a(n − L)·b(n) to the sum of every lag L ≤ n
  const long size = static_cast<long>(recent_a_.size());
  recent_a_[n_ % size] = s;
  if (s > 0.0) {
    touched_ = true;
    last_a_ = n_;
  }
  total_a2_ += s * s;
  total_b2_ += f * f;
  if (n_ + 1 < size) first_b2_[n_ + 1] = first_b2_[n_] + f * f;
  // every product is 0 when b is, or when a was 0 over the whole ring
  if (f > 0.0 && touched_ && n_ - last_a_ < size) {
    // lag L reads the ring at i − L, wrapping once: two straight runs, no division per lag
    const long lags = std::min(n_, size - 1);
    const long i = n_ % size;
    const double* a = recent_a_.data();
    double* cross = cross_.data();
    for (long lag = 0; lag <= std::min(i, lags); ++lag) cross[lag] += a[i - lag] * f;
    for (long lag = i + 1; lag <= lags; ++lag) cross[lag] += a[i - lag + size] * f;
  }
  ++n_;
}

const std::vector<std::string>& InteractionMetrics::FigureNames() {
  static const std::vector<std::string> names = {
      "haptics.energy_j",
      "haptics.min_energy_j",
      "contact.force_oscillation_n",
      "feedback.rendered_stiffness_n_per_m",
      "feedback.transparency",
      "feedback.saturated_fraction",
      "feedback.force_lag_s",
  };
  return names;
}

Figures InteractionMetrics::Finish() const {
  double stiffness = kNaN;
  if (fit_n_ >= 2 &&
      m2_x_ / static_cast<double>(fit_n_) >= kMinPenetrationSpreadM * kMinPenetrationSpreadM) {
    stiffness = c_xy_ / m2_x_;
  }

  // the lag: r(L) from the sums, the normalisers from the totals minus what does not overlap
  double lag = kNaN;
  if (touched_ && total_b2_ > 0.0) {
    const long size = static_cast<long>(recent_a_.size());
    const long lags = std::min(n_ - 1, size - 1);
    double best = -std::numeric_limits<double>::infinity();
    double last_a2 = 0.0;  // Σ a² of the last L ticks
    for (long l = 0; l <= lags; ++l) {
      if (l > 0) {
        const double a = recent_a_[(n_ - l) % size];
        last_a2 += a * a;
      }
      const double aa = total_a2_ - last_a2;
      const double bb = total_b2_ - first_b2_[l];
      if (!(aa > 1e-12 * total_a2_ && bb > 1e-12 * total_b2_)) continue;
      const double r = cross_[l] / std::sqrt(aa * bb);
      if (r > best) {
        best = r;
        lag = static_cast<double>(l) / config_.haptic_hz;
      }
    }
  }

  const double values[] = {
      n_ ? energy_j_ : kNaN,
      n_ ? min_energy_j_ : kNaN,
      oscillation_n_ ? std::sqrt(oscillation_ss_ / static_cast<double>(oscillation_n_)) : kNaN,
      stiffness,
      contact_sum_ > 0.0 ? rendered_sum_ / contact_sum_ : kNaN,
      rendering_contact_ ? static_cast<double>(saturated_contact_) / rendering_contact_ : kNaN,
      lag,
  };
  const std::vector<std::string>& names = FigureNames();
  Figures figures;
  for (std::size_t i = 0; i < names.size(); ++i) figures.push_back({names[i], values[i]});
  return figures;
}

}  // namespace teleop::app
