// libFuzzer driver for the trace CSV reader: ReadTimeSeriesCsv (app/io/time_series_csv.h) under
// RecordedTrace (app/sources/recorded_trace.h). Every input is written as a trace file and loaded.
// It loads, or fails with a TraceError whose every line starts "file:line: " at a line of the
// input, or is one of the documented whole-file lines ("file: the trace has no rows", "file: and
// N more bad rows"). A trace that loads has a sample per data row, times finite and strictly
// increasing, positions finite and orientations rotations. Any other exception aborts the
// fuzzer, as does a crash, a sanitizer report or a hang (-timeout).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "app/io/time_series_csv.h"
#include "app/sources/recorded_trace.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

using teleop::app::TraceError;
namespace fuzz = teleop::app::fuzz;

void CheckError(const std::string& message, const std::string& path, const std::string& text) {
  for (std::size_t start = 0; start <= message.size();) {
    const std::size_t end = std::min(message.find('\n', start), message.size());
    const std::string line = message.substr(start, end - start);
    if (!fuzz::CheckPosition(line, path, text, /*column=*/false)) {
      const std::string rest = line.substr(path.size() + 2);
      const bool documented =
          rest == "the trace has no rows" ||
          (rest.rfind("and ", 0) == 0 && end == message.size() && rest.size() > 14 &&
           rest.compare(rest.size() - 14, 14, " more bad rows") == 0);
      if (!documented) fuzz::Finding("a trace error line without a line number", message);
    }
    start = end + 1;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = (fuzz::ScratchDir() / "trace.csv").string();
  fuzz::WriteBytes(path, data, size);
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const teleop::app::RecordedTrace trace(path);
    teleop::app::TimeSeriesCsv table;
    if (!teleop::app::ReadTimeSeriesCsv(path, &table).empty()) {
      fuzz::Finding("the trace loads, its CSV does not");
    }
    if (trace.size() != table.rows()) fuzz::Finding("a sample per row expected");
    double previous = -INFINITY;
    for (const teleop::StylusSample& s : trace.samples()) {
      if (!std::isfinite(s.t_s) || !(s.t_s > previous)) fuzz::Finding("times not increasing");
      previous = s.t_s;
      if (!s.valid || !s.p_DS.allFinite()) fuzz::Finding("a position not finite");
      const double orthonormal =
          (s.R_DS * s.R_DS.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
      if (!(orthonormal < 1e-9) || !(std::abs(s.R_DS.determinant() - 1) < 1e-9)) {
        fuzz::Finding("an orientation that is not a rotation");
      }
    }
  } catch (const TraceError& e) {
    CheckError(e.what(), path, text);
  }
  return 0;
}
