#include "app/sources/faulty_link.h"

#include <cmath>

namespace teleop::app {

FaultyLink::FaultyLink(StylusSource* inner, const FaultyLinkParams& params, double read_hz)
    : inner_(inner),
      params_(params),
      history_(static_cast<std::size_t>(std::ceil((params.latency_s + params.jitter_s) * read_hz)) +
               4),
      rng_(params.seed) {}

bool FaultyLink::Read(double t_s, StylusSample* out) noexcept {
  // record what the device measured now
  StylusSample now;
  inner_->Read(t_s, &now);
  history_[next_] = now;
  next_ = (next_ + 1) % history_.size();
  if (count_ < history_.size()) ++count_;

  // a drop delivers nothing new
  if (params_.drop_rate > 0.0 && uniform_(rng_) < params_.drop_rate) {
    *out = delivered_;
    return delivered_.valid;
  }
  // the newest sample that has had time to arrive, never older than the last delivered one
  const double delay = params_.latency_s + params_.jitter_s * uniform_(rng_);
  for (std::size_t k = 0; k < count_; ++k) {
    const StylusSample& s = history_[(next_ + history_.size() - 1 - k) % history_.size()];
    if (s.t_s <= t_s - delay + 1e-12) {
      if (s.valid && (!delivered_.valid || s.t_s > delivered_.t_s)) {
        delivered_ = s;
        if (params_.noise_m > 0.0) {
          for (int axis = 0; axis < 3; ++axis)
            delivered_.p_DS[axis] += params_.noise_m * normal_(rng_);
        }
      } else if (!s.valid) {
        delivered_.valid = false;
      }
      break;
    }
  }
  *out = delivered_;
  return delivered_.valid;
}

}  // namespace teleop::app
