#pragma once
/// RecordedTrace: a StylusSource replaying a CSV recording exactly.
///
/// Columns (header row, any order, extra columns ignored):
///   t                      time [s], strictly increasing (required)
///   x, y, z                stylus position in the device frame D [m]
///   theta1..theta3         HD joint angles [rad]; used when x, y, z are absent (Touch FK)
///   qw, qx, qy, qz         stylus orientation in D (optional; identity when absent)
///   clutch, button2        0 or 1 (optional; released when absent)
/// Either x, y, z or theta1..theta3 must be present. Read(t) returns the latest row at or before
/// t (zero-order hold: a trace recorded at the haptic rate replays sample for sample); before
/// the first row and after the last one there is no sample, so the pipeline treats the input as
/// stale (arm holds, force zero).

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/teleop_error.h"
#include "core/kinematics/touch_kinematics.h"
#include "core/stylus_source.h"

namespace teleop::app {

class RecordedTrace final : public StylusSource {
 public:
  /// Loads and checks the whole file. Throws TraceError naming the file, the line and the column
  /// of every bad row (one line each, ReadTimeSeriesCsv's limit on their number).
  explicit RecordedTrace(const std::string& path, const TouchKinematicsParams& touch = {});
  /// Replays samples loaded once (by another RecordedTrace) and shared with other replays: no file
  /// is read. `samples` must be non-null and non-empty.
  explicit RecordedTrace(std::shared_ptr<const std::vector<StylusSample>> samples);

  bool Read(double t_s, StylusSample* out) noexcept override;

  std::size_t size() const { return samples_->size(); }
  double start_s() const { return samples_->front().t_s; }
  double end_s() const { return samples_->back().t_s; }
  const std::vector<StylusSample>& samples() const { return *samples_; }
  /// The samples, to share with another replay of the same trace.
  const std::shared_ptr<const std::vector<StylusSample>>& shared_samples() const {
    return samples_;
  }

 private:
  std::shared_ptr<const std::vector<StylusSample>> samples_;
  std::size_t cursor_{0};
};

/// A recording that cannot be used; what() is "PATH:LINE: what is wrong", one line per bad row.
class TraceError : public BadInputError {
 public:
  using BadInputError::BadInputError;
};

}  // namespace teleop::app
