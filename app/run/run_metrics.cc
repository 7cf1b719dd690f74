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

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return kNaN;
  const std::size_t k = static_cast<std::size_t>(p * (values.size() - 1));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

double Rms(double sum_squares, std::size_t n) { return n ? std::sqrt(sum_squares / n) : kNaN; }

}  // namespace

RunMetrics::RunMetrics(std::size_t ticks) {
  ticks_.reserve(ticks);
  step_us_.reserve(ticks);
}

void RunMetrics::Add(const TickRecord& tick) { ticks_.push_back(tick); }

Figures RunMetrics::Finish() const {
  // tracking and contact
  double track_ss = 0.0, track_max = 0.0, track_late_ss = 0.0;
  std::size_t track_late_n = 0;
  double first_contact = kNaN, last_contact = -1e300, contact_max = 0.0;
  std::size_t contact_ticks = 0;
  // feedback
  double f_max = 0.0, free_ss = 0.0, free_raw_ss = 0.0, contact_sum = 0.0, rise = kNaN;
  std::size_t free_n = 0, saturated = 0;
  for (const TickRecord& k : ticks_) {
    const double track = (k.p_target_B - k.p_ee_B).norm();
    track_ss += track * track;
    track_max = std::max(track_max, track);
    if (k.t_s >= 1.0) {
      track_late_ss += track * track;
      ++track_late_n;
    }
    const double f = k.f_D.norm();
    f_max = std::max(f_max, f);
    if (k.saturated) ++saturated;
    if (k.in_contact) {
      if (std::isnan(first_contact)) first_contact = k.t_s;
      last_contact = k.t_s;
      contact_max = std::max(contact_max, k.f_contact_B.norm());
      contact_sum += f;
      ++contact_ticks;
    } else if (k.t_s - last_contact >= kFreeSpaceAfterContactS) {
      free_ss += f * f;
      free_raw_ss += k.f_D_raw.squaredNorm();
      ++free_n;
    }
    if (!std::isnan(first_contact) && std::isnan(rise) && f >= kFeltForceN) {
      rise = k.t_s - first_contact;
    }
  }

  // the filter against the intention: distance, and the delay that aligns them best
  double raw_jitter = kNaN, filtered_jitter = kNaN, lag = kNaN;
  if (!ticks_.empty() && ticks_.front().has_intended && ticks_.size() > 2) {
    double raw_ss = 0.0;
    for (const TickRecord& k : ticks_) raw_ss += (k.p_stylus_D - k.p_intended_D).squaredNorm();
    raw_jitter = Rms(raw_ss, ticks_.size());
    const double dt = (ticks_.back().t_s - ticks_.front().t_s) / (ticks_.size() - 1);
    const int max_shift = static_cast<int>(kMaxLagS / dt);
    double best = 1e300;
    for (int shift = 0; shift <= max_shift && shift < static_cast<int>(ticks_.size()); ++shift) {
      double ss = 0.0;
      for (std::size_t i = shift; i < ticks_.size(); ++i) {
        ss += (ticks_[i].p_filtered_D - ticks_[i - shift].p_intended_D).squaredNorm();
      }
      ss /= static_cast<double>(ticks_.size() - shift);
      if (ss < best) {
        best = ss;
        lag = shift * dt;
      }
    }
    // what is left once the lag is taken out is the filtered jitter
    filtered_jitter = std::sqrt(best);
  }

  return {
      {"tracking.rmse_m", Rms(track_ss, ticks_.size())},
      {"tracking.max_m", track_max},
      {"tracking.rmse_after_1s_m", Rms(track_late_ss, track_late_n)},
      {"contact.first_contact_s", first_contact},
      {"contact.max_force_n", contact_max},
      {"contact.ticks", static_cast<double>(contact_ticks)},
      {"feedback.max_force_n", f_max},
      {"feedback.free_space_rms_n", Rms(free_ss, free_n)},
      {"feedback.raw_free_space_rms_n", Rms(free_raw_ss, free_n)},
      {"feedback.contact_mean_n", contact_ticks ? contact_sum / contact_ticks : kNaN},
      {"feedback.saturated_ticks", static_cast<double>(saturated)},
      {"feedback.rise_after_contact_s", rise},
      {"feedback.final_n", ticks_.empty() ? kNaN : ticks_.back().f_D.norm()},
      {"filter.raw_jitter_m", raw_jitter},
      {"filter.filtered_jitter_m", filtered_jitter},
      {"filter.lag_s", lag},
      {"timing.tick_us_p50", Percentile(step_us_, 0.50)},
      {"timing.tick_us_p99", Percentile(step_us_, 0.99)},
  };
}

double FigureValue(const Figures& figures, const std::string& name) {
  for (const auto& [key, value] : figures) {
    if (key == name) return value;
  }
  return kNaN;
}

}  // namespace teleop::app
