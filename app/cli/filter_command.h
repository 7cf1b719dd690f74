#pragma once
/// `teleop filter [--min-cutoff HZ] [--beta B] [--d-cutoff HZ] FILE.csv`: 1€-filters every column
/// of a CSV file but its time column `t`, and prints the result as CSV.
///
/// Input: a header row of unique column names, one of them `t` (seconds, strictly increasing, in
/// any position), then rows of comma-separated finite numbers, one field per column. No quoting;
/// spaces around a field are ignored; blank lines may only trail the file.
/// Output (stdout): the header row as read, then each row with `t` as read and every other column
/// through its own scalar OneEuroFilter timed by `t`, printed with %.17g.
/// The whole file is checked before anything is printed; a bad file prints nothing on stdout and
/// one message on stderr naming the file, the line, the column and what was expected.

#include <CLI/CLI.hpp>
#include <ostream>
#include <string>

#include "core/filter/one_euro_filter.h"

namespace teleop::app {

struct FilterOptions {
  OneEuroParams params;  ///< the same parameters for every column
  std::string csv_path;  ///< the input file
};

/// Declares the subcommand and its flags on `root`, storing values into `options`.
CLI::App* AddFilterCommand(CLI::App* root, FilterOptions* options);

/// Filters options.csv_path to `out`. Returns an ExitCode: kExitOk, or kExitBadInput for bad
/// options or a missing, unreadable or malformed file (nothing is written to `out` then).
int RunFilter(const FilterOptions& options, std::ostream& out, std::ostream& err);

}  // namespace teleop::app
