#include "app/report/series_decimation.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace teleop::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// `b` (the later column) folded into `a`: the lower minimum, the higher maximum, the earlier on
// ties
void Fold(const SeriesDecimator::Column& b, SeriesDecimator::Column* a) {
  a->t_last = b.t_last;
  if (!std::isnan(b.min) && (std::isnan(a->min) || b.min < a->min)) {
    a->min = b.min;
    a->t_min = b.t_min;
  }
  if (!std::isnan(b.max) && (std::isnan(a->max) || b.max > a->max)) {
    a->max = b.max;
    a->t_max = b.t_max;
  }
}

}  // namespace

SeriesDecimator::SeriesDecimator(std::size_t max_columns)
    : max_columns_(std::max<std::size_t>(2, max_columns)) {
  columns_.reserve(max_columns_);
}

void SeriesDecimator::Add(double t, double value) {
  const bool finite = std::isfinite(value);
  Column sample{t, t, t, finite ? value : kNaN, t, finite ? value : kNaN};
  ++samples_;
  if (!columns_.empty() && in_last_ < width_) {
    Fold(sample, &columns_.back());
    ++in_last_;
    return;
  }
  if (columns_.size() == max_columns_) MergePairs();
  if (!columns_.empty() && in_last_ < width_) {
    Fold(sample, &columns_.back());
    ++in_last_;
    return;
  }
  columns_.push_back(sample);
  in_last_ = 1;
}

void SeriesDecimator::MergePairs() {
  // every column is full here (the last one too): pairs become columns of twice the width
  std::size_t out = 0;
  for (std::size_t i = 0; i < columns_.size(); i += 2, ++out) {
    Column merged = columns_[i];
    if (i + 1 < columns_.size()) Fold(columns_[i + 1], &merged);
    columns_[out] = merged;
  }
  // an odd count leaves the last merged column half full
  in_last_ = columns_.size() % 2 == 1 ? width_ : 2 * width_;
  columns_.resize(out);
  width_ *= 2;
}

std::vector<SeriesDecimator::Point> SeriesDecimator::Points() const {
  std::vector<Point> points;
  points.reserve(2 * columns_.size());
  for (const Column& c : columns_) {
    if (std::isnan(c.min)) {
      points.push_back({c.t_first, kNaN});
    } else if (c.t_min == c.t_max) {
      points.push_back({c.t_min, c.min});
    } else if (c.t_min < c.t_max) {
      points.push_back({c.t_min, c.min});
      points.push_back({c.t_max, c.max});
    } else {
      points.push_back({c.t_max, c.max});
      points.push_back({c.t_min, c.min});
    }
  }
  return points;
}

std::vector<std::pair<double, double>> IntervalsAbove(
    const std::vector<SeriesDecimator::Column>& columns, double threshold) {
  std::vector<std::pair<double, double>> intervals;
  bool open = false;
  for (const SeriesDecimator::Column& c : columns) {
    const bool above = !std::isnan(c.max) && c.max > threshold;
    if (above && open) {
      intervals.back().second = c.t_last;
    } else if (above) {
      intervals.emplace_back(c.t_first, c.t_last);
    }
    open = above;
  }
  return intervals;
}

PixelColumnDecimator::PixelColumnDecimator(double t_first, double t_last, double left_px,
                                           double right_px)
    : t_first_(t_first),
      span_s_(t_last > t_first ? t_last - t_first : 0.0),
      width_px_(right_px - left_px),
      left_px_(left_px),
      first_column_px_(std::floor(left_px)) {
  const double columns = std::floor(right_px) - first_column_px_ + 1.0;
  columns_.resize(columns >= 1.0 ? static_cast<std::size_t>(columns) : 1);
}

std::size_t PixelColumnDecimator::ColumnOf(double t) const {
  // the contract's expression, operation for operation
  const double x = span_s_ > 0.0 ? left_px_ + (t - t_first_) / span_s_ * width_px_ : left_px_;
  const double column = std::floor(x) - first_column_px_;
  if (!(column > 0.0)) return 0;  // NaN too
  return std::min(columns_.size() - 1, static_cast<std::size_t>(column));
}

void PixelColumnDecimator::Add(double t, double value) {
  ++samples_;
  Column& c = columns_[ColumnOf(t)];
  if (!std::isfinite(value)) {
    if (!c.gap) c.t_gap = t;
    c.gap = true;
    return;
  }
  const Point p{t, value};
  if (c.count++ == 0) {
    c.first = c.min = c.max = c.last = p;
    return;
  }
  if (value < c.min.value) c.min = p;
  if (value > c.max.value) c.max = p;
  c.last = p;
}

std::vector<PixelColumnDecimator::Point> PixelColumnDecimator::Points() const {
  std::vector<Point> points;
  AppendPoints(0, columns_.size(), &points);
  return points;
}

void PixelColumnDecimator::AppendPoints(std::size_t begin, std::size_t end,
                                        std::vector<Point>* points) const {
  end = std::min(end, columns_.size());
  for (std::size_t k = begin; k < end; ++k) {
    const Column& c = columns_[k];
    Point column[5];
    std::size_t n = 0;
    if (c.count > 0) {
      column[n++] = c.first;
      column[n++] = c.min;
      column[n++] = c.max;
      column[n++] = c.last;
    }
    if (c.gap) column[n++] = {c.t_gap, kNaN};
    // stable: the gap after a finite sample of the same time
    std::stable_sort(column, column + n, [](const Point& a, const Point& b) { return a.t < b.t; });
    for (std::size_t i = 0; i < n; ++i) {
      // one sample that is several of first/min/max/last: once (times increase within a series
      // of a log, so the same time is the same sample)
      if (i > 0 && column[i].t == column[i - 1].t && !std::isnan(column[i].value) &&
          !std::isnan(column[i - 1].value)) {
        continue;
      }
      points->push_back(column[i]);
    }
  }
}

}  // namespace teleop::app
