// SeriesDecimator: a short series is kept whole, a long one keeps every column's minimum and
// maximum exactly (checked against brute force over the same columns), whatever its length; the
// column count stays within [max/2, max]; non-finite values make gaps; IntervalsAbove joins
// neighbouring columns. PixelColumnDecimator (M4): every pixel column's first, lowest, highest and
// last sample are drawn, checked against brute force on noise with single-sample spikes.
#include "app/report/series_decimation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <utility>
#include <vector>

namespace teleop::app {
namespace {

TEST(SeriesDecimatorTest, KeepsASeriesOfAtMostTwiceTheColumnsWhole) {
  for (const std::size_t n : {1u, 7u, 100u, 200u}) {
    SeriesDecimator d(100);
    for (std::size_t i = 0; i < n; ++i) d.Add(0.001 * i, std::sin(0.37 * i));
    const std::vector<SeriesDecimator::Point> points = d.Points();
    ASSERT_EQ(points.size(), n) << n;
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(points[i].t, 0.001 * i);
      EXPECT_EQ(points[i].value, std::sin(0.37 * i));
    }
  }
}

TEST(SeriesDecimatorTest, EveryColumnKeepsItsExactMinimumAndMaximum) {
  std::mt19937_64 random(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (const std::size_t n : {201u, 1000u, 4097u, 100000u}) {
    std::vector<double> values(n);
    for (double& v : values) v = noise(random);
    // a single-sample spike far above and below everything, somewhere inside
    values[n / 3] = 50.0;
    values[2 * n / 3] = -50.0;
    SeriesDecimator d(100);
    for (std::size_t i = 0; i < n; ++i) d.Add(static_cast<double>(i), values[i]);
    const auto& columns = d.columns();
    EXPECT_GE(columns.size(), 50u);
    EXPECT_LE(columns.size(), 100u);
    const std::size_t w = d.width();
    EXPECT_EQ(columns.size(), (n + w - 1) / w);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const std::size_t begin = c * w, end = std::min(n, begin + w);
      const auto [lo, hi] = std::minmax_element(values.begin() + begin, values.begin() + end);
      EXPECT_EQ(columns[c].min, *lo) << n << " column " << c;
      EXPECT_EQ(columns[c].t_min, static_cast<double>(lo - values.begin()));
      EXPECT_EQ(columns[c].max, *hi);
      EXPECT_EQ(columns[c].t_max, static_cast<double>(hi - values.begin()));
      EXPECT_EQ(columns[c].t_first, static_cast<double>(begin));
      EXPECT_EQ(columns[c].t_last, static_cast<double>(end - 1));
    }
    // the points: each column's two extremes in time order, so the spikes are there
    const std::vector<SeriesDecimator::Point> points = d.Points();
    EXPECT_LE(points.size(), 200u);
    EXPECT_TRUE(std::is_sorted(points.begin(), points.end(),
                               [](const auto& a, const auto& b) { return a.t < b.t; }));
    const auto has = [&points](double t, double v) {
      return std::any_of(points.begin(), points.end(),
                         [&](const auto& p) { return p.t == t && p.value == v; });
    };
    EXPECT_TRUE(has(static_cast<double>(n / 3), 50.0)) << n;
    EXPECT_TRUE(has(static_cast<double>(2 * n / 3), -50.0)) << n;
  }
}

TEST(SeriesDecimatorTest, NonFiniteValuesAreSkippedAndAnAllNonFiniteColumnIsAGap) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  SeriesDecimator d(2);
  // columns of width 2 after the first merge: [1, nan] [nan, inf] [3, 4]
  for (const double v : {1.0, kNaN, kNaN, std::numeric_limits<double>::infinity(), 3.0, 4.0}) {
    d.Add(static_cast<double>(d.samples()), v);
  }
  // 6 samples in at most 2 columns: width 4, [1, nan, nan, inf] [3, 4]
  ASSERT_EQ(d.width(), 4u);
  const std::vector<SeriesDecimator::Point> points = d.Points();
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].t, 0.0);
  EXPECT_EQ(points[0].value, 1.0);
  EXPECT_EQ(points[1].value, 3.0);
  EXPECT_EQ(points[2].value, 4.0);

  SeriesDecimator gaps(4);
  for (int i = 0; i < 4; ++i) gaps.Add(i, i == 2 ? kNaN : 1.0 * i);
  const std::vector<SeriesDecimator::Point> g = gaps.Points();
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(g[2].t, 2.0);
  EXPECT_TRUE(std::isnan(g[2].value));
}

TEST(SeriesDecimatorTest, IntervalsAboveJoinNeighbouringColumns) {
  SeriesDecimator d(1000);
  // in contact on [10, 19] and [30, 30] and [40, 49]
  for (int i = 0; i < 60; ++i) {
    const bool in = (i >= 10 && i < 20) || i == 30 || (i >= 40 && i < 50);
    d.Add(0.5 * i, in ? 1.0 : 0.0);
  }
  const auto intervals = IntervalsAbove(d.columns(), 0.5);
  ASSERT_EQ(intervals.size(), 3u);
  EXPECT_EQ(intervals[0], std::make_pair(5.0, 9.5));
  EXPECT_EQ(intervals[1], std::make_pair(15.0, 15.0));
  EXPECT_EQ(intervals[2], std::make_pair(20.0, 24.5));
  // coarse columns: a one-tick contact still shades its whole column
  SeriesDecimator coarse(4);
  for (int i = 0; i < 64; ++i) coarse.Add(i, i == 33 ? 1.0 : 0.0);
  const auto one = IntervalsAbove(coarse.columns(), 0.5);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0], std::make_pair(32.0, 47.0));
}

// the pixel column of sample t as a reader of the contract computes it
long ColumnOfSample(double t, double t_first, double t_last, double left, double right) {
  const double x = left + (t - t_first) / (t_last - t_first) * (right - left);
  return std::clamp(static_cast<long>(std::floor(x)), static_cast<long>(std::floor(left)),
                    static_cast<long>(std::floor(right)));
}

TEST(PixelColumnDecimatorTest, EveryPixelColumnKeepsItsFirstLowestHighestAndLastSample) {
  std::mt19937_64 random(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  // the tracking plot's area at 1200 px (96 .. 1007) and a joints panel's (fractional edges)
  for (const auto& [left, right] : {std::pair{96.0, 1007.0}, std::pair{83.93, 581.505}}) {
    for (const std::size_t n : {50u, 911u, 8501u, 60001u}) {
      std::vector<double> values(n);
      for (double& v : values) v = noise(random);
      // single-sample spikes, one of them the very last sample
      for (std::size_t k = 1; k < 8; ++k) values[k * n / 8] = (k % 2 ? 40.0 : -40.0) + k;
      values[n - 1] = 99.0;
      const double t_first = 0.0, t_last = 0.001 * static_cast<double>(n - 1);
      PixelColumnDecimator d(t_first, t_last, left, right);
      for (std::size_t i = 0; i < n; ++i) d.Add(0.001 * static_cast<double>(i), values[i]);
      EXPECT_EQ(d.samples(), n);
      const std::vector<PixelColumnDecimator::Point> points = d.Points();
      const auto has = [&points](double t, double v) {
        return std::any_of(points.begin(), points.end(),
                           [&](const auto& p) { return p.t == t && p.value == v; });
      };
      // brute force: each pixel column's samples
      std::map<long, std::vector<std::size_t>> columns;
      for (std::size_t i = 0; i < n; ++i) {
        columns[ColumnOfSample(0.001 * static_cast<double>(i), t_first, t_last, left, right)]
            .push_back(i);
      }
      for (const auto& [column, samples] : columns) {
        const auto lo = std::min_element(samples.begin(), samples.end(),
                                         [&](auto a, auto b) { return values[a] < values[b]; });
        const auto hi = std::max_element(samples.begin(), samples.end(),
                                         [&](auto a, auto b) { return values[a] < values[b]; });
        for (const std::size_t i : {samples.front(), *lo, *hi, samples.back()}) {
          EXPECT_TRUE(has(0.001 * static_cast<double>(i), values[i]))
              << "n " << n << " column " << column << " sample " << i;
        }
      }
      for (std::size_t k = 1; k < 8; ++k) {
        EXPECT_TRUE(has(0.001 * static_cast<double>(k * n / 8), values[k * n / 8])) << n;
      }
      // in time order, at most four points per column, every sample of a short series
      EXPECT_TRUE(std::is_sorted(points.begin(), points.end(),
                                 [](const auto& a, const auto& b) { return a.t < b.t; }));
      EXPECT_LE(points.size(), 4 * columns.size());
      if (n <= columns.size()) {
        EXPECT_EQ(points.size(), n);
      }
      EXPECT_EQ(points.front().t, t_first);
      EXPECT_EQ(points.back().value, 99.0);
    }
  }
}

TEST(PixelColumnDecimatorTest, ANonFiniteValueIsAGapAndOneTimeIsOneColumn) {
  const double kNaN = std::numeric_limits<double>::quiet_NaN();
  PixelColumnDecimator d(0.0, 9.0, 0.0, 9.0);  // a sample a pixel
  for (int i = 0; i < 10; ++i) d.Add(i, i == 4 ? kNaN : 1.0 * i);
  const std::vector<PixelColumnDecimator::Point> points = d.Points();
  ASSERT_EQ(points.size(), 10u);
  EXPECT_EQ(points[4].t, 4.0);
  EXPECT_TRUE(std::isnan(points[4].value));
  EXPECT_EQ(d.ColumnOf(9.0), 9u);
  EXPECT_EQ(d.ColumnOf(-1.0), 0u);
  EXPECT_EQ(d.ColumnOf(20.0), 9u);
  // a log of one row: every sample in one column
  PixelColumnDecimator one(2.0, 2.0, 96.0, 1007.0);
  one.Add(2.0, 5.0);
  EXPECT_EQ(one.ColumnOf(2.0), 0u);
  ASSERT_EQ(one.Points().size(), 1u);
  EXPECT_EQ(one.Points()[0].value, 5.0);
}

// the points of a range of columns, taken as soon as a later column has a sample (the plots
// write them out then), are the final points of those columns: together, Points()
TEST(PixelColumnDecimatorTest, TheColumnsBeforeTheLatestSampleAreFinal) {
  std::mt19937_64 random(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  const std::size_t n = 20000;
  PixelColumnDecimator d(0.0, 0.001 * (n - 1), 96.0, 1007.0);
  std::vector<PixelColumnDecimator::Point> taken;
  std::size_t written = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 0.001 * static_cast<double>(i);
    const std::size_t column = d.ColumnOf(t);
    if (column > written) {
      d.AppendPoints(written, column, &taken);
      written = column;
    }
    d.Add(t, i % 997 == 0 ? std::numeric_limits<double>::quiet_NaN() : noise(random));
  }
  d.AppendPoints(written, d.column_count(), &taken);
  const std::vector<PixelColumnDecimator::Point> points = d.Points();
  ASSERT_EQ(taken.size(), points.size());
  ASSERT_GT(points.size(), 3000u);
  for (std::size_t i = 0; i < points.size(); ++i) {
    EXPECT_EQ(taken[i].t, points[i].t) << i;
    EXPECT_EQ(std::isnan(taken[i].value), std::isnan(points[i].value)) << i;
    if (!std::isnan(points[i].value)) {
      EXPECT_EQ(taken[i].value, points[i].value) << i;
    }
  }
}

}  // namespace
}  // namespace teleop::app
