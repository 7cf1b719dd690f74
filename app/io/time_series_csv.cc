#include "app/io/time_series_csv.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>

namespace teleop::app {
namespace {

constexpr const char* kTimeColumn = "t";

std::string_view Trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t") - first + 1);
}

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  for (std::size_t start = 0;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(Trim(line.substr(start, comma - start)));
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

// a decimal number, the whole field and nothing else ("1.0abc", "", "nan", "inf" are not)
bool ParseFinite(std::string_view field, double* value) {
  if (field.size() > 1 && field[0] == '+' && field[1] != '-' && field[1] != '+') {
    field.remove_prefix(1);
  }
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, *value);
  return ec == std::errc() && ptr == end && std::isfinite(*value);
}

// "" if the header is valid, else what is wrong with it
std::string CheckHeader(TimeSeriesCsv* table) {
  const std::vector<std::string_view> fields = SplitFields(table->header_line);
  for (std::size_t c = 0; c < fields.size(); ++c) {
    if (fields[c].empty()) {
      return "column " + std::to_string(c + 1) + " has no name; expected a column name";
    }
    for (std::size_t k = 0; k < c; ++k) {
      if (fields[k] == fields[c]) {
        return "column '" + std::string(fields[c]) + "' appears twice (columns " +
               std::to_string(k + 1) + " and " + std::to_string(c + 1) +
               "); expected unique column names";
      }
    }
    if (fields[c] == kTimeColumn) table->t_column = static_cast<int>(c);
    table->names.emplace_back(fields[c]);
  }
  if (table->t_column < 0) {
    return "no column named 't'; expected a header row with a time column 't' [s]";
  }
  return {};
}

// "" if the data row is valid (and appends it to the table), else what is wrong with it
std::string AddRow(std::string_view line, int line_number, TimeSeriesCsv* table) {
  const std::vector<std::string_view> fields = SplitFields(line);
  const std::size_t n = table->names.size();
  if (fields.size() != n) {
    return "expected " + std::to_string(n) + " fields (" + ColumnList(table->names) + "), found " +
           std::to_string(fields.size());
  }
  const std::size_t row = table->line_numbers.size();
  std::vector<double> values(n);
  for (std::size_t c = 0; c < n; ++c) {
    if (!ParseFinite(fields[c], &values[c])) {
      return "column '" + table->names[c] + "': expected a finite number, found '" +
             std::string(fields[c]) + "'";
    }
    if (static_cast<int>(c) == table->t_column && row > 0) {
      const double previous = table->values[(row - 1) * n + c];
      if (!(values[c] > previous)) {
        return "column 't': expected a time after the previous row's " + table->t_fields.back() +
               " s (strictly increasing), found '" + std::string(fields[c]) + "'";
      }
    }
  }
  table->values.insert(table->values.end(), values.begin(), values.end());
  table->line_numbers.push_back(line_number);
  table->t_fields.emplace_back(fields[table->t_column]);
  return {};
}

// one line per bad row, at most kMaxListed of them
std::string JoinBadRows(const std::string& path, const std::vector<std::string>& rows) {
  constexpr std::size_t kMaxListed = 50;
  std::string text;
  for (std::size_t i = 0; i < rows.size() && i < kMaxListed; ++i) {
    text += (i ? "\n" : "") + rows[i];
  }
  if (rows.size() > kMaxListed) {
    text += "\n" + path + ": and " + std::to_string(rows.size() - kMaxListed) + " more bad rows";
  }
  return text;
}

}  // namespace

std::string ColumnList(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
  return list;
}

int TimeSeriesCsv::Column(const std::string& name) const {
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (names[c] == name) return static_cast<int>(c);
  }
  return -1;
}

std::string ReadTimeSeriesCsv(const std::string& path, TimeSeriesCsv* table) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return path + ": is a directory; expected a CSV file";
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) return path + ": cannot open the file; expected a readable CSV file";
  const auto at = [&path](int line_number) {
    return path + ":" + std::to_string(line_number) + ": ";
  };
  std::string line;
  int line_number = 0;
  int first_blank_line = 0;  // a blank line is only fine if nothing but blank lines follows it
  bool have_header = false;
  std::vector<std::string> bad_rows;  // every bad row, each with its line
  while (std::getline(file, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty()) {
      if (first_blank_line == 0) first_blank_line = line_number;
      continue;
    }
    if (first_blank_line != 0) {
      if (!have_header) return at(first_blank_line) + "empty line; expected the header row";
      bad_rows.push_back(at(first_blank_line) + "empty line; expected a row of " +
                         std::to_string(table->names.size()) + " fields (" +
                         ColumnList(table->names) + ")");
      first_blank_line = 0;
    }
    if (!have_header) {
      table->header_line = line;
      if (const std::string error = CheckHeader(table); !error.empty()) return at(1) + error;
      have_header = true;
      continue;
    }
    if (const std::string error = AddRow(line, line_number, table); !error.empty()) {
      bad_rows.push_back(at(line_number) + error);
    }
  }
  if (!bad_rows.empty()) return JoinBadRows(path, bad_rows);
  if (file.bad()) return path + ": read error; expected a readable CSV file";
  if (!have_header) {
    return at(1) + "the file is empty; expected a header row with a time column 't' [s]";
  }
  return {};
}

}  // namespace teleop::app
