// Study files and the command-line forms of a study: every block read, every bad input named with
// its position, Hydra's range, the shortest round-trip numbers.
#include "app/study/study_loader.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "app/model/source_tree.h"
#include "app/run/figure_catalog.h"
#include "app/scenario/yaml_fields.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

std::string BoxPress() { return SourceTreeRoot() + "/scenarios/box_press.yaml"; }

// a study file in the test's directory naming box_press (absolute: the directory is elsewhere)
std::string WriteStudy(const std::string& body, const std::string& name = "study.yaml") {
  return testing::WriteTempFile(name, "scenarios: " + BoxPress() + "\n" + body);
}

// the message of loading `body` as a study, from "study.yaml" on
std::string ErrorOf(const std::string& body) {
  try {
    LoadStudy(WriteStudy(body));
  } catch (const BadInputError& e) {
    const std::string what = e.what();
    const std::size_t at = what.find("study.yaml");
    return at == std::string::npos ? what : what.substr(at);
  }
  return "no error";
}

std::vector<std::string> Texts(const std::vector<StudyValue>& values) {
  std::vector<std::string> texts;
  for (const StudyValue& v : values) texts.push_back(v.text);
  return texts;
}

TEST(StudyLoader, ReadsEveryBlock) {
  const std::string path = WriteStudy(R"(name: coupling
grid:
  haptics.stiffness_n_per_m: [200, 400.0, 8e2]
  faults.latency_s: range(0, 0.15, 0.05)
  mapping.offset_m: [[0, 0, 0], [0.1, 0, 0]]
list:
  - {ik.solver: rrmc}
  - {ik.solver: seiko, ik.position_only: true}
random:
  n: 5
  seed: 11
  filter.beta: {uniform: [0, 0.02]}
  filter.min_cutoff_hz: {log_uniform: [0.1, 10]}
  haptics.reference: {choice: [raw, expected]}
seeds: 3
figures: [feedback.max_force_n, contact.first_contact_s]
expect:
  feedback.max_force_n: {max: 3.3}
  contact: {first_contact_s: {min: 1}}
plot:
  - {figure: feedback.max_force_n, x: faults.latency_s}
  - {figure: feedback.max_force_n, x: faults.latency_s, y: haptics.stiffness_n_per_m}
slurm: {partition: short, time: "1-00:30:00", cpus_per_task: 2, mem: 2G, max_parallel: 50,
        runs_per_task: 10, extra_sbatch: ["--qos=short", "--account=lab"]}
)");
  const Study s = LoadStudy(path);
  EXPECT_EQ(s.name, "coupling");
  EXPECT_EQ(s.source_path, std::filesystem::absolute(path).lexically_normal().string());
  ASSERT_EQ(s.scenarios.size(), 1u);
  EXPECT_EQ(s.scenarios[0], std::filesystem::path(BoxPress()).lexically_normal().string());
  ASSERT_EQ(s.grid.size(), 3u);
  EXPECT_EQ(s.grid[0].key, "haptics.stiffness_n_per_m");
  // as written: an override parses the text as YAML, as --set does
  EXPECT_EQ(Texts(s.grid[0].values), (std::vector<std::string>{"200", "400.0", "8e2"}));
  EXPECT_EQ(s.grid[0].values[1].prefix, path + ":4:36: ");
  EXPECT_EQ(Texts(s.grid[1].values), (std::vector<std::string>{"0", "0.05", "0.1"}));
  EXPECT_EQ(Texts(s.grid[2].values), (std::vector<std::string>{"[0, 0, 0]", "[0.1, 0, 0]"}));
  ASSERT_EQ(s.list.size(), 2u);
  ASSERT_EQ(s.list[1].values.size(), 2u);
  EXPECT_EQ(s.list[1].values[1].first, "ik.position_only");
  EXPECT_EQ(s.list[1].values[1].second.text, "true");
  EXPECT_EQ(s.random.n, 5);
  EXPECT_EQ(s.random.seed, 11u);
  ASSERT_EQ(s.random.axes.size(), 3u);
  EXPECT_EQ(s.random.axes[1].kind, RandomKind::kLogUniform);
  EXPECT_EQ(s.random.axes[1].lo, 0.1);
  EXPECT_EQ(s.random.axes[1].hi, 10.0);
  EXPECT_EQ(s.random.axes[2].kind, RandomKind::kChoice);
  EXPECT_EQ(Texts(s.random.axes[2].choices), (std::vector<std::string>{"raw", "expected"}));
  EXPECT_EQ(s.seeds, (std::vector<unsigned>{0, 1, 2}));
  EXPECT_EQ(s.figures,
            (std::vector<std::string>{"feedback.max_force_n", "contact.first_contact_s"}));
  ASSERT_EQ(s.expect.size(), 2u);
  EXPECT_EQ(s.expect[0].metric, "feedback.max_force_n");
  EXPECT_EQ(s.expect[0].max, 3.3);
  EXPECT_EQ(s.expect[1].metric, "contact.first_contact_s");
  EXPECT_EQ(s.expect[1].min, 1.0);
  ASSERT_EQ(s.plots.size(), 2u);
  EXPECT_EQ(s.plots[0].y, "");
  EXPECT_EQ(s.plots[1].y, "haptics.stiffness_n_per_m");
  EXPECT_EQ(s.plots[1].by, "");
  EXPECT_EQ(s.plots[1].prefix, path + ":23:5: ");

  EXPECT_EQ(s.slurm.partition, "short");
  EXPECT_EQ(s.slurm.time, "1-00:30:00");
  EXPECT_EQ(s.slurm.cpus_per_task, 2);
  EXPECT_EQ(s.slurm.mem, "2G");
  EXPECT_EQ(s.slurm.max_parallel, 50);
  EXPECT_EQ(s.slurm.runs_per_task, 10);
  EXPECT_EQ(s.slurm.extra_sbatch, (std::vector<std::string>{"--qos=short", "--account=lab"}));
}

TEST(StudyLoader, APlotAgainstAFigureHasALinePerValueOfBy) {
  const Study s = LoadStudy(
      WriteStudy("figures: [filter.filtered_jitter_m, filter.lag_s]\n"
                 "plot: [{figure: filter.filtered_jitter_m, x: filter.lag_s, by: filter.beta}]\n"));
  ASSERT_EQ(s.plots.size(), 1u);
  EXPECT_EQ(s.plots[0].figure, "filter.filtered_jitter_m");
  EXPECT_EQ(s.plots[0].x, "filter.lag_s");
  EXPECT_EQ(s.plots[0].y, "");
  EXPECT_EQ(s.plots[0].by, "filter.beta");
}

TEST(StudyLoader, DefaultsAreTheFileNameEveryFigureAndOneRelativeScenario) {
  const std::string dir = testing::TestTempDir();
  std::filesystem::create_directories(dir + "/sub");
  testing::WriteTempFile("sub/press.yaml", "duration_s: 1\n");
  const Study s = LoadStudy(testing::WriteTempFile("latency.yaml", "scenarios: sub/press.yaml\n"));
  EXPECT_EQ(s.name, "latency");
  EXPECT_EQ(s.scenarios,
            (std::vector<std::string>{
                std::filesystem::absolute(dir + "/sub/press.yaml").lexically_normal().string()}));
  EXPECT_EQ(s.figures, FigureCatalog());
  EXPECT_TRUE(s.grid.empty());
  EXPECT_TRUE(s.seeds.empty());
  EXPECT_EQ(s.random.n, 0);
  EXPECT_EQ(s.slurm.runs_per_task, 1);
}

TEST(StudyLoader, BadInputNamesFileLineAndKey) {
  EXPECT_EQ(ErrorOf("gird: {a: [1]}\n"),
            "study.yaml:2:1: gird: unknown key (expected one of: name, scenarios, grid, list, "
            "random, seeds, figures, plot, slurm, set, expect, scenario_expect)");
  EXPECT_EQ(ErrorOf("grid: {faults.latency_s: [0]}\ngrid: {faults.latency_s: [1]}\n"),
            "study.yaml:3:1: grid: set twice (lines 2 and 3); expected each key once");
  EXPECT_EQ(ErrorOf("grid:\n  faults.latency_s: []\n"),
            "study.yaml:3:21: grid.faults.latency_s: expected at least one value, got an empty "
            "list");
  EXPECT_EQ(ErrorOf("grid: {}\n"),
            "study.yaml:2:7: grid: expected a map of key: [values] with at least one key");
  EXPECT_EQ(ErrorOf("grid:\n  faults.latency_s: range(0, 1, 0)\n"),
            "study.yaml:3:21: grid.faults.latency_s: range: the step must not be 0");
  EXPECT_EQ(ErrorOf("grid:\n  faults.latency_s: range(0, x)\n"),
            "study.yaml:3:21: grid.faults.latency_s: expected range(start, stop, step), "
            "range(start, stop) or range(stop), got 'range(0, x)' ('x' is not a number)");
  EXPECT_EQ(ErrorOf("grid:\n  faults.latency_s: 0.1\n"),
            "study.yaml:3:21: grid.faults.latency_s: expected a list of values or range(...)");
  EXPECT_EQ(ErrorOf("figures: [feedback.max_force]\n").substr(0, 75),
            "study.yaml:2:11: figures: unknown summary figure 'feedback.max_force' (expe");
  EXPECT_EQ(ErrorOf("expect: {feedback.max_force_n: {max: 1, min: 2}}\n"),
            "study.yaml:2:10: expect.feedback.max_force_n: min is above max");
  EXPECT_EQ(ErrorOf("expect: {feedback.max_force_n: {maxx: 1}}\n").substr(0, 59),
            "study.yaml:2:33: expect.feedback.max_force_n.maxx: unknown ");
  EXPECT_EQ(ErrorOf("random: {n: 3, x.y: {log_uniform: [0, 1]}}\n"),
            "study.yaml:2:35: random.x.y.log_uniform: expected 0 < low (a log-uniform draw)");
  EXPECT_EQ(ErrorOf("random: {n: 3, x.y: {normal: [0, 1]}}\n"),
            "study.yaml:2:22: random.x.y: unknown distribution 'normal' (expected uniform, "
            "log_uniform or choice)");
  EXPECT_EQ(ErrorOf("random: {seed: 3, x.y: {uniform: [0, 1]}}\n"),
            "study.yaml:2:9: random.n: expected the number of samples");
  EXPECT_EQ(ErrorOf("random: {n: 0, x.y: {uniform: [0, 1]}}\n"),
            "study.yaml:2:13: random.n: expected a whole number in [1, 1000000], got 0");
  EXPECT_EQ(ErrorOf("seeds: -2\n"),
            "study.yaml:2:8: seeds: expected a count N or a list of seeds (integers 0 to "
            "4294967295), got '-2'");
  EXPECT_EQ(ErrorOf("seeds: [1, 1]\n"), "study.yaml:2:8: seeds: expected each seed once");
  EXPECT_EQ(ErrorOf("plot: [{figure: feedback.max_force_n}]\n"),
            "study.yaml:2:8: plot[0].x: expected a varied key");
  EXPECT_EQ(ErrorOf("plot: [{figure: feedback.max_force_n, x: a, y: a}]\n"),
            "study.yaml:2:48: plot[0].y: expected a key other than x");
  EXPECT_EQ(ErrorOf("figures: [contact.ticks]\nplot: [{figure: feedback.max_force_n, x: a}]\n"),
            "study.yaml:3:8: plot: feedback.max_force_n is not among the study's figures (add it "
            "to figures:)");
  EXPECT_EQ(ErrorOf("plot: [{figure: feedback.max_force_n, x: a, z: b}]\n").substr(0, 42),
            "study.yaml:2:45: plot[0].z: unknown key (e");
  EXPECT_EQ(ErrorOf("plot: [{figure: feedback.max_force_n, x: a, y: b, by: c}]\n"),
            "study.yaml:2:55: plot[0].by: a heatmap (y) has no lines; expected either y or by");
  EXPECT_EQ(ErrorOf("plot: [{figure: feedback.max_force_n, x: a, by: a}]\n"),
            "study.yaml:2:49: plot[0].by: expected a key other than x");
  EXPECT_EQ(ErrorOf("plot: [{figure: feedback.max_force_n, x: a, by: ''}]\n"),
            "study.yaml:2:49: plot[0].by: expected a varied key");
  // x naming a figure: it must be among the results' columns too
  EXPECT_EQ(ErrorOf("figures: [contact.ticks]\nplot: [{figure: contact.ticks, x: filter.lag_s}]\n"),
            "study.yaml:3:8: plot: filter.lag_s is not among the study's figures (add it to "
            "figures:)");
  EXPECT_EQ(ErrorOf("slurm: {time: 10min}\n"),
            "study.yaml:2:15: slurm.time: expected a Slurm time limit (MM, MM:SS, HH:MM:SS, "
            "D-HH, D-HH:MM or D-HH:MM:SS), got '10min'");
  EXPECT_EQ(ErrorOf("slurm: {mem: 2GB}\n"),
            "study.yaml:2:14: slurm.mem: expected a memory size such as 2G or 500M, got '2GB'");
  EXPECT_EQ(ErrorOf("slurm: {extra_sbatch: [qos=short]}\n"),
            "study.yaml:2:24: slurm.extra_sbatch: expected an sbatch option on one line, e.g. "
            "\"--qos=short\"");
  EXPECT_EQ(ErrorOf("slurm: {nodes: 2}\n").substr(0, 40),
            "study.yaml:2:9: slurm.nodes: unknown key");
}

TEST(StudyLoader, AMissingScenarioIsNamedAtItsLine) {
  const std::string path =
      testing::WriteTempFile("study.yaml", "scenarios:\n  - " + BoxPress() + "\n  - nope.yaml\n");
  try {
    LoadStudy(path);
    FAIL() << "loaded";
  } catch (const StudyError& e) {
    const std::string what = e.what();
    const std::string expected = path + ":3:5: scenarios[1]: expected a scenario file";
    EXPECT_EQ(what.substr(0, expected.size()), expected);
  }
  EXPECT_THROW(LoadStudy(testing::WriteTempFile("none.yaml", "name: x\n")), StudyError);
}

TEST(StudyLoader, AStudyFileIsTheOneWithScenarios) {
  EXPECT_TRUE(IsStudyFile(WriteStudy("")));
  EXPECT_FALSE(IsStudyFile(BoxPress()));
  EXPECT_THROW(IsStudyFile(testing::TestTempDir() + "/absent.yaml"), ScenarioError);
}

TEST(StudyLoader, RangeIsHydrasWithoutTheRunningSumsDrift) {
  using V = std::vector<std::string>;
  EXPECT_EQ(RangeValues("range(0, 0.3, 0.1)", ""), (V{"0", "0.1", "0.2"}));
  EXPECT_EQ(RangeValues("range(0, 0.15, 0.05)", ""), (V{"0", "0.05", "0.1"}));
  EXPECT_EQ(RangeValues("range(5)", ""), (V{"0", "1", "2", "3", "4"}));
  EXPECT_EQ(RangeValues("range(2, 5)", ""), (V{"2", "3", "4"}));
  EXPECT_EQ(RangeValues("range(10, 0, -4)", ""), (V{"10", "6", "2"}));
  EXPECT_EQ(RangeValues("range(1, 0, -0.25)", ""), (V{"1", "0.75", "0.5", "0.25"}));
  EXPECT_EQ(RangeValues("range(0.5, 2)", ""), (V{"0.5", "1.5"}));
  EXPECT_EQ(RangeValues("range(1e-3, 4e-3, 1e-3)", ""), (V{"0.001", "0.002", "0.003"}));
  EXPECT_EQ(RangeValues("range(0, 1, 0.1)", "").size(), 10u);
  const auto error = [](const std::string& text) {
    try {
      RangeValues(text, "--grid k=" + text + ": ");
    } catch (const StudyError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("range(1, 0)"),
            "--grid k=range(1, 0): range: no values (stop is excluded; with start 1 and stop 0 "
            "the step must be negative)");
  EXPECT_EQ(error("range(0, 1, 0)"), "--grid k=range(0, 1, 0): range: the step must not be 0");
  EXPECT_EQ(error("range(0, 1, 2, 3)"),
            "--grid k=range(0, 1, 2, 3): expected range(start, stop, step), range(start, stop) "
            "or range(stop), got 'range(0, 1, 2, 3)'");
  EXPECT_EQ(error("range(0, 1"),
            "--grid k=range(0, 1: expected range(start, stop, step), range(start, stop) or "
            "range(stop), got 'range(0, 1'");
}

// found by tests/fuzz/study_loader_fuzz.cc: a scenario name too long for the file system made
// std::filesystem throw out of the loader (an uncaught exception in `teleop sweep`)
TEST(StudyLoader, AScenarioNameTooLongForTheFileSystemIsABadPath) {
  const std::string name(300, 'x');
  std::string error;
  try {
    LoadStudy(testing::WriteTempFile("long.yaml", "scenarios: [" + name + ".yaml]\n"));
  } catch (const StudyError& e) {
    error = e.what();
  }
  const std::size_t at = error.find("long.yaml:1:13: scenarios[0]: expected a scenario file");
  EXPECT_NE(at, std::string::npos) << error;
  EXPECT_NE(error.find(name + ".yaml' cannot be checked (File name too long)"), std::string::npos)
      << error;
  EXPECT_THROW(SuiteStudy({testing::TestTempDir() + "/" + name + ".yaml"}), StudyError);
}

// found while writing tests/fuzz/study_loader_fuzz.cc (inputs run through its driver): an
// exponent of INT_MIN overflowed the decimals count (undefined behaviour), a range of a million
// values was made before it was refused, and a million seeds went through a set (seconds each)
TEST(StudyLoader, RangeCountsItsValuesFirstAndAnyExponentIsFine) {
  using V = std::vector<std::string>;
  EXPECT_EQ(RangeValues("range(1e-2147483648, 2, 1)", ""), (V{"0", "1"}));
  EXPECT_EQ(RangeValues("range(0, 10000)", "").size(), kMaxRangeValues);
  try {
    RangeValues("range(0, 1e300, 1e294)", "x: ");
    FAIL();
  } catch (const StudyError& e) {
    EXPECT_STREQ(e.what(), "x: range: 1000000 values; expected at most 10000");
  }
  EXPECT_THROW(RangeValues("range(0, 10001)", ""), StudyError);
  EXPECT_THROW(RangeValues("range(-1e308, 1e308, 1)", ""), StudyError);  // the span overflows
  Study study;
  SetSeedsOption("1000000", &study);  // the largest count: no set of a million to check
  EXPECT_EQ(study.seeds.size(), 1000000u);
  EXPECT_EQ(study.seeds.back(), 999999u);
}

TEST(StudyLoader, ShortestDoubleReadsBackExactly) {
  EXPECT_EQ(ShortestDouble(0.1), "0.1");
  EXPECT_EQ(ShortestDouble(100), "100");
  EXPECT_EQ(ShortestDouble(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(ShortestDouble(1.0 / 3), "0.3333333333333333");
  EXPECT_EQ(ShortestDouble(1e-20), "1e-20");
  EXPECT_EQ(ShortestDouble(-2.5), "-2.5");
  EXPECT_EQ(ShortestDouble(1e6), "1000000");
  EXPECT_EQ(ShortestDouble(1234.5), "1234.5");
}

TEST(StudyLoader, CommandLineGridSeedsAndSet) {
  Study s = SuiteStudy({BoxPress()});
  EXPECT_EQ(s.name, "box_press");
  AddGridOption("faults.latency_s=0,0.05,0.1", &s);
  AddGridOption("mapping.offset_m=[0, 0, 0],[0.1,0,0]", &s);
  AddGridOption("haptics.stiffness_n_per_m=range(100, 400, 100)", &s);
  ASSERT_EQ(s.grid.size(), 3u);
  EXPECT_EQ(Texts(s.grid[0].values), (std::vector<std::string>{"0", "0.05", "0.1"}));
  EXPECT_EQ(s.grid[0].values[0].prefix, "--grid ");
  EXPECT_EQ(Texts(s.grid[1].values), (std::vector<std::string>{"[0, 0, 0]", "[0.1,0,0]"}));
  EXPECT_EQ(Texts(s.grid[2].values), (std::vector<std::string>{"100", "200", "300"}));
  SetSeedsOption("3", &s);
  EXPECT_EQ(s.seeds, (std::vector<unsigned>{0, 1, 2}));
  SetSeedsOption("4,8", &s);
  EXPECT_EQ(s.seeds, (std::vector<unsigned>{4, 8}));
  AddSetOption("duration_s=1", &s);
  ASSERT_EQ(s.set.size(), 1u);
  EXPECT_EQ(s.set[0].text, "duration_s=1");

  const auto error = [&s](void (*add)(const std::string&, Study*), const std::string& text) {
    try {
      add(text, &s);
    } catch (const StudyError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(AddGridOption, "faults.latency_s"),
            "--grid faults.latency_s: expected KEY=V1,V2,... or KEY=range(start, stop, step), "
            "e.g. faults.latency_s=0,0.05,0.1");
  EXPECT_EQ(error(AddGridOption, "faults.latency_s=0,,1"),
            "--grid faults.latency_s=0,,1: an empty value (expected V1,V2,...)");
  EXPECT_EQ(error(AddGridOption, "faults.latency_s=range(0;1)"),
            "--grid faults.latency_s=range(0;1): expected range(start, stop, step), range(start, "
            "stop) or range(stop), got 'range(0;1)' ('0;1' is not a number)");
  EXPECT_EQ(error(SetSeedsOption, "0"), "--seeds 0: expected a count of seeds in [1, 1000000]");
  EXPECT_EQ(error(SetSeedsOption, "a"),
            "--seeds a: expected a count N or a list of seeds (integers 0 to 4294967295), got "
            "'a'");
  EXPECT_EQ(error(AddSetOption, "duration_s"),
            "--set duration_s: expected key=value (e.g. haptics.deadband_m=0.003)");
  EXPECT_EQ(SuiteStudy({BoxPress(), BoxPress()}).name, "suite");
  EXPECT_THROW(SuiteStudy({testing::TestTempDir() + "/absent.yaml"}), StudyError);
}

TEST(StudyLoader, SetAppliesToEveryRunAndScenarioExpectCanBeDropped) {
  const std::string path = WriteStudy(R"(set:
  duration_s: 4
  master.synthetic.press_m: [0, -0.065, 0]
scenario_expect: false
)");
  const Study s = LoadStudy(path);
  ASSERT_EQ(s.set.size(), 2u);
  EXPECT_EQ(s.set[0].text, "duration_s=4");
  EXPECT_EQ(s.set[1].text, "master.synthetic.press_m=[0, -0.065, 0]");
  EXPECT_EQ(s.set[0].prefix, path + ":3:15: ");
  EXPECT_FALSE(s.scenario_expect);
  EXPECT_TRUE(LoadStudy(WriteStudy("seeds: 2\n")).scenario_expect);
  EXPECT_EQ(ErrorOf("set: {}\n"),
            "study.yaml:2:6: set: expected a map of key: value with at least one key");
  EXPECT_THROW(LoadStudy(WriteStudy("set: {a..b: 4}\n")), BadInputError);
  EXPECT_EQ(ErrorOf("scenario_expect: maybe\n"),
            "study.yaml:2:18: scenario_expect: expected true or false, got 'maybe'");
}

}  // namespace
}  // namespace teleop::app
