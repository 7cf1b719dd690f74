// A study's runs: the order of the product, the seeded draws, one source per key, every run
// checked in full before anything runs (naming the study's line), a run being exactly a
// `teleop run`, and the texts that describe the runs.
#include "app/study/study_expansion.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "app/model/source_tree.h"
#include "app/scenario/scenario_loader.h"
#include "app/study/study_loader.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

std::string Scenario(const std::string& name) {
  return SourceTreeRoot() + "/scenarios/" + name + ".yaml";
}

Study LoadBody(const std::string& body, const std::string& scenarios = "") {
  return LoadStudy(testing::WriteTempFile(
      "study.yaml",
      "scenarios: " + (scenarios.empty() ? Scenario("box_press") : scenarios) + "\n" + body));
}

std::string Joined(const StudyRun& run) {
  std::string text;
  for (const std::string& a : Assignments(run)) text += (text.empty() ? "" : " ") + a;
  return text;
}

// the message of expanding and checking `study`, from "study.yaml" (or "--") on
std::string CheckError(const Study& study) {
  try {
    CheckStudyRuns(study, ExpandStudy(study));
  } catch (const BadInputError& e) {
    const std::string what = e.what();
    const std::size_t at = std::min(what.find("study.yaml"), what.find("--"));
    return at == std::string::npos ? what : what.substr(at);
  }
  return "no error";
}

TEST(StudyExpansion, TheProductIsScenariosGridListRandomSeedsTheLastGridKeyFastest) {
  Study s = LoadBody(
      "grid: {a.x: [1, 2], a.y: [3, 4, 5]}\n"
      "list: [{b: 6}, {b: 7, c: 8}]\n"
      "seeds: [10, 11]\n",
      "[" + Scenario("box_press") + ", " + Scenario("free_motion") + "]");
  AddSetOption("duration_s=1", &s);
  const std::vector<StudyRun> runs = ExpandStudy(s);
  ASSERT_EQ(runs.size(), 2u * 6u * 2u * 2u);
  EXPECT_EQ(runs[0].id, "0000");
  EXPECT_EQ(runs[47].id, "0047");
  EXPECT_EQ(Joined(runs[0]), "duration_s=1 a.x=1 a.y=3 b=6 seed=10");
  EXPECT_EQ(Joined(runs[1]), "duration_s=1 a.x=1 a.y=3 b=6 seed=11");
  EXPECT_EQ(Joined(runs[2]), "duration_s=1 a.x=1 a.y=3 b=7 c=8 seed=10");
  EXPECT_EQ(Joined(runs[4]), "duration_s=1 a.x=1 a.y=4 b=6 seed=10");
  EXPECT_EQ(Joined(runs[12]), "duration_s=1 a.x=2 a.y=3 b=6 seed=10");
  EXPECT_EQ(runs[23].scenario, 0u);
  EXPECT_EQ(runs[24].scenario, 1u);
  EXPECT_EQ(Joined(runs[24]), Joined(runs[0]));
  EXPECT_EQ(runs[2].varied,
            (std::vector<std::pair<std::string, std::string>>{
                {"a.x", "1"}, {"a.y", "3"}, {"b", "7"}, {"c", "8"}, {"seed", "10"}}));
  EXPECT_EQ(runs[0].overrides[1].prefix, testing::TestTempDir() + "/study.yaml:2:14: ");
  EXPECT_EQ(runs[0].overrides[0].prefix, "--set ");
  EXPECT_EQ(VariedKeys(s), (std::vector<std::string>{"a.x", "a.y", "b", "c", "seed", "scenario"}));
  // no factor: one run of each scenario, as it is
  const std::vector<StudyRun> plain = ExpandStudy(SuiteStudy({Scenario("box_press")}));
  ASSERT_EQ(plain.size(), 1u);
  EXPECT_TRUE(plain[0].overrides.empty());
}

TEST(StudyExpansion, IdsWidenPast9999) {
  Study s = SuiteStudy({Scenario("box_press")});
  AddGridOption("a=range(0, 101)", &s);  // two axes: one range makes at most kMaxRangeValues
  AddGridOption("b=range(0, 100)", &s);
  const std::vector<StudyRun> runs = ExpandStudy(s);
  ASSERT_EQ(runs.size(), 10100u);
  EXPECT_EQ(runs.front().id, "00000");
  EXPECT_EQ(runs.back().id, "10099");
}

// The draws are fixed by the formulas of study_expansion.h, not by a library's distribution.
TEST(StudyExpansion, RandomDrawsAreSeededAndIndependentOfTheLibrary) {
  std::mt19937_64 engine;  // [rand.predef]: the 10000th output of the default engine
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ull);

  const Study s = LoadBody(
      "random:\n  n: 3\n  seed: 1\n  filter.beta: {uniform: [0, 0.02]}\n"
      "  filter.min_cutoff_hz: {log_uniform: [0.1, 10]}\n"
      "  haptics.reference: {choice: [raw, expected]}\n");
  const std::vector<StudyRun> runs = ExpandStudy(s);
  ASSERT_EQ(runs.size(), 3u);
  std::mt19937_64 reference(1);
  for (const StudyRun& run : runs) {
    ASSERT_EQ(run.varied.size(), 3u);
    const double u0 = static_cast<double>(reference() >> 11) * 0x1.0p-53;
    const double u1 = static_cast<double>(reference() >> 11) * 0x1.0p-53;
    const double u2 = static_cast<double>(reference() >> 11) * 0x1.0p-53;
    EXPECT_EQ(run.varied[0].second, ShortestDouble(0.02 * u0));
    EXPECT_EQ(run.varied[1].second,
              ShortestDouble(std::exp(std::log(0.1) + (std::log(10.0) - std::log(0.1)) * u1)));
    EXPECT_EQ(run.varied[2].second, u2 < 0.5 ? "raw" : "expected");
  }
  // the first value, as every platform must print it
  EXPECT_EQ(runs[0].varied[0].second, "0.0026775328802506526");
  EXPECT_EQ(Joined(ExpandStudy(s)[2]), Joined(runs[2]));  // reproducible
  EXPECT_EQ(runs[0].overrides[0].prefix,
            testing::TestTempDir() + "/study.yaml:5:3: random sample 0: ");
}

TEST(StudyExpansion, AKeyHasOneSourceAndAPlottedKeyMustVary) {
  const auto error = [](Study s) {
    try {
      ExpandStudy(s);
    } catch (const StudyError& e) {
      const std::string what = e.what();
      return what.substr(std::min(what.find("study.yaml"), what.find("--")));
    }
    return std::string("no error");
  };
  Study s = LoadBody("grid: {faults.latency_s: [0, 0.1]}\n");
  AddGridOption("faults.latency_s=0.2", &s);
  EXPECT_EQ(error(s), "--grid faults.latency_s: set twice by grid; expected each key once");
  s = LoadBody("grid: {faults.latency_s: [0, 0.1]}\n");
  AddSetOption("faults.latency_s=0.2", &s);
  EXPECT_EQ(error(s),
            "study.yaml:2:27: faults.latency_s: set by --set and by grid; expected one source "
            "for each key");
  EXPECT_EQ(error(LoadBody("grid: {seed: [1, 2]}\nseeds: 2\n")),
            "study.yaml:3:8: seed: set by grid and by seeds; expected one source for each key");
  EXPECT_THROW(LoadBody("list: [{a: 1, a: 2}]\n"), ScenarioError);  // ParseYaml's check
  EXPECT_EQ(error(LoadBody("grid: {faults.latency_s: [0, 0.1], faults.jitter_s: [0]}\n"
                           "plot: [{figure: feedback.max_force_n, x: faults.latency_s,"
                           " y: faults.jitter_s}]\n")),
            "study.yaml:3:8: plot: faults.jitter_s does not vary in this study (varied: "
            "faults.latency_s)");
  // x a figure (not a varied key): a line per value of by
  const std::string two_keys = "grid: {filter.beta: [0, 0.01], filter.min_cutoff_hz: [1, 2]}\n";
  EXPECT_EQ(error(LoadBody(two_keys + "plot: [{figure: filter.filtered_jitter_m, x: filter.lag_s,"
                                      " by: filter.beta}]\n")),
            "no error");
  EXPECT_EQ(
      error(LoadBody(two_keys + "plot: [{figure: filter.filtered_jitter_m, x: filter.lag}]\n")),
      "study.yaml:3:8: plot: filter.lag does not vary in this study and is not one of its "
      "figures (varied: filter.beta, filter.min_cutoff_hz)");
  EXPECT_EQ(error(LoadBody(two_keys + "plot: [{figure: filter.filtered_jitter_m, x: filter.lag_s,"
                                      " y: filter.beta}]\n")),
            "study.yaml:3:8: plot: a heatmap's x must be a varied key, not the figure "
            "filter.lag_s");
  EXPECT_EQ(error(LoadBody(two_keys + "plot: [{figure: filter.filtered_jitter_m, x: filter.beta,"
                                      " by: filter.min_cutoff_hz}]\n")),
            "study.yaml:3:8: plot: by: is for x a figure (against the varied key filter.beta "
            "there is a line per value of the other varied keys already)");
  EXPECT_EQ(error(LoadBody(two_keys + "plot: [{figure: filter.filtered_jitter_m, x: filter.lag_s,"
                                      " by: seed}]\n")),
            "study.yaml:3:8: plot: seed does not vary in this study (varied: filter.beta, "
            "filter.min_cutoff_hz)");
  // a key of some list entries only varies (it is absent from the others)
  EXPECT_EQ(VariedKeys(LoadBody("list: [{a: 1}, {a: 1, b: 2}]\n")),
            (std::vector<std::string>{"b"}));
}

// A run of a study is exactly `teleop run SCENARIO --set ...` with its overrides.
TEST(StudyExpansion, ARunIsExactlyTeleopRunWithItsOverrides) {
  const Study s = LoadBody(
      "grid:\n  haptics.stiffness_n_per_m: [200, 400]\n  faults.latency_s: range(0, 0.1, 0.05)\n"
      "random: {n: 2, seed: 5, filter.beta: {uniform: [0, 0.02]}}\n"
      "seeds: 2\n",
      "[" + Scenario("box_press") + ", " + Scenario("rrmc_circle") + "]");
  const std::vector<StudyRun> runs = ExpandStudy(s);
  ASSERT_EQ(runs.size(), 2u * 4u * 2u * 2u);
  const StudyScenarios scenarios(s);
  for (const std::size_t k : {std::size_t{5}, std::size_t{27}}) {
    const StudyRun& run = runs[k];
    const app::Scenario via_study = scenarios.Load(run);
    const app::Scenario via_run = LoadScenario(s.scenarios[run.scenario], Assignments(run));
    EXPECT_EQ(ResolvedYaml(via_study), ResolvedYaml(via_run)) << "run " << run.id;
    EXPECT_EQ(via_study.overrides, via_run.overrides);
  }
  EXPECT_EQ(scenarios.Load(runs[27]).variants.size(),
            LoadScenario(Scenario("rrmc_circle")).variants.size());
  EXPECT_EQ(scenarios.Load(runs[5]).faults.latency_s, 0.05);
  EXPECT_EQ(scenarios.Load(runs[5]).seed, 1u);
}

TEST(StudyExpansion, EveryRunIsCheckedInFullNamingTheStudysLine) {
  EXPECT_EQ(CheckError(LoadBody("grid:\n  haptics.stifness_n_per_m: [1, 2]\n")),
            "study.yaml:3:30: haptics.stifness_n_per_m: unknown key (expected one of: "
            "stiffness_n_per_m, deadband_m, damping_ns_per_m, max_force_n, ramp_time_s, "
            "reference, passivity) (run 0000)");
  EXPECT_EQ(CheckError(LoadBody("grid:\n  haptics.stiffness_n_per_m: [100, 200, 2e5]\n")),
            "study.yaml:3:41: haptics.stiffness_n_per_m: expected a number in [0, 1e+05], got "
            "2e5 (run 0002)");
  EXPECT_EQ(CheckError(LoadBody("list: [{ik.solver: rrmc}, {ik.solver: qp}]\n")),
            "study.yaml:2:39: ik.solver: expected one of rrmc, seiko, got 'qp' (run 0001)");
  Study s = SuiteStudy({Scenario("box_press")});
  AddGridOption("rates.log_every=1,0.5", &s);
  EXPECT_EQ(CheckError(s).substr(0, 34), "--grid rates.log_every: expected a");
  // the deep check (CheckScenarioInputs): a file that exists but MuJoCo cannot compile
  const std::string broken =
      testing::WriteTempFile("broken.xml", "<mujoco><worldbody><body></mujoco>");
  const std::string deep =
      CheckError(LoadBody("list: [{seed: 1}, {robot.model: " + broken + "}]\n"));
  EXPECT_EQ(deep.substr(0, 13), "study.yaml:2:") << deep;
  EXPECT_NE(deep.find(": robot.model: expected an MJCF MuJoCo compiles: "), std::string::npos)
      << deep;
  EXPECT_NE(deep.find("(run 0001)"), std::string::npos) << deep;
  // good runs: the scenario's name and seed for the table
  const Study good = LoadBody("seeds: [3, 9]\n");
  const std::vector<CheckedRun> checked = CheckStudyRuns(good, ExpandStudy(good));
  ASSERT_EQ(checked.size(), 2u);
  EXPECT_EQ(checked[1].scenario_name, "box_press");
  EXPECT_EQ(checked[1].seed, 9u);
}

TEST(StudyExpansion, TheRunTableAndTheResolvedStudy) {
  Study s = LoadBody("name: tiny\ngrid: {haptics.stiffness_n_per_m: [200, 400]}\nseeds: [1, 2]\n");
  AddSetOption("duration_s=1", &s);
  const std::vector<StudyRun> runs = ExpandStudy(s);
  const std::vector<CheckedRun> checked = CheckStudyRuns(s, runs);
  std::ostringstream table;
  PrintRunTable(s, runs, checked, table);
  EXPECT_EQ(table.str(),
            "study tiny: 4 runs of 1 scenario, every run with --set duration_s=1\n"
            "id    scenario   seed  overrides\n"
            "0000  box_press  1     haptics.stiffness_n_per_m=200\n"
            "0001  box_press  2     haptics.stiffness_n_per_m=200\n"
            "0002  box_press  1     haptics.stiffness_n_per_m=400\n"
            "0003  box_press  2     haptics.stiffness_n_per_m=400\n");
  const std::string box = s.scenarios[0];
  EXPECT_EQ(
      StudyResolvedYaml(s, runs, checked),
      "name: tiny\n"
      "source: " +
          s.source_path +
          "\n"
          "runs:\n"
          "  - id: \"0000\"\n"
          "    scenario: " +
          box +
          "\n"
          "    seed: 1\n"
          "    overrides: [\"duration_s=1\", \"haptics.stiffness_n_per_m=200\", \"seed=1\"]\n"
          "  - id: \"0001\"\n"
          "    scenario: " +
          box +
          "\n"
          "    seed: 2\n"
          "    overrides: [\"duration_s=1\", \"haptics.stiffness_n_per_m=200\", \"seed=2\"]\n"
          "  - id: \"0002\"\n"
          "    scenario: " +
          box +
          "\n"
          "    seed: 1\n"
          "    overrides: [\"duration_s=1\", \"haptics.stiffness_n_per_m=400\", \"seed=1\"]\n"
          "  - id: \"0003\"\n"
          "    scenario: " +
          box +
          "\n"
          "    seed: 2\n"
          "    overrides: [\"duration_s=1\", \"haptics.stiffness_n_per_m=400\", \"seed=2\"]\n");
}

}  // namespace
}  // namespace teleop::app
