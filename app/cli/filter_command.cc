#include "app/cli/filter_command.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <system_error>
#include <vector>

#include "app/cli/cli.h"

namespace teleop::app {
namespace {

constexpr const char* kTimeColumn = "t";

// the file, checked and parsed: every row has one value per column
struct Table {
  std::string header_line;         // as read, for the output
  std::vector<std::string> names;  // trimmed
  int t_column{-1};
  std::vector<int> line_numbers;      // per row, 1-based (the header is line 1)
  std::vector<std::string> t_fields;  // per row, the time as read (trimmed)
  std::vector<double> values;         // row-major, rows × names.size()
};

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

// full double precision: the printed value reads back to the same double
std::string FormatDouble(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

std::string ColumnList(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
  return list;
}

// "" if the header is valid, else what is wrong with it
std::string CheckHeader(Table* table) {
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
std::string AddRow(std::string_view line, int line_number, Table* table) {
  const std::vector<std::string_view> fields = SplitFields(line);
  const std::size_t n = table->names.size();
  if (fields.size() != n) {
    return "expected " + std::to_string(n) + " fields (" + ColumnList(table->names) + "), found " +
           std::to_string(fields.size());
  }
  const std::size_t row = table->line_numbers.size();
  for (std::size_t c = 0; c < n; ++c) {
    double value = 0.0;
    if (!ParseFinite(fields[c], &value)) {
      return "column '" + table->names[c] + "': expected a finite number, found '" +
             std::string(fields[c]) + "'";
    }
    if (static_cast<int>(c) == table->t_column && row > 0) {
      const double previous = table->values[(row - 1) * n + c];
      if (!(value > previous)) {
        return "column 't': expected a time after the previous row's " + table->t_fields.back() +
               " s (strictly increasing), found '" + std::string(fields[c]) + "'";
      }
    }
    table->values.push_back(value);
  }
  table->line_numbers.push_back(line_number);
  table->t_fields.emplace_back(fields[table->t_column]);
  return {};
}

// reads and checks the whole file; "" on success, else "PATH:LINE: what is wrong"
std::string ReadTable(const std::string& path, Table* table) {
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
  while (std::getline(file, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty()) {
      if (first_blank_line == 0) first_blank_line = line_number;
      continue;
    }
    if (first_blank_line != 0) {
      return at(first_blank_line) +
             (have_header ? "empty line; expected a row of " + std::to_string(table->names.size()) +
                                " fields (" + ColumnList(table->names) + ")"
                          : std::string("empty line; expected the header row"));
    }
    if (!have_header) {
      table->header_line = line;
      if (const std::string error = CheckHeader(table); !error.empty()) return at(1) + error;
      have_header = true;
      continue;
    }
    if (const std::string error = AddRow(line, line_number, table); !error.empty()) {
      return at(line_number) + error;
    }
  }
  if (file.bad()) return path + ": read error; expected a readable CSV file";
  if (!have_header) {
    return at(1) + "the file is empty; expected a header row with a time column 't' [s]";
  }
  return {};
}

// filters every column but t in place; "" on success, else which sample was rejected
std::string FilterColumns(const std::string& path, const OneEuroParams& params, Table* table) {
  const std::size_t n = table->names.size();
  const std::size_t rows = table->line_numbers.size();
  for (std::size_t c = 0; c < n; ++c) {
    if (static_cast<int>(c) == table->t_column) continue;
    OneEuroFilter filter(params);
    for (std::size_t r = 0; r < rows; ++r) {
      double& value = table->values[r * n + c];
      const Status status = filter.Filter(table->values[r * n + table->t_column], value, &value);
      if (!status.ok()) {
        return path + ":" + std::to_string(table->line_numbers[r]) + ": column '" +
               table->names[c] + "': the filter rejected the sample (" + status.detail + ")";
      }
    }
  }
  return {};
}

std::string FormatTable(const Table& table) {
  const std::size_t n = table.names.size();
  std::string text = table.header_line + "\n";
  for (std::size_t r = 0; r < table.line_numbers.size(); ++r) {
    for (std::size_t c = 0; c < n; ++c) {
      if (c > 0) text += ',';
      text += static_cast<int>(c) == table.t_column ? table.t_fields[r]
                                                    : FormatDouble(table.values[r * n + c]);
    }
    text += '\n';
  }
  return text;
}

// "" if every flag holds a valid value, else the flag and what it expects
std::string CheckOptions(const OneEuroParams& params) {
  struct Flag {
    const char* name;
    double OneEuroParams::*field;
  };
  constexpr Flag kFlags[] = {{"--min-cutoff", &OneEuroParams::min_cutoff_hz},
                             {"--beta", &OneEuroParams::beta},
                             {"--d-cutoff", &OneEuroParams::d_cutoff_hz}};
  // each flag on its own, so the message names the flag that is wrong
  for (const Flag& flag : kFlags) {
    OneEuroParams one;
    one.*flag.field = params.*flag.field;
    if (const std::string error = one.Validate(); !error.empty()) {
      return std::string(flag.name) + ": " + error;
    }
  }
  return params.Validate();
}

}  // namespace

CLI::App* AddFilterCommand(CLI::App* root, FilterOptions* options) {
  CLI::App* filter = root->add_subcommand(
      "filter", "1€-filter every column of a CSV file but its time column 't'; print the result");
  filter
      ->add_option("--min-cutoff", options->params.min_cutoff_hz,
                   "cutoff at rest [Hz], > 0; lower = less jitter, more lag")
      ->capture_default_str();
  filter
      ->add_option("--beta", options->params.beta,
                   "cutoff gained per unit/s of speed [Hz·s/unit], >= 0; higher = less lag "
                   "when moving (depends on the unit of the data)")
      ->capture_default_str();
  filter
      ->add_option("--d-cutoff", options->params.d_cutoff_hz,
                   "cutoff of the speed estimate [Hz], > 0")
      ->capture_default_str();
  filter->add_option("file", options->csv_path, "the CSV file to filter")->required();
  filter->footer(
      "Input: a header row of unique column names, one of them 't' (time in s, strictly\n"
      "increasing, in any position), then one row per sample of comma-separated finite numbers.\n"
      "No quoting; spaces around a field are ignored; blank lines may only end the file.\n"
      "Output (stdout): the same header, then every row with 't' as read and each other column\n"
      "through its own 1€ filter (Casiez et al., CHI 2012) timed by 't', printed with %.17g.\n"
      "A bad option or file prints nothing on stdout and exits 2 with the file, line, column and\n"
      "what was expected on stderr.");
  return filter;
}

int RunFilter(const FilterOptions& options, std::ostream& out, std::ostream& err) {
  if (const std::string error = CheckOptions(options.params); !error.empty()) {
    err << "teleop filter: " << error << "\n";
    return kExitBadInput;
  }
  Table table;
  std::string error = ReadTable(options.csv_path, &table);
  if (error.empty()) error = FilterColumns(options.csv_path, options.params, &table);
  if (!error.empty()) {
    err << "teleop filter: " << error << "\n";
    return kExitBadInput;
  }
  out << FormatTable(table);
  return kExitOk;
}

}  // namespace teleop::app
