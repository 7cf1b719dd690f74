// Scenario files: defaults, every kind of bad input with its position, overrides, round trip.
#include "app/scenario/scenario_loader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/model/source_tree.h"
#include "app/run/scenario_inputs_check.h"
#include "app/run/scenario_runner.h"
#include "tests/support/run_cli.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    LoadScenario(testing::WriteTempFile("bad.yaml", text), overrides);
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    const std::size_t at = what.find("bad.yaml");
    return at == std::string::npos ? what : what.substr(at);
  }
  return "no error";
}

// The message of loading `text` and checking its files (CheckScenarioInputs), from "bad.yaml" on.
std::string DeepErrorOf(const std::string& text) {
  try {
    CheckScenarioInputs(LoadScenario(testing::WriteTempFile("bad.yaml", text)));
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    return what.substr(what.find("bad.yaml"));
  }
  return "no error";
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The directory of this test's own files.
std::string TestDir() {
  const std::filesystem::path marker = testing::WriteTempFile("dir.marker", "");
  return marker.parent_path().lexically_normal().string();
}

// Changes the working directory for one scope.
class WorkingDirectory {
 public:
  explicit WorkingDirectory(const std::string& dir) : previous_(std::filesystem::current_path()) {
    std::filesystem::current_path(dir);
  }
  ~WorkingDirectory() { std::filesystem::current_path(previous_); }

 private:
  std::filesystem::path previous_;
};

std::vector<std::string> ShippedScenarios() {
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(SourceTreeRoot() + "/scenarios")) {
    if (entry.path().extension() == ".yaml") paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

TEST(ScenarioLoaderTest, AnEmptyMapGivesTheDefaults) {
  const Scenario s = LoadScenario(testing::WriteTempFile("defaults.yaml", "{}\n"));
  EXPECT_EQ(s.name, "defaults");  // from the file name
  EXPECT_EQ(s.rates.haptic_hz, 1000.0);
  EXPECT_EQ(s.rates.command_hz, 40.0);
  EXPECT_EQ(s.command.profile.moving_time_s, 0.15);
  EXPECT_EQ(s.haptics.coupling.max_force_n, 3.3);
  EXPECT_TRUE(s.mapping.params.R_BD.isApprox(RotationPreset(RotationPresetKind::kTouchToRobot)));
  EXPECT_NE(s.robot.model.find("models/scene_box.xml"), std::string::npos);
}

TEST(ScenarioLoaderTest, ReadsNestedValues) {
  const Scenario s = LoadScenario(testing::WriteTempFile("press.yaml", R"(
name: box_press
duration_s: 6
master:
  source: synthetic
  synthetic: {kind: approach_and_press, start_m: [0, 0.03, 0], seed: 11, tremor: {amplitude_m: 0.0005}}
  operator: {enabled: true, stiffness_n_per_m: 250}
mapping: {scale: 1.5, offset_m: [0.3, 0, 0.2]}
haptics: {stiffness_n_per_m: 300, reference: raw, passivity: {enabled: true}}
expect:
  feedback.max_force_n: {min: 0.5, max: 3.3}
)"));
  EXPECT_EQ(s.name, "box_press");
  EXPECT_EQ(s.master.synthetic.kind, TraceKind::kApproachAndPress);
  EXPECT_EQ(s.master.synthetic.seed, 11u);
  EXPECT_EQ(s.master.synthetic.tremor.amplitude_m, 0.0005);
  EXPECT_TRUE(s.master.operator_enabled);
  EXPECT_EQ(s.master.operator_hand.stiffness_n_per_m, 250.0);
  EXPECT_EQ(s.mapping.params.scale, 1.5);
  EXPECT_EQ(s.haptics.reference, CouplingReference::kRaw);
  EXPECT_TRUE(s.haptics.passivity_enabled);
  ASSERT_EQ(s.expect.size(), 1u);
  EXPECT_EQ(s.expect[0].metric, "feedback.max_force_n");
  EXPECT_EQ(s.expect[0].min, 0.5);
  EXPECT_EQ(s.expect[0].max, 3.3);
}

// a file name too long for the file system is a bad path (std::filesystem threw out of the
// loader; found by tests/fuzz/study_loader_fuzz.cc, which shares the check)
TEST(ScenarioLoaderTest, AFileNameTooLongForTheFileSystemIsABadPath) {
  const std::string name(300, 'x');
  const std::string error = ErrorOf("robot: {model: " + name + ".xml}\n");
  EXPECT_EQ(error.rfind("bad.yaml:1:16: robot.model: expected an existing file, '", 0), 0u)
      << error;
  EXPECT_NE(error.find(name + ".xml' cannot be checked (File name too long)"), std::string::npos)
      << error;
  EXPECT_THROW(LoadScenario(testing::TestTempDir() + "/" + name + ".yaml"), ScenarioError);
}

// found by tests/fuzz/scenario_override_fuzz.cc: --set expect.feedback.max_force_n.max=1 on a file
// that names the figure dotted added a second expectation beside the file's (both judged), and
// the resolved scenario, listing the figure twice, did not load again
TEST(ScenarioLoaderTest, ASetOfAnExpectedBoundChangesTheFilesEntry) {
  const std::string path = testing::WriteTempFile(
      "bounds.yaml", "expect:\n  feedback.max_force_n: {min: 0.5, max: 3.3}\n");
  const Scenario s = LoadScenario(path, {"expect.feedback.max_force_n.max=1"});
  ASSERT_EQ(s.expect.size(), 1u);
  EXPECT_EQ(s.expect[0].metric, "feedback.max_force_n");
  EXPECT_EQ(s.expect[0].min, 0.5);
  EXPECT_EQ(s.expect[0].max, 1.0);
  const Scenario again = LoadScenarioText(path, ResolvedYaml(s), {});
  ASSERT_EQ(again.expect.size(), 1u);
  EXPECT_EQ(again.expect[0].max, 1.0);
  EXPECT_EQ(ErrorOf("expect:\n  feedback.max_force_n: {min: 0.5}\n",
                    {"expect.feedback.max_force_n.max=0.1"}),
            "--set expect.feedback.max_force_n: min is above max");
  // the file itself names each figure once
  EXPECT_EQ(
      ErrorOf("expect:\n  feedback.max_force_n: {max: 3}\n  feedback: {max_force_n: {max: 2}}\n"),
      "bad.yaml:3:27: expect.feedback.max_force_n: the figure feedback.max_force_n is given "
      "twice (once as a dotted name, once as groups); expected each figure once");
}

TEST(ScenarioLoaderTest, BadInputNamesFileLineColumnAndKey) {
  EXPECT_EQ(ErrorOf("duration_s: 5\nhaptics:\n  stifness_n_per_m: 3\n").substr(0, 47),
            "bad.yaml:3:3: haptics.stifness_n_per_m: unknown");
  EXPECT_EQ(ErrorOf("haptics: {max_force_n: lots}\n"),
            "bad.yaml:1:24: haptics.max_force_n: expected a number in (0, 100], got 'lots'");
  // above the device's peak force: the log would show forces the stylus never renders (found by
  // tests/integration/random_scenarios_test.cc)
  EXPECT_EQ(ErrorOf("haptics: {max_force_n: 5}\n"),
            "bad.yaml:1:24: haptics.max_force_n: expected at most the device's peak force, 3.3 N, "
            "got 5");
  EXPECT_EQ(ErrorOf("master: {source: keyboard}\n"),
            "bad.yaml:1:18: master.source: expected one of synthetic, recorded, touch, udp, mouse, "
            "got 'keyboard'");
  EXPECT_EQ(ErrorOf("mapping: {offset_m: [0, 0]}\n"),
            "bad.yaml:1:21: mapping.offset_m: expected a list of 3 numbers");
  EXPECT_EQ(ErrorOf("master: {source: recorded, recorded: {file: nowhere.csv}}\n").substr(0, 79),
            "bad.yaml:1:45: master.recorded.file: expected an existing file, no such file '/");
  EXPECT_EQ(ErrorOf("robot: {model: no/scene.xml}\n").substr(0, 67),
            "bad.yaml:1:16: robot.model: expected an existing file, no such file");
  EXPECT_EQ(ErrorOf("rates: {haptic_hz: 1000, physics_dt_s: 0.0015}\n"),
            "bad.yaml:1:40: rates.physics_dt_s: the haptic period 1/haptic_hz (0.001 s) must be a "
            "whole multiple of physics_dt_s (0.0015 s)");
  EXPECT_EQ(ErrorOf("rates: {physics_dt_s: 0.002}\n", {"rates.haptic_hz=300"}),
            "--set rates.haptic_hz: the haptic period 1/haptic_hz (0.00333333 s) must be a whole "
            "multiple of physics_dt_s (0.002 s)");
  EXPECT_EQ(ErrorOf("expect: {feedback.bogus: {max: 1}}\n").substr(0, 60),
            "bad.yaml:1:26: expect.feedback.bogus: unknown summary figure");
  EXPECT_EQ(ErrorOf("expect: {feedback: {max_force_n: {mix: 1}}}\n"),
            "bad.yaml:1:35: expect.feedback.max_force_n.mix: unknown key (expected one of: min, "
            "max)");
  EXPECT_EQ(ErrorOf("expect: {feedback.max_force_n: {min: 2, max: 1}}\n"),
            "bad.yaml:1:32: expect.feedback.max_force_n: min is above max");
  EXPECT_EQ(ErrorOf("duration_s: 5\nname: two words\n"),
            "bad.yaml:2:7: name: expected a plain name (no spaces or slashes), got 'two words'");
  EXPECT_EQ(ErrorOf("mapping: {rotation: matrix, matrix: [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}\n"),
            "bad.yaml:1:21: mapping: rotation must be orthonormal with determinant +1");
  EXPECT_EQ(ErrorOf("render: {width: 641}\n"),
            "bad.yaml:1:17: render.width: expected an even number (the video is yuv420p)");
  EXPECT_EQ(ErrorOf("master: {udp: {address: localhost}}\n"),
            "bad.yaml:1:25: master.udp.address: expected an IPv4 address literal such as "
            "127.0.0.1, got 'localhost'");
  EXPECT_NE(ErrorOf("duration_s: [1\n").find("not valid YAML"), std::string::npos);
}

TEST(ScenarioLoaderTest, SeikoIsASolverWithItsOwnSection) {
  const Scenario s = LoadScenario(testing::WriteTempFile(
      "seiko.yaml",
      "rates: {haptic_hz: 500}\n"
      "ik: {solver: seiko, seiko: {push_stiffness_n_per_m: 250, max_target_force_n: 4,\n"
      "     posture_rad: [0, 0.1, -0.1, 0, 1.5, 0], force_rate_n_per_s: 15}}\n"));
  EXPECT_EQ(s.ik.solver, IkSolverKind::kSeiko);
  EXPECT_EQ(s.ik.seiko_contact.push_stiffness_n_per_m, 250.0);
  EXPECT_EQ(s.ik.seiko_contact.max_target_force_n, 4.0);
  EXPECT_EQ(s.ik.seiko.force_rate_n_per_s, 15.0);
  EXPECT_EQ(s.ik.seiko.posture_rad[4], 1.5);
  // SEIKO steps at the haptic period
  EXPECT_EQ(MakePipelineConfig(s, JointVector::Constant(50), JointVector::Zero()).seiko.dt_s,
            1.0 / 500.0);
  EXPECT_EQ(ErrorOf("ik: {solver: seiko, seiko: {push_deadband_m: -1}}\n"),
            "bad.yaml:1:46: ik.seiko.push_deadband_m: expected a number in [0, 0.1], got -1");
  EXPECT_EQ(ErrorOf("ik: {solver: qp}\n"),
            "bad.yaml:1:14: ik.solver: expected one of rrmc, seiko, got 'qp'");
}

TEST(ScenarioLoaderTest, OverridesWinAndAreNamedInErrors) {
  const Scenario s =
      LoadScenario(testing::WriteTempFile("o.yaml", "haptics: {stiffness_n_per_m: 100}\n"),
                   {"haptics.stiffness_n_per_m=400", "mapping.offset_m=[0.3,0,0.25]"});
  EXPECT_EQ(s.haptics.coupling.stiffness_n_per_m, 400.0);
  EXPECT_EQ(s.mapping.params.p_BD_m.z(), 0.25);
  try {
    LoadScenario(testing::WriteTempFile("o.yaml", "{}\n"), {"haptics.deadband_m=-1"});
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--set haptics.deadband_m: expected a number in [0, 0.1], got -1");
  }
}

TEST(ScenarioLoaderTest, ResolvedYamlLoadsBackToTheSameScenario) {
  const Scenario s = LoadScenario(testing::WriteTempFile("r.yaml", R"(
master: {synthetic: {kind: circle, radius_m: 0.02}}
mapping: {rotation: matrix, matrix: [[0, 0, -1], [-1, 0, 0], [0, 1, 0]]}
expect: {real_time_factor: {min: 20}}
)"));
  const std::string resolved = ResolvedYaml(s);
  const Scenario back = LoadScenario(testing::WriteTempFile("r2.yaml", resolved));
  EXPECT_EQ(ResolvedYaml(back).substr(resolved.find("rates")),
            resolved.substr(resolved.find("rates")));
  EXPECT_EQ(back.master.synthetic.kind, TraceKind::kCircle);
  EXPECT_EQ(back.expect.size(), 1u);
}

TEST(ScenarioLoaderTest, MissingScenarioFile) {
  EXPECT_THROW(LoadScenario("/nonexistent/scenario.yaml"), ScenarioError);
}

TEST(ScenarioLoaderTest, AnEmptyFileIsAnError) {
  const std::string expected =
      "bad.yaml: the file is empty; expected a map of scenario keys ({} for all defaults)";
  EXPECT_EQ(ErrorOf(""), expected);
  EXPECT_EQ(ErrorOf("# nothing but a comment\n\n"), expected);
  EXPECT_EQ(ErrorOf("", {"duration_s=1"}), expected);
  const testing::CliResult r =
      testing::RunTeleop({"validate", testing::WriteTempFile("e.yaml", "")});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("e.yaml: the file is empty"), std::string::npos) << r.err;
}

TEST(ScenarioLoaderTest, AKeyTwiceIsAnErrorNamingBothLines) {
  EXPECT_EQ(
      ErrorOf("haptics:\n  deadband_m: 0.003\n  stiffness_n_per_m: 300\n  deadband_m: 0.004\n"),
      "bad.yaml:4:3: haptics.deadband_m: set twice (lines 2 and 4); expected each key once");
  EXPECT_EQ(ErrorOf("duration_s: 2\nhaptics: {}\nduration_s: 3\n"),
            "bad.yaml:3:1: duration_s: set twice (lines 1 and 3); expected each key once");
  EXPECT_EQ(
      ErrorOf("expect:\n  feedback.max_force_n: {max: 3}\n  feedback.max_force_n: {max: 2}\n"),
      "bad.yaml:3:3: expect.feedback.max_force_n: set twice (lines 2 and 3); expected each "
      "key once");
  EXPECT_EQ(ErrorOf("variants:\n  - name: a\n    set: []\n    name: b\n"),
            "bad.yaml:4:5: variants[0].name: set twice (lines 2 and 4); expected each key once");
  const testing::CliResult r =
      testing::RunTeleop({"validate", testing::WriteTempFile("twice.yaml", "seed: 1\nseed: 2\n")});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("twice.yaml:2:1: seed: set twice (lines 1 and 2)"), std::string::npos)
      << r.err;
}

TEST(ScenarioLoaderTest, EachVariantGetsTheFullCheckAndNamesItsLine) {
  const std::string head = "duration_s: 1\nvariants:\n";
  EXPECT_EQ(ErrorOf(head + "  - {name: coarse, set: [\"rates.physics_dt_s=0.003\"]}\n"),
            "bad.yaml:3:26: variant 'coarse': rates.physics_dt_s: the haptic period 1/haptic_hz "
            "(0.001 s) must be a whole multiple of physics_dt_s (0.003 s)");
  EXPECT_EQ(ErrorOf(head + "  - name: stiff\n    set:\n      - haptics.stiffness_n_per_m=500\n"
                           "      - haptics.stifness=1\n"),
            "bad.yaml:6:9: variant 'stiff': haptics.stifness: unknown key (expected one of: "
            "stiffness_n_per_m, deadband_m, damping_ns_per_m, max_force_n, ramp_time_s, "
            "reference, passivity)");
  EXPECT_EQ(ErrorOf(head + "  - {name: v, set: [novalue]}\n"),
            "bad.yaml:3:21: variant 'v': novalue: expected key=value (e.g. "
            "haptics.deadband_m=0.003)");
  EXPECT_EQ(
      ErrorOf(head + "  - {name: v, set: [haptics.max_force_n=0]}\n"),
      "bad.yaml:3:21: variant 'v': haptics.max_force_n: expected a number in (0, 100], got 0");
  // found by tests/fuzz: a section the entry makes on its way (rates.bogus) named no line
  EXPECT_EQ(ErrorOf(head + "  - {name: v, set: [rates.bogus.deep=1]}\n"),
            "bad.yaml:3:21: variant 'v': rates.bogus: unknown key (expected one of: haptic_hz, "
            "command_hz, physics_dt_s, log_every)");
  EXPECT_EQ(ErrorOf(head + "  - {name: v, set: [\"rates.command_hz=40\", \"rates.a\\0b=1\"]}\n"),
            "bad.yaml:3:44: variant 'v': rates.a\\x00b=1: the key 'rates.a\\x00b' holds the "
            "control character 0x00; expected a plain key");
  // a problem of a key the variant did not set still names the variant
  EXPECT_EQ(ErrorOf(head + "  - {name: huge, set: [mapping.force_scale=1e7]}\n"),
            "bad.yaml: haptics: force_scale must be in [1e-6, 1e6] (in variant 'huge')");
  EXPECT_EQ(ErrorOf(head + "  - {name: a, set: []}\n  - {name: a, set: []}\n"),
            "bad.yaml:4:12: variants[1].name: expected a name of its own, variants[0] is already "
            "called 'a'");
  EXPECT_EQ(ErrorOf(head + "  - {name: v, set: [expect.contact.ticks.min=1]}\n"),
            "bad.yaml:3:21: variant 'v': expect.contact.ticks.min: a variant may not set this (it "
            "belongs to the whole file)");
  // the issue's case: validate must fail where run would, before anything runs
  const testing::CliResult r = testing::RunTeleop(
      {"validate", testing::WriteTempFile(
                       "v.yaml", head + "  - {name: coarse, set: [rates.physics_dt_s=0.003]}\n")});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("v.yaml:3:26: variant 'coarse': rates.physics_dt_s:"), std::string::npos)
      << r.err;
}

TEST(ScenarioLoaderTest, AVariantCannotSwitchToTheRealArmOrAnotherStylus) {
  EXPECT_EQ(ErrorOf("variants:\n  - {name: real, set: [robot.backend=hardware]}\n"),
            "bad.yaml:2:24: variant 'real': robot.backend: a variant may not change the backend "
            "(the main run's is sim)");
  EXPECT_EQ(ErrorOf("variants:\n  - {name: live, set: [\"robot={backend: hardware}\"]}\n"),
            "bad.yaml:2:24: variant 'live': robot.backend: a variant may not change the backend "
            "(the main run's is sim)");
  EXPECT_EQ(ErrorOf("variants:\n  - {name: net, set: [master.source=udp]}\n"),
            "bad.yaml:2:23: variant 'net': master.source: a variant may not change the stylus "
            "source (the main run's is synthetic)");
  // the command line's backend applies to the main run and its variants alike
  const Scenario s = LoadScenario(
      testing::WriteTempFile("ok.yaml",
                             "variants:\n  - {name: soft, set: [haptics.stiffness_n_per_m=100]}\n"),
      {"robot.backend=hardware"});
  ASSERT_EQ(s.variants.size(), 1u);
  ASSERT_NE(s.variants[0].scenario, nullptr);
  EXPECT_EQ(s.variants[0].scenario->robot.backend, RobotBackendKind::kHardware);
  EXPECT_EQ(s.variants[0].scenario->haptics.coupling.stiffness_n_per_m, 100.0);
  EXPECT_EQ(s.haptics.coupling.stiffness_n_per_m, 200.0);
}

TEST(ScenarioLoaderTest, PathsAreAbsoluteWhateverTheWorkingDirectory) {
  const std::string dir = TestDir();
  std::filesystem::create_directories(dir + "/sub");
  std::ofstream(dir + "/sub/t.csv") << "t,x,y,z\n0,0,0,0\n";
  std::ofstream(dir + "/sub/t2.csv") << "t,x,y,z\n0,0,0,0.01\n";
  std::ofstream(dir + "/sub/s.yaml")
      << "master: {source: recorded, recorded: {file: t.csv}}\n"
         "variants: [{name: other, set: [master.recorded.file=t2.csv]}]\n";
  WorkingDirectory cd(dir);
  const Scenario s = LoadScenario("sub/s.yaml");
  EXPECT_EQ(s.master.recorded_file, dir + "/sub/t.csv");
  EXPECT_TRUE(std::filesystem::path(s.robot.model).is_absolute());
  EXPECT_TRUE(std::filesystem::path(s.robot.urdf).is_absolute());
  ASSERT_EQ(s.variants.size(), 1u);
  EXPECT_EQ(s.variants[0].scenario->master.recorded_file, dir + "/sub/t2.csv");
  // the resolved file names the variant's trace absolutely too, so it loads from elsewhere
  std::filesystem::create_directories(dir + "/away");
  std::ofstream(dir + "/away/resolved.yaml") << ResolvedYaml(s);
  const Scenario back = LoadScenario(dir + "/away/resolved.yaml");
  EXPECT_EQ(back.master.recorded_file, dir + "/sub/t.csv");
  ASSERT_EQ(back.variants.size(), 1u);
  EXPECT_EQ(back.variants[0].scenario->master.recorded_file, dir + "/sub/t2.csv");
}

TEST(ScenarioLoaderTest, EveryShippedScenarioRoundTripsAndValidates) {
  const std::vector<std::string> shipped = ShippedScenarios();
  ASSERT_GE(shipped.size(), 6u);
  for (const std::string& path : shipped) {
    const Scenario s = LoadScenario(path);
    EXPECT_NO_THROW(CheckScenarioInputs(s)) << path;
    const std::string resolved = ResolvedYaml(s);
    const Scenario back = LoadScenario(testing::WriteTempFile("resolved.yaml", resolved));
    EXPECT_EQ(ResolvedYaml(back), resolved) << path;
    EXPECT_EQ(back.name, s.name) << path;
    EXPECT_EQ(back.variants.size(), s.variants.size()) << path;
    const testing::CliResult r = testing::RunTeleop({"validate", path});
    EXPECT_EQ(r.code, kExitOk) << path << ": " << r.err;
  }
}

TEST(ScenarioLoaderTest, TheResolvedFileReRunsToTheSameLogFromAnyFolder) {
  const std::string dir = TestDir();
  for (const char* sub : {"first", "second", "elsewhere", "cwd"}) {
    std::filesystem::remove_all(dir + "/" + sub);
  }
  for (const char* sub : {"elsewhere", "cwd"}) std::filesystem::create_directories(dir + "/" + sub);
  {
    // as a user types it in the source tree: a relative scenario path with a recorded trace
    WorkingDirectory cd(SourceTreeRoot());
    const testing::CliResult first = testing::RunTeleop(
        {"run", "scenarios/recorded_replay.yaml", "--out", dir + "/first", "--quiet", "--no-plots",
         "--set", "duration_s=0.3", "--set", "expect={}"});
    ASSERT_EQ(first.code, kExitOk) << first.err;
  }
  std::filesystem::copy_file(dir + "/first/scenario.resolved.yaml", dir + "/elsewhere/copy.yaml",
                             std::filesystem::copy_options::overwrite_existing);
  {
    WorkingDirectory cd(dir + "/cwd");
    const testing::CliResult second = testing::RunTeleop(
        {"run", "../elsewhere/copy.yaml", "--out", "../second", "--quiet", "--no-plots"});
    ASSERT_EQ(second.code, kExitOk) << second.err;
  }
  const std::string log = Slurp(dir + "/first/log.csv");
  EXPECT_GT(log.size(), 1000u);
  EXPECT_EQ(Slurp(dir + "/second/log.csv"), log);  // byte for byte
  EXPECT_EQ(Slurp(dir + "/second/scenario.resolved.yaml"),
            Slurp(dir + "/first/scenario.resolved.yaml"));
}

TEST(ScenarioLoaderTest, TheModelIsCompiledAndMustHaveWhatTheRunLooksUp) {
  const std::string dir = TestDir();
  std::ofstream(dir + "/broken.xml") << "<mujoco><worldbody><body>\n";
  std::ofstream(dir + "/empty.xml") << "<mujoco><worldbody/></mujoco>\n";
  const std::string broken =
      "bad.yaml:1:16: robot.model: expected an MJCF MuJoCo compiles: " + dir +
      "/broken.xml: XML parse error";  // then MuJoCo's own text
  EXPECT_EQ(DeepErrorOf("robot: {model: broken.xml}\n").substr(0, broken.size()), broken);
  EXPECT_EQ(DeepErrorOf("robot: {model: empty.xml}\n"),
            "bad.yaml:1:16: robot.model: expected a joint named 'waist' (as in robot.urdf), found "
            "none");
  EXPECT_EQ(DeepErrorOf("render: {enabled: true, camera: top}\n"),
            "bad.yaml:1:33: render.camera: expected a camera of robot.model (" +
                DefaultSceneModelPath() + ") or free, got 'top' (cameras: front, side, facing)");
  EXPECT_EQ(DeepErrorOf("render: {enabled: true}\n"), "no error");
  EXPECT_EQ(DeepErrorOf("render: {camera: top}\n"), "no error");  // not rendering
  const testing::CliResult r = testing::RunTeleop(
      {"validate", testing::WriteTempFile("m.yaml", "robot: {model: broken.xml}\n")});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("m.yaml:1:16: robot.model: expected an MJCF"), std::string::npos) << r.err;
}

TEST(ScenarioLoaderTest, TheUrdfIsLoadedAndTheInitialPoseIsWithinItsLimits) {
  const std::string dir = TestDir();
  std::ofstream(dir + "/arm.urdf") << "<robot name='x'><link name='base_link'/></robot>\n";
  EXPECT_EQ(DeepErrorOf("robot: {urdf: arm.urdf}\n"),
            "bad.yaml:1:15: robot.urdf: expected the URDF of the arm: " + dir +
                "/arm.urdf: no link named 'ee_gripper_link'");
  EXPECT_EQ(DeepErrorOf("robot: {q_initial: [0, -2, 0, 0, 0, 0]}\n"),
            "bad.yaml:1:20: robot.q_initial: Q2 (shoulder) = -2 is outside the joint range "
            "[-1.850049, 1.256637] rad of " +
                DefaultUrdfPath());
  // the real arm starts where it is: q_initial is not used, so not checked
  EXPECT_EQ(DeepErrorOf("robot: {backend: hardware, q_initial: [0, -2, 0, 0, 0, 0]}\n"),
            "no error");
  // a variant's own pose names the variant
  EXPECT_EQ(DeepErrorOf("variants:\n  - {name: low, set: [\"robot.q_initial=[0, 0, -1.8, 0, "
                        "0, 0]\"]}\n"),
            "bad.yaml:2:23: variant 'low': robot.q_initial: Q3 (elbow) = -1.8 is outside the "
            "joint range [-1.762783, 1.605703] rad of " +
                DefaultUrdfPath());
  const testing::CliResult r = testing::RunTeleop(
      {"validate", testing::WriteTempFile("q.yaml", "robot: {q_initial: [0, -2, 0, 0, 0, 0]}\n")});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("q.yaml:1:20: robot.q_initial: Q2 (shoulder)"), std::string::npos) << r.err;
}

TEST(ScenarioLoaderTest, TheRecordedTraceIsReadAndEveryBadRowNamed) {
  const std::string dir = TestDir();
  std::ofstream(dir + "/t.csv") << "t,x,y,z,clutch\n0,0,0,0,0\n0.001,a,0,0,0\n0.002,0,0,0,0\n"
                                   "0.002,0,0,0,0\n0.003,0,0\n0.004,0,0,0,2\n";
  EXPECT_EQ(DeepErrorOf("master: {source: recorded, recorded: {file: t.csv}}\n"),
            "bad.yaml:1:45: master.recorded.file: expected a stylus trace "
            "(app/sources/recorded_trace.h):\n  " +
                dir + "/t.csv:3: column 'x': expected a finite number, found 'a'\n  " + dir +
                "/t.csv:5: column 't': expected a time after the previous row's 0.002 s (strictly "
                "increasing), found '0.002'\n  " +
                dir + "/t.csv:6: expected 5 fields (t, x, y, z, clutch), found 3");
  std::ofstream(dir + "/flags.csv") << "t,x,y,z,clutch\n0,0,0,0,3\n0.001,0,0,0,0\n0.002,0,0,0,2\n";
  EXPECT_EQ(DeepErrorOf("master: {source: recorded, recorded: {file: flags.csv}}\n"),
            "bad.yaml:1:45: master.recorded.file: expected a stylus trace "
            "(app/sources/recorded_trace.h):\n  " +
                dir + "/flags.csv:2: column 'clutch': expected 0 or 1, found 3.000000\n  " + dir +
                "/flags.csv:4: column 'clutch': expected 0 or 1, found 2.000000");
  // a long list ends after 50 rows with how many more there are
  std::ofstream many(dir + "/many.csv");
  many << "t,x,y,z\n";
  for (int i = 0; i < 60; ++i) many << i << ",0,0\n";
  many.close();
  const std::string listed =
      DeepErrorOf("master: {source: recorded, recorded: {file: many.csv}}\n");
  EXPECT_NE(listed.find("/many.csv:51: expected 4 fields"), std::string::npos) << listed;
  EXPECT_EQ(listed.find("/many.csv:52: expected"), std::string::npos) << listed;
  EXPECT_NE(listed.find("/many.csv: and 10 more bad rows"), std::string::npos) << listed;
  const testing::CliResult r = testing::RunTeleop(
      {"validate",
       testing::WriteTempFile("tr.yaml", "master: {source: recorded, recorded: {file: t.csv}}\n")});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("/t.csv:6: expected 5 fields"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace teleop::app
