#pragma once
/// Min/max decimation of a time series for plotting ("one pixel column, its lowest and highest
/// sample"), streaming: samples arrive one at a time, the series' length is not known in advance,
/// and the memory held is O(max_columns), never O(samples).
///
/// The samples are grouped into consecutive *columns* of `width` samples each (the last one may be
/// shorter). A column keeps its first and last time, and its lowest and highest finite value with
/// the time of each (the earliest on ties). Starting at width 1, whenever a new column would make
/// more than `max_columns` columns, neighbouring columns are merged pairwise and the width doubles;
/// merging keeps the lower minimum and the higher maximum, so no peak is ever lost. At the end
/// there are between max_columns / 2 and max_columns columns (fewer only for a series shorter than
/// that), each column of `width` samples, and Points() gives per column its minimum and maximum in
/// time order (one point when they are the same sample). A series of at most 2 · max_columns
/// samples is therefore kept whole.
///
/// Non-finite values are not plotted: a column whose values are all non-finite gives one point
/// with a NaN value (a gap in the line). Times must not decrease (a log's t).

#include <cstddef>
#include <utility>
#include <vector>

namespace teleop::app {

class SeriesDecimator {
 public:
  struct Point {
    double t;
    double value;  ///< NaN: a gap
  };
  struct Column {
    double t_first, t_last;
    double t_min, min;  ///< min: NaN if the column had no finite value
    double t_max, max;
  };

  /// `max_columns` ≥ 2 (smaller is taken as 2).
  explicit SeriesDecimator(std::size_t max_columns);

  void Add(double t, double value);

  /// The columns so far, in time order.
  const std::vector<Column>& columns() const { return columns_; }
  /// Samples per column (the last column may hold fewer).
  std::size_t width() const { return width_; }
  std::size_t samples() const { return samples_; }
  /// Per column its minimum and maximum in time order; the NaN point of an all-non-finite column.
  std::vector<Point> Points() const;

 private:
  void MergePairs();

  std::size_t max_columns_;
  std::size_t width_{1};
  std::size_t in_last_{0};  // samples in the last column
  std::size_t samples_{0};
  std::vector<Column> columns_;
};

/// The time intervals [begin, end] over which `columns` (of an indicator series, e.g. contact/in)
/// has a maximum above `threshold`, neighbouring columns joined into one interval, each interval
/// from its first column's first time to its last column's last time.
std::vector<std::pair<double, double>> IntervalsAbove(
    const std::vector<SeriesDecimator::Column>& columns, double threshold);

/// M4 decimation of a time series for a line drawn at a known pixel width: per pixel column its
/// first, lowest, highest and last sample, in time order (Jugel et al., "M4: A
/// Visualization-Oriented Time Series Data Aggregation", PVLDB 7(10), 2014, section 3: a line
/// through these four points per column rasterizes as the line through every sample). Streaming,
/// memory O(columns).
///
/// The series is drawn with t in [t_first, t_last] mapped linearly onto the pixels
/// x = left_px + (t − t_first) / (t_last − t_first) · (right_px − left_px) (gnuplot's plot area
/// with that x range); a sample's column is floor(x), clamped into the plot area's columns
/// floor(left_px) .. floor(right_px). When t_first = t_last every sample is in one column.
///
/// Non-finite values are not drawn: a column's four points are of its finite values (the earliest
/// on ties), and a column with a non-finite value also gives a NaN point (a gap, which breaks the
/// line) at the time of its first one. Times must not decrease.
class PixelColumnDecimator {
 public:
  using Point = SeriesDecimator::Point;

  PixelColumnDecimator(double t_first, double t_last, double left_px, double right_px);

  void Add(double t, double value);

  /// The column of a sample at `t`, 0 for floor(left_px).
  std::size_t ColumnOf(double t) const;
  std::size_t column_count() const { return columns_.size(); }
  std::size_t samples() const { return samples_; }
  /// Per column with samples: first, min, max, last (and the gap) in time order, a sample that is
  /// more than one of them given once. At most 5 points per column.
  std::vector<Point> Points() const;
  /// Appends the Points() of the columns [begin, end) to `out`: those of a column are final once
  /// a sample has come for a later column, when the samples come in time order (a log's).
  void AppendPoints(std::size_t begin, std::size_t end, std::vector<Point>* out) const;

 private:
  struct Column {
    std::size_t count{0};  // finite samples
    Point first{}, min{}, max{}, last{};
    bool gap{false};
    double t_gap{0.0};
  };

  double t_first_;
  double span_s_;  // t_last − t_first, 0 when they are the same
  double width_px_;
  double left_px_;
  double first_column_px_;
  std::size_t samples_{0};
  std::vector<Column> columns_;
};

}  // namespace teleop::app
