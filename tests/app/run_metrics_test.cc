// RunMetrics as streaming statistics: the same figures as over the stored run (the filter lag by
// brute force over every tick, as before), the tick-time percentiles within the histogram's
// resolution, and no figure for what did not happen.
#include "app/run/run_metrics.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace teleop::app {
namespace {

// the lag search over the whole stored run (the implementation before streaming)
void BruteForceLag(const std::vector<TickRecord>& ticks, double* lag, double* jitter) {
  const double dt = (ticks.back().t_s - ticks.front().t_s) / (ticks.size() - 1);
  const int max_shift = static_cast<int>(0.25 / dt);
  double best = 1e300;
  for (int shift = 0; shift <= max_shift && shift < static_cast<int>(ticks.size()); ++shift) {
    double ss = 0.0;
    for (std::size_t i = shift; i < ticks.size(); ++i) {
      ss += (ticks[i].p_filtered_D - ticks[i - shift].p_intended_D).squaredNorm();
    }
    ss /= static_cast<double>(ticks.size() - shift);
    if (ss < best) {
      best = ss;
      *lag = shift * dt;
    }
  }
  *jitter = std::sqrt(best);
}

TEST(RunMetricsTest, TheStreamingLagSearchEqualsTheSearchOverTheStoredRun) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1e-4);
  std::vector<TickRecord> ticks;
  RunMetrics metrics(1000.0);
  const double delay_s = 0.037;
  for (int k = 0; k < 5000; ++k) {
    TickRecord r;
    r.t_s = k * 1e-3;
    auto intended = [](double t) {
      return Eigen::Vector3d(0.05 * std::sin(2.0 * t), 0.03 * std::cos(3.0 * t), 0.01 * t);
    };
    r.p_target_B = r.p_ee_B = Eigen::Vector3d::Zero();
    r.f_contact_B = r.f_D = r.f_D_raw = Eigen::Vector3d::Zero();
    r.has_intended = true;
    r.p_intended_D = intended(r.t_s);
    r.p_stylus_D = r.p_intended_D + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    r.p_filtered_D = intended(r.t_s - delay_s) + 0.1 * Eigen::Vector3d(noise(rng), 0, 0);
    ticks.push_back(r);
    metrics.Add(r);
  }
  double lag = 0.0, jitter = 0.0;
  BruteForceLag(ticks, &lag, &jitter);
  const Figures figures = metrics.Finish();
  EXPECT_NEAR(lag, 0.037, 1e-9);
  EXPECT_NEAR(FigureValue(figures, "filter.lag_s"), lag, 1e-12);
  EXPECT_NEAR(FigureValue(figures, "filter.filtered_jitter_m"), jitter, 1e-12);
}

TEST(RunMetricsTest, TickTimePercentilesAreWithinHalfAPercent) {
  RunMetrics metrics(1000.0);
  std::mt19937 rng(5);
  std::lognormal_distribution<double> time_us(1.0, 0.5);
  std::vector<double> all;
  for (int k = 0; k < 20000; ++k) {
    const double us = time_us(rng);
    all.push_back(us);
    metrics.AddStepTime(us);
  }
  std::sort(all.begin(), all.end());
  const Figures figures = metrics.Finish();
  const double p50 = all[static_cast<std::size_t>(0.5 * (all.size() - 1))];
  const double p99 = all[static_cast<std::size_t>(0.99 * (all.size() - 1))];
  EXPECT_NEAR(FigureValue(figures, "timing.tick_us_p50"), p50, 0.005 * p50);
  EXPECT_NEAR(FigureValue(figures, "timing.tick_us_p99"), p99, 0.005 * p99);
}

TEST(RunMetricsTest, WhatDidNotHappenIsNotMeasured) {
  RunMetrics metrics(1000.0);
  TickRecord r;
  r.p_target_B = r.p_ee_B = r.f_contact_B = r.f_D = r.f_D_raw = Eigen::Vector3d::Zero();
  r.p_stylus_D = r.p_filtered_D = Eigen::Vector3d::Zero();
  for (int k = 0; k < 10; ++k) {
    r.t_s = k * 1e-3;
    r.fresh = k < 3;
    metrics.Add(r);
  }
  const Figures figures = metrics.Finish();
  EXPECT_TRUE(std::isnan(FigureValue(figures, "contact.first_contact_s")));
  EXPECT_TRUE(std::isnan(FigureValue(figures, "filter.lag_s")));
  EXPECT_TRUE(std::isnan(FigureValue(figures, "timing.tick_us_p50")));
  EXPECT_DOUBLE_EQ(FigureValue(figures, "input.stale_fraction"), 0.7);
  ASSERT_EQ(figures.size(), RunMetrics::FigureNames().size());
}

}  // namespace
}  // namespace teleop::app
