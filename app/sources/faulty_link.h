#pragma once
/// FaultyLink: a StylusSource in front of another that models a poor link from the device —
/// latency, jitter, dropped samples and added sensor noise, all seeded. A delivered sample keeps
/// the time stamp at which it was measured, so downstream stages see its true age; a dropped
/// sample repeats the last delivered one (the device's value simply did not update), and samples
/// are never delivered out of order.

#include <random>
#include <vector>

#include "core/stylus_source.h"

namespace teleop::app {

struct FaultyLinkParams {
  double latency_s{0.0};
  double jitter_s{0.0};   ///< extra delay, uniform in [0, jitter_s], drawn per read
  double drop_rate{0.0};  ///< probability that a read delivers nothing new
  double noise_m{0.0};    ///< standard deviation of white noise on each position axis
  unsigned seed{7};
  /// True when every fault is off (the link is transparent).
  bool transparent() const {
    return latency_s == 0.0 && jitter_s == 0.0 && drop_rate == 0.0 && noise_m == 0.0;
  }
};

class FaultyLink final : public StylusSource {
 public:
  /// `inner` must outlive the link; `read_hz` is how often Read is called (sizes the history).
  FaultyLink(StylusSource* inner, const FaultyLinkParams& params, double read_hz);

  bool Read(double t_s, StylusSample* out) noexcept override;

 private:
  StylusSource* inner_;
  FaultyLinkParams params_;
  std::vector<StylusSample> history_;  // ring buffer of the inner source's samples
  std::size_t next_{0};
  std::size_t count_{0};
  StylusSample delivered_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace teleop::app
