#include "app/cli/filter_command.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include "app/cli/cli.h"
#include "app/io/time_series_csv.h"

namespace teleop::app {
namespace {

// full double precision: the printed value reads back to the same double
std::string FormatDouble(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

// filters every column but t in place; "" on success, else which sample was rejected
std::string FilterColumns(const std::string& path, const OneEuroParams& params,
                          TimeSeriesCsv* table) {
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

std::string FormatTable(const TimeSeriesCsv& table) {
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
  TimeSeriesCsv table;
  std::string error = ReadTimeSeriesCsv(options.csv_path, &table);
  if (error.empty()) error = FilterColumns(options.csv_path, options.params, &table);
  if (!error.empty()) {
    err << "teleop filter: " << error << "\n";
    return kExitBadInput;
  }
  out << FormatTable(table);
  return kExitOk;
}

}  // namespace teleop::app
