// The simulated stylus (with and without the operator hand) and the faulty link in front of it.
#include <gtest/gtest.h>

#include "app/sources/faulty_link.h"
#include "app/sources/simulated_stylus.h"

namespace teleop::app {
namespace {

std::unique_ptr<SyntheticTrace> HoldAt(const Eigen::Vector3d& p) {
  SyntheticTraceParams params;
  params.start_m = p;
  return std::make_unique<SyntheticTrace>(params);
}

TEST(SimulatedStylusTest, WithoutTheHandTheStylusFollowsTheIntention) {
  SimulatedStylus stylus(HoldAt({0.01, 0.02, 0.03}), nullptr, nullptr, HapticDeviceSpec{});
  StylusSample s;
  ASSERT_TRUE(stylus.Read(0.0, &s));
  stylus.WriteForce(0.0, {0, 0, 3.0});
  ASSERT_TRUE(stylus.Read(0.5, &s));
  EXPECT_EQ(s.p_DS, Eigen::Vector3d(0.01, 0.02, 0.03));
  EXPECT_EQ(s.t_s, 0.5);
  EXPECT_TRUE(s.valid);
}

TEST(SimulatedStylusTest, TheRenderedForcePushesTheOperatorHand) {
  OperatorHandParams hand;  // 300 N/m grip
  SimulatedStylus stylus(HoldAt(Eigen::Vector3d::Zero()), nullptr, &hand, HapticDeviceSpec{});
  StylusSample s;
  for (int k = 0; k <= 5000; ++k) {
    stylus.Read(1e-3 * k, &s);
    stylus.WriteForce(1e-3 * k, {0, 0, 1.5});
  }
  EXPECT_NEAR(s.p_DS.z(), 1.5 / 300.0, 1e-6);  // deflected by f/K
}

TEST(SimulatedStylusTest, ForceIsClampedAndNaNIgnored) {
  SimulatedStylus stylus(HoldAt(Eigen::Vector3d::Zero()), nullptr, nullptr, HapticDeviceSpec{});
  stylus.WriteForce(0.0, {10, 0, 0});
  EXPECT_NEAR(stylus.force_D().norm(), 3.3, 1e-12);
  stylus.WriteForce(0.0, {NAN, 0, 0});
  EXPECT_EQ(stylus.force_D(), Eigen::Vector3d::Zero());
}

// a source whose sample at t is x = t
class Clock final : public StylusSource {
 public:
  bool Read(double t_s, StylusSample* out) noexcept override {
    out->t_s = t_s;
    out->p_DS = {t_s, 0, 0};
    out->valid = true;
    return true;
  }
};

TEST(FaultyLinkTest, TransparentWhenOff) {
  Clock clock;
  FaultyLink link(&clock, FaultyLinkParams{}, 1000);
  StylusSample s;
  link.Read(0.123, &s);
  EXPECT_EQ(s.t_s, 0.123);
}

TEST(FaultyLinkTest, LatencyDeliversOlderSamplesWithTheirTimeStamps) {
  Clock clock;
  FaultyLinkParams params;
  params.latency_s = 0.02;
  FaultyLink link(&clock, params, 1000);
  StylusSample s;
  for (int k = 0; k <= 100; ++k) link.Read(1e-3 * k, &s);
  EXPECT_NEAR(s.t_s, 0.08, 1e-12);
  EXPECT_NEAR(s.p_DS.x(), 0.08, 1e-12);
}

TEST(FaultyLinkTest, DropsRepeatAndJitterNeverGoesBack) {
  Clock clock;
  FaultyLinkParams params;
  params.jitter_s = 0.01;
  params.drop_rate = 0.3;
  FaultyLink link(&clock, params, 1000);
  StylusSample s;
  double last = -1;
  int repeats = 0;
  for (int k = 0; k <= 2000; ++k) {
    if (!link.Read(1e-3 * k, &s)) continue;
    ASSERT_GE(s.t_s, last);
    ASSERT_LE(1e-3 * k - s.t_s, 0.0115);
    if (s.t_s == last) ++repeats;
    last = s.t_s;
  }
  EXPECT_GT(repeats, 300);  // about 30 % of reads deliver nothing new
}

}  // namespace
}  // namespace teleop::app
