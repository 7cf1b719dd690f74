#include "app/sources/recorded_trace.h"

#include <cmath>
#include <tuple>

#include "app/io/time_series_csv.h"

namespace teleop::app {
namespace {

constexpr double kQuaternionTolerance = 1e-3;

}  // namespace

RecordedTrace::RecordedTrace(const std::string& path, const TouchKinematicsParams& touch) {
  TimeSeriesCsv table;
  if (const std::string error = ReadTimeSeriesCsv(path, &table); !error.empty()) {
    throw TraceError(error);
  }
  auto column = [&](const char* name) { return table.Column(name); };
  const int x = column("x"), y = column("y"), z = column("z");
  const int th1 = column("theta1"), th2 = column("theta2"), th3 = column("theta3");
  const int qw = column("qw"), qx = column("qx"), qy = column("qy"), qz = column("qz");
  const int clutch = column("clutch"), button2 = column("button2");
  const bool has_position = x >= 0 && y >= 0 && z >= 0;
  const bool has_angles = th1 >= 0 && th2 >= 0 && th3 >= 0;
  const bool has_orientation = qw >= 0 && qx >= 0 && qy >= 0 && qz >= 0;
  if (!has_position && !has_angles) {
    throw TraceError(path +
                     ":1: expected columns x, y, z [m] or theta1, theta2, theta3 [rad] "
                     "besides t; found " +
                     ColumnList(table.names));
  }
  if (!has_orientation && (qw >= 0 || qx >= 0 || qy >= 0 || qz >= 0)) {
    throw TraceError(path + ":1: an orientation needs all of qw, qx, qy, qz");
  }
  if (table.rows() == 0) throw TraceError(path + ": the trace has no rows");

  const TouchKinematics kinematics(touch);
  auto samples = std::make_shared<std::vector<StylusSample>>();
  samples->reserve(table.rows());
  std::string bad_rows;  // every bad row, one line each
  const auto bad_row = [&bad_rows](const std::string& text) {
    bad_rows += (bad_rows.empty() ? "" : "\n") + text;
  };
  for (std::size_t r = 0; r < table.rows(); ++r) {
    const std::string at = path + ":" + std::to_string(table.line_numbers[r]) + ": ";
    StylusSample s;
    s.t_s = table.at(r, table.t_column);
    if (has_angles) {
      s.theta_rad = {table.at(r, th1), table.at(r, th2), table.at(r, th3)};
      s.has_joint_angles = true;
    }
    s.p_DS = has_position ? Eigen::Vector3d(table.at(r, x), table.at(r, y), table.at(r, z))
                          : kinematics.Forward(s.theta_rad);
    if (has_orientation) {
      Eigen::Quaterniond q(table.at(r, qw), table.at(r, qx), table.at(r, qy), table.at(r, qz));
      if (std::abs(q.norm() - 1.0) > kQuaternionTolerance) {
        bad_row(at + "columns qw, qx, qy, qz: expected a unit quaternion, norm is " +
                std::to_string(q.norm()));
        continue;
      }
      s.R_DS = q.normalized().toRotationMatrix();
    }
    bool flags_ok = true;
    for (const auto& [index, name, flag] :
         {std::tuple{clutch, "clutch", &s.clutch}, std::tuple{button2, "button2", &s.button2}}) {
      if (index < 0) continue;
      const double v = table.at(r, index);
      if (v != 0.0 && v != 1.0) {
        bad_row(at + "column '" + name + "': expected 0 or 1, found " + std::to_string(v));
        flags_ok = false;
      }
      *flag = v == 1.0;
    }
    if (!flags_ok) continue;
    s.valid = true;
    samples->push_back(s);
  }
  if (!bad_rows.empty()) throw TraceError(bad_rows);
  samples_ = std::move(samples);
}

RecordedTrace::RecordedTrace(std::shared_ptr<const std::vector<StylusSample>> samples)
    : samples_(std::move(samples)) {}

bool RecordedTrace::Read(double t_s, StylusSample* out) noexcept {
  // no sample before the recording starts or after it ends
  if (!(t_s >= samples_->front().t_s && t_s <= samples_->back().t_s)) {
    out->valid = false;
    return false;
  }
  // the cursor moves forward in normal replay; rewind if time went back
  if ((*samples_)[cursor_].t_s > t_s) cursor_ = 0;
  while (cursor_ + 1 < samples_->size() && (*samples_)[cursor_ + 1].t_s <= t_s) ++cursor_;
  *out = (*samples_)[cursor_];
  return true;
}

}  // namespace teleop::app
