#include "core/input/synthetic_trace.h"

#include <gtest/gtest.h>

namespace teleop {
namespace {

TEST(SyntheticTraceTest, HoldStays) {
  SyntheticTraceParams p;
  p.start_m = {0.01, 0.02, 0.03};
  const SyntheticTrace trace(p);
  EXPECT_EQ(trace.IntendedPosition(3.7), p.start_m);
  EXPECT_TRUE(trace.IntendedVelocity(3.7).isZero());
}

TEST(SyntheticTraceTest, LineGoesThereAndBackWithMinimumJerk) {
  SyntheticTraceParams p;
  p.kind = TraceKind::kLine;
  p.end_m = {0.04, 0, 0};
  p.period_s = 4.0;
  const SyntheticTrace trace(p);
  EXPECT_NEAR(trace.IntendedPosition(1.0).x(), 0.02, 1e-15);  // half-way at a quarter period
  EXPECT_NEAR(trace.IntendedPosition(2.0).x(), 0.04, 1e-15);
  EXPECT_NEAR(trace.IntendedPosition(4.0).x(), 0.0, 1e-15);
  // min-jerk peak speed 1.875·D/T_leg at mid-leg
  EXPECT_NEAR(trace.IntendedVelocity(1.0).x(), 1.875 * 0.04 / 2.0, 1e-15);
  EXPECT_NEAR(trace.IntendedVelocity(3.0).x(), -1.875 * 0.04 / 2.0, 1e-15);
}

TEST(SyntheticTraceTest, CircleHasItsRadiusAndSpeed) {
  SyntheticTraceParams p;
  p.kind = TraceKind::kCircle;
  p.radius_m = 0.025;
  p.frequency_hz = 0.2;
  p.axis = {0, 1, 0};
  const SyntheticTrace trace(p);
  for (double t : {0.0, 0.7, 2.5, 4.1}) {
    const Eigen::Vector3d r = trace.IntendedPosition(t) - p.start_m;
    EXPECT_NEAR(r.norm(), 0.025, 1e-15);
    EXPECT_NEAR(r.y(), 0.0, 1e-15);  // in the plane normal to +Y
    EXPECT_NEAR(trace.IntendedVelocity(t).norm(), 2 * M_PI * 0.2 * 0.025, 1e-15);
  }
}

TEST(SyntheticTraceTest, ApproachAndPressVisitsItsWaypoints) {
  SyntheticTraceParams p;
  p.kind = TraceKind::kApproachAndPress;
  p.start_m = {0, 0.03, 0};
  p.above_m = {0, 0.0, -0.02};
  p.press_m = {0, -0.015, -0.02};
  const SyntheticTrace trace(p);
  const double t_above = p.start_delay_s + p.approach_s;
  const double t_pressed = t_above + p.descend_s;
  EXPECT_EQ(trace.IntendedPosition(0.2), p.start_m);
  EXPECT_TRUE(trace.IntendedPosition(t_above).isApprox(p.above_m, 1e-12));
  EXPECT_TRUE(trace.IntendedPosition(t_pressed + 0.5 * p.hold_s).isApprox(p.press_m, 1e-12));
  EXPECT_TRUE(trace.IntendedPosition(trace.duration_s() + 1).isApprox(p.start_m, 1e-12));
  EXPECT_TRUE(trace.IntendedVelocity(t_pressed + 0.5 * p.hold_s).isZero());
  // the velocity is the derivative of the position
  const double t = t_above + 0.3, h = 1e-6;
  const Eigen::Vector3d fd =
      (trace.IntendedPosition(t + h) - trace.IntendedPosition(t - h)) / (2 * h);
  EXPECT_TRUE(trace.IntendedVelocity(t).isApprox(fd, 1e-6));
}

TEST(SyntheticTraceTest, TremorIsInBandAndSeeded) {
  SyntheticTraceParams p;
  p.tremor.amplitude_m = 0.0006;
  p.tremor.noise_m = 0.0001;
  SyntheticTrace a(p), b(p);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = 1e-3 * k;
    const Eigen::Vector3d sa = a.Sample(t);
    ASSERT_EQ(sa, b.Sample(t));  // same seed, same trace
    worst = std::max(worst, (a.TremorPosition(t) - p.start_m).cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 0.0006 + 1e-15);
  EXPECT_GT(worst, 0.0002);
  // another seed, another trace
  p.seed = 8;
  SyntheticTrace c(p);
  EXPECT_NE(c.TremorPosition(0.123), a.TremorPosition(0.123));
}

TEST(SyntheticTraceTest, ValidateRejectsBadParameters) {
  SyntheticTraceParams p;
  p.period_s = 0;
  EXPECT_FALSE(p.Validate().empty());
  p = SyntheticTraceParams{};
  p.tremor.min_hz = 13;
  EXPECT_FALSE(p.Validate().empty());
  p = SyntheticTraceParams{};
  p.start_m.x() = NAN;
  EXPECT_THROW(SyntheticTrace{p}, std::invalid_argument);
}

}  // namespace
}  // namespace teleop
