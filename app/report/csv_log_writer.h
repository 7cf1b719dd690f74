#pragma once
/// The per-tick log: a CSV with one header row of named columns (SI units, '/'-separated groups
/// such as "ee/x" or "q/elbow", the form PlotJuggler and spreadsheet tools open directly) and one
/// row per logged tick. Numbers are printed in the shortest form that reads back to the same
/// double (std::to_chars), so the same run gives the same bytes. Written through an AtomicFile.

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "app/report/atomic_file.h"
#include "app/report/background_writer.h"

namespace teleop::app {

class CsvLogWriter {
 public:
  /// Opens `path` (as "<path>.partial" until Commit) and writes the header. Throws OutputError.
  CsvLogWriter(const std::string& path, std::vector<std::string> columns);

  std::size_t num_columns() const { return columns_.size(); }
  const std::vector<std::string>& columns() const { return columns_; }

  /// Appends one row; `values` must hold num_columns() numbers. Non-finite values print as "nan",
  /// "inf" or "-inf". Throws OutputError on a short write or a wrong count.
  void WriteRow(const double* values, std::size_t count);
  std::size_t rows() const { return rows_; }

  /// From now on the rows are formatted and written by a thread of their own (BackgroundWriter):
  /// WriteRow then only copies the numbers (no formatting, never a wait for the disk), the text
  /// is the same, and a failed write is reported by Commit instead.
  void WriteInBackground();

  /// Sees every row written, in order, with the numbers WriteRow was given (so what it sees is
  /// what reading the file back gives, to the last bit): on the writer thread after
  /// WriteInBackground (the loop pays nothing for it), else inside WriteRow. E.g. the plots'
  /// decimation (RunPlots::ObserveRows), which then needs no second reading of the file.
  using RowObserver = std::function<void(const double* values, std::size_t count)>;
  /// Set before the first row and before WriteInBackground; it is called until Commit returns.
  void ObserveRows(RowObserver observer) { observer_ = std::move(observer); }

  /// Completes the file under its final name. Throws OutputError.
  void Commit();

 private:
  AtomicFile file_;
  RowObserver observer_;
  std::unique_ptr<BackgroundWriter> background_;
  std::vector<std::string> columns_;
  std::vector<char> line_;
  std::size_t rows_{0};
};

/// Appends the shortest round-trip text of `value` to `out` ("nan"/"inf"/"-inf" if not finite).
void AppendNumber(double value, std::string* out);

}  // namespace teleop::app
