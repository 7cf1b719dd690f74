#include "app/run/run_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace teleop::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kFreeSpaceAfterContactS = 0.5;
constexpr double kFeltForceN = 0.5;
constexpr double kMaxLagS = 0.25;
// the step-time histogram: bin i covers [kLowestUs·r^i, kLowestUs·r^(i+1)) with r = 1.01
constexpr double kLowestUs = 0.01;
constexpr double kBinRatio = 1.01;
constexpr int kBins = 1852;  // up to 1e6 µs

double Rms(double sum_squares, long n) { return n ? std::sqrt(sum_squares / n) : kNaN; }

int Bin(double us) {
  if (!(us > kLowestUs)) return 0;
  const int bin = static_cast<int>(std::log(us / kLowestUs) / std::log(kBinRatio));
  return std::min(bin, kBins - 1);
}

// the k-th smallest step time (0-based), as its bin's geometric centre
double Percentile(const std::vector<long>& bins, long count, double p) {
  if (count == 0) return kNaN;
  const long k = static_cast<long>(p * (count - 1));
  long seen = 0;
  for (int i = 0; i < kBins; ++i) {
    seen += bins[i];
    if (seen > k) return kLowestUs * std::pow(kBinRatio, i + 0.5);
  }
  return kNaN;
}

}  // namespace

RunMetrics::RunMetrics(double haptic_hz)
    : recent_intended_(static_cast<std::size_t>(kMaxLagS * haptic_hz) + 2),
      shift_ss_(recent_intended_.size(), 0.0),
      step_bins_(kBins, 0) {}

void RunMetrics::AddStepTime(double step_us) {
  ++step_bins_[Bin(step_us)];
  ++steps_;
}

void RunMetrics::Add(const TickRecord& k) {
  if (n_ == 0) {
    intended_ = k.has_intended;
    t_first_ = k.t_s;
  }
  t_last_ = k.t_s;
  if (!k.fresh) ++stale_;
  const double track = (k.p_target_B - k.p_ee_B).norm();
  track_ss_ += track * track;
  track_max_ = std::max(track_max_, track);
  if (k.t_s >= 1.0) {
    track_late_ss_ += track * track;
    ++track_late_n_;
  }
  const double f = k.f_D.norm();
  final_f_ = f;
  f_max_ = std::max(f_max_, f);
  if (k.saturated) ++saturated_;
  if (k.in_contact) {
    if (!touched_) first_contact_ = k.t_s;
    touched_ = true;
    last_contact_ = k.t_s;
    contact_max_ = std::max(contact_max_, k.f_contact_B.norm());
    contact_sum_ += f;
    ++contact_ticks_;
  } else if (!touched_ || k.t_s - last_contact_ >= kFreeSpaceAfterContactS) {
    free_ss_ += f * f;
    free_raw_ss_ += k.f_D_raw.squaredNorm();
    ++free_n_;
  }
  if (touched_ && !risen_ && f >= kFeltForceN) {
    rise_ = k.t_s - first_contact_;
    risen_ = true;
  }

  // the filter: tick i adds |filtered_i − intended_{i−s}|² to the sum of every shift s ≤ i
  if (intended_) {
    raw_ss_ += (k.p_stylus_D - k.p_intended_D).squaredNorm();
    const long size = static_cast<long>(recent_intended_.size());
    recent_intended_[n_ % size] = k.p_intended_D;
    const long shifts = std::min(n_, size - 1);
    for (long s = 0; s <= shifts; ++s) {
      shift_ss_[s] += (k.p_filtered_D - recent_intended_[(n_ - s) % size]).squaredNorm();
    }
  }
  ++n_;
}

const std::vector<std::string>& RunMetrics::FigureNames() {
  static const std::vector<std::string> names = {
      "tracking.rmse_m",
      "tracking.max_m",
      "tracking.rmse_after_1s_m",
      "contact.first_contact_s",
      "contact.max_force_n",
      "contact.ticks",
      "feedback.max_force_n",
      "feedback.free_space_rms_n",
      "feedback.raw_free_space_rms_n",
      "feedback.contact_mean_n",
      "feedback.saturated_ticks",
      "feedback.rise_after_contact_s",
      "feedback.final_n",
      "filter.raw_jitter_m",
      "filter.filtered_jitter_m",
      "filter.lag_s",
      "timing.tick_us_p50",
      "timing.tick_us_p99",
      "input.stale_fraction",
  };
  return names;
}

Figures RunMetrics::Finish() const {
  // the delay that aligns the filtered stylus with the intention best
  double raw_jitter = kNaN, filtered_jitter = kNaN, lag = kNaN;
  if (intended_ && n_ > 2) {
    raw_jitter = Rms(raw_ss_, n_);
    const double dt = (t_last_ - t_first_) / (n_ - 1);
    const long max_shift =
        std::min(static_cast<long>(kMaxLagS / dt), static_cast<long>(shift_ss_.size()) - 1);
    double best = std::numeric_limits<double>::infinity();
    for (long shift = 0; shift <= max_shift && shift < n_; ++shift) {
      const double ss = shift_ss_[shift] / static_cast<double>(n_ - shift);
      if (ss < best) {
        best = ss;
        lag = shift * dt;
      }
    }
    // what is left once the lag is taken out is the filtered jitter
    filtered_jitter = std::sqrt(best);
  }

  const double values[] = {
      Rms(track_ss_, n_),
      n_ ? track_max_ : kNaN,
      Rms(track_late_ss_, track_late_n_),
      touched_ ? first_contact_ : kNaN,
      contact_max_,
      static_cast<double>(contact_ticks_),
      n_ ? f_max_ : kNaN,
      Rms(free_ss_, free_n_),
      Rms(free_raw_ss_, free_n_),
      contact_ticks_ ? contact_sum_ / contact_ticks_ : kNaN,
      static_cast<double>(saturated_),
      risen_ ? rise_ : kNaN,
      n_ ? final_f_ : kNaN,
      raw_jitter,
      filtered_jitter,
      lag,
      Percentile(step_bins_, steps_, 0.50),
      Percentile(step_bins_, steps_, 0.99),
      n_ ? static_cast<double>(stale_) / n_ : kNaN,
  };
  const std::vector<std::string>& names = FigureNames();
  Figures figures;
  for (std::size_t i = 0; i < names.size(); ++i) figures.push_back({names[i], values[i]});
  return figures;
}

double FigureValue(const Figures& figures, const std::string& name) {
  for (const auto& [key, value] : figures) {
    if (key == name) return value;
  }
  return kNaN;
}

}  // namespace teleop::app
