// `teleop filter` run in-process: the output equals the core filter's, and every malformed file
// or option exits 2 with the file and line on stderr and nothing on stdout.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "app/cli/cli.h"
#include "core/filter/one_euro_filter.h"
#include "tests/support/run_cli.h"

namespace teleop::app {
namespace {

using testing::CliResult;
using testing::RunTeleop;

// writes `content` to a file of its own in the test's temporary directory
std::string WriteFile(const std::string& name, const std::string& content) {
  const std::string path = ::testing::TempDir() + "teleop_filter_test_" + name;
  std::ofstream file(path, std::ios::binary);
  file << content;
  return path;
}

std::string Format(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", value);
  return text;
}

// a seeded trace with the time column in the middle and irregular, increasing times
struct Trace {
  std::string csv;
  std::vector<double> t_s;
  std::vector<std::vector<double>> columns;  // x, y, z
};

Trace MakeTrace() {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> dt(0.0005, 0.002), noise(-0.01, 0.01);
  Trace trace;
  trace.columns.resize(3);
  trace.csv = "x,t,y,z\n";
  double t = 1.0;
  for (int i = 0; i < 200; ++i) {
    t += dt(rng);
    const double x = 0.3 * std::sin(4.0 * t) + noise(rng), y = i < 100 ? 0.0 : 0.05;
    const double z = -2000.0 + noise(rng);
    trace.t_s.push_back(t);
    trace.columns[0].push_back(x);
    trace.columns[1].push_back(y);
    trace.columns[2].push_back(z);
    trace.csv += Format(x) + "," + Format(t) + "," + Format(y) + "," + Format(z) + "\n";
  }
  return trace;
}

// what `teleop filter` must print for `trace`: the core filter on each column
std::string ExpectedOutput(const Trace& trace, const OneEuroParams& params) {
  std::vector<std::vector<double>> filtered = trace.columns;
  for (std::vector<double>& column : filtered) {
    OneEuroFilter filter(params);
    for (std::size_t i = 0; i < column.size(); ++i) {
      EXPECT_TRUE(filter.Filter(trace.t_s[i], column[i], &column[i]).ok());
    }
  }
  std::string text = "x,t,y,z\n";
  for (std::size_t i = 0; i < trace.t_s.size(); ++i) {
    text += Format(filtered[0][i]) + "," + Format(trace.t_s[i]) + "," + Format(filtered[1][i]) +
            "," + Format(filtered[2][i]) + "\n";
  }
  return text;
}

TEST(FilterCommandTest, OutputEqualsTheCoreFilterWithDefaults) {
  const Trace trace = MakeTrace();
  const CliResult r = RunTeleop({"filter", WriteFile("defaults.csv", trace.csv)});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_EQ(r.out, ExpectedOutput(trace, OneEuroParams{}));
}

TEST(FilterCommandTest, OutputEqualsTheCoreFilterWithOptions) {
  const Trace trace = MakeTrace();
  const CliResult r = RunTeleop({"filter", "--min-cutoff", "2.5", "--beta", "0.3", "--d-cutoff",
                                 "1.5", WriteFile("options.csv", trace.csv)});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(r.out, ExpectedOutput(trace, OneEuroParams{2.5, 0.3, 1.5}));
  EXPECT_NE(r.out, ExpectedOutput(trace, OneEuroParams{}));  // the options took effect
}

TEST(FilterCommandTest, KeepsTheHeaderAndTheTimeTextAsRead) {
  // CRLF line ends, spaces around fields, a leading '+', trailing blank lines
  const std::string csv = " t , pos \r\n0.000,+1\r\n0.010, 1 \r\n0.020,1\r\n\r\n\n";
  const CliResult r = RunTeleop({"filter", WriteFile("layout.csv", csv)});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(r.out, " t , pos \n0.000,1\n0.010,1\n0.020,1\n");
}

TEST(FilterCommandTest, TimeOnlyAndHeaderOnlyFilesAreValid) {
  CliResult r = RunTeleop({"filter", WriteFile("header_only.csv", "a,t\n")});
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(r.out, "a,t\n");
  r = RunTeleop({"filter", WriteFile("t_only.csv", "t\n0.5\n0.75\n")});
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(r.out, "t\n0.5\n0.75\n");
}

TEST(FilterCommandTest, MalformedFilesExitTwoNamingTheLine) {
  struct Case {
    const char* name;
    std::string csv;
    int line;
    std::vector<std::string> words;  // what the message must also say
  };
  const std::vector<Case> cases = {
      {"empty", "", 1, {"empty", "'t'"}},
      {"blank_lines_only", "\n \n\n", 1, {"empty", "'t'"}},
      {"no_t", "time,x\n0,1\n", 1, {"'t'", "expected"}},
      {"duplicate", "t,x,y,x\n0,1,2,3\n", 1, {"'x'", "twice", "columns 2 and 4"}},
      {"unnamed", "t,,y\n0,1,2\n", 1, {"column 2", "expected a column name"}},
      {"too_few", "t,x,y\n0,1,2\n0.1,1\n", 3, {"expected 3 fields (t, x, y)", "found 2"}},
      {"too_many", "t,x\n0,1\n0.1,1,2\n", 3, {"expected 2 fields", "found 3"}},
      {"trailing_garbage", "t,x\n0,1\n0.1,1.0abc\n", 3, {"column 'x'", "finite number", "1.0abc"}},
      {"empty_field", "t,x\n0,\n", 2, {"column 'x'", "finite number", "''"}},
      {"nan", "t,x\n0,1\n0.1,nan\n", 3, {"column 'x'", "finite number", "'nan'"}},
      {"inf", "t,x\n0,-inf\n", 2, {"column 'x'", "finite number"}},
      {"overflow", "t,x\n0,1e999\n", 2, {"column 'x'", "finite number"}},
      {"quoted", "t,x\n0,\"1\"\n", 2, {"column 'x'", "finite number"}},
      {"double_sign", "t,x\n0,+-1\n", 2, {"column 'x'", "finite number"}},
      {"t_not_a_number", "x,t\n1,0\n1,zero\n", 3, {"column 't'", "finite number"}},
      {"t_nan", "t,x\nnan,1\n", 2, {"column 't'", "finite number"}},
      {"t_repeated", "t,x\n0,1\n0.01,1\n0.01,1\n", 4, {"column 't'", "strictly increasing"}},
      {"t_decreasing", "x,t\n1,0.5\n1,0.25\n", 3, {"column 't'", "after the previous row's 0.5"}},
      {"blank_line_inside", "t,x\n0,1\n\n0.1,2\n", 3, {"empty line", "2 fields"}},
      {"blank_before_header", "\nt,x\n0,1\n", 1, {"empty line", "header"}},
  };
  for (const Case& c : cases) {
    const std::string path = WriteFile(std::string(c.name) + ".csv", c.csv);
    const CliResult r = RunTeleop({"filter", path});
    EXPECT_EQ(r.code, kExitBadInput) << c.name;
    EXPECT_EQ(r.out, "") << c.name;
    const std::string where = path + ":" + std::to_string(c.line) + ": ";
    EXPECT_NE(r.err.find(where), std::string::npos) << c.name << ": " << r.err;
    for (const std::string& word : c.words) {
      EXPECT_NE(r.err.find(word), std::string::npos) << c.name << ": " << r.err;
    }
  }
}

TEST(FilterCommandTest, MissingFileExitsTwoNamingIt) {
  const std::string path = ::testing::TempDir() + "teleop_filter_test_does_not_exist.csv";
  CliResult r = RunTeleop({"filter", path});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find(path + ": cannot open"), std::string::npos) << r.err;
  r = RunTeleop({"filter", ::testing::TempDir()});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("is a directory"), std::string::npos) << r.err;
  r = RunTeleop({"filter"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.out, "");
}

TEST(FilterCommandTest, BadOptionsExitTwoNamingTheFlag) {
  const std::string path = WriteFile("good.csv", "t,x\n0,1\n0.1,2\n");
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--min-cutoff", "0"}, "--min-cutoff: min_cutoff_hz must be finite and > 0 Hz, got 0"},
      {{"--min-cutoff", "-1"}, "--min-cutoff: min_cutoff_hz must be finite and > 0 Hz, got -1"},
      {{"--min-cutoff", "inf"}, "--min-cutoff: min_cutoff_hz must be finite and > 0 Hz, got inf"},
      {{"--beta", "-0.5"}, "--beta: beta must be finite and >= 0, got -0.5"},
      {{"--beta", "nan"}, "--beta: beta must be finite and >= 0, got nan"},
      {{"--d-cutoff", "0"}, "--d-cutoff: d_cutoff_hz must be finite and > 0 Hz, got 0"},
      {{"--beta", "1.0abc"}, "--beta"},  // CLI11 refuses to convert it
  };
  for (const auto& [flags, message] : cases) {
    std::vector<std::string> args = {"filter"};
    args.insert(args.end(), flags.begin(), flags.end());
    args.push_back(path);
    const CliResult r = RunTeleop(args);
    EXPECT_EQ(r.code, kExitBadInput) << message;
    EXPECT_EQ(r.out, "") << message;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
  }
  // beta = 0 is allowed (a plain low-pass)
  EXPECT_EQ(RunTeleop({"filter", "--beta", "0", path}).code, kExitOk);
}

TEST(FilterCommandTest, HelpDocumentsTheCommand) {
  const CliResult r = RunTeleop({"filter", "--help"});
  EXPECT_EQ(r.code, kExitOk);
  for (const char* word : {"--min-cutoff", "--beta", "--d-cutoff", "'t'", "%.17g", "exits 2"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
  }
  EXPECT_NE(RunTeleop({"--help"}).out.find("filter"), std::string::npos);
}

}  // namespace
}  // namespace teleop::app
