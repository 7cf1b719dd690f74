#pragma once
/// A numeric CSV of time series: a header row of unique column names, one of them `t` (seconds,
/// strictly increasing), then rows of finite numbers (parsed strictly: "1.0abc", "", "nan" are
/// errors). Comma separated, fields may be padded with spaces, CRLF accepted, blank lines only at
/// the end. Shared by `teleop filter` and the recorded stylus trace.

#include <string>
#include <vector>

namespace teleop::app {

struct TimeSeriesCsv {
  std::string header_line;         ///< as read
  std::vector<std::string> names;  ///< trimmed column names
  int t_column{-1};
  std::vector<int> line_numbers;      ///< per row, 1-based (the header is line 1)
  std::vector<std::string> t_fields;  ///< per row, the time as read (trimmed)
  std::vector<double> values;         ///< row-major, rows × names.size()

  std::size_t rows() const { return line_numbers.size(); }
  /// Index of the column called `name`, or -1.
  int Column(const std::string& name) const;
  double at(std::size_t row, int column) const { return values[row * names.size() + column]; }
};

/// Reads and checks the whole file. Returns "" on success, else "PATH:LINE: what is wrong and
/// what was expected" (or "PATH: ..." when no line applies): for bad rows one such line per row
/// (the first 50, then "PATH: and N more bad rows"), separated by '\n'.
std::string ReadTimeSeriesCsv(const std::string& path, TimeSeriesCsv* table);

/// A comma-separated list of the names, for messages.
std::string ColumnList(const std::vector<std::string>& names);

}  // namespace teleop::app
