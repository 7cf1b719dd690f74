// Scenario files: defaults, every kind of bad input with its position, overrides, round trip.
#include "app/scenario/scenario_loader.h"

#include <gtest/gtest.h>

#include <fstream>

#include "app/run/scenario_runner.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    LoadScenario(testing::WriteTempFile("bad.yaml", text), overrides);
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    return what.substr(what.find("bad.yaml"));
  }
  return "no error";
}

TEST(ScenarioLoaderTest, EmptyFileGivesTheDefaults) {
  const Scenario s = LoadScenario(testing::WriteTempFile("defaults.yaml", "{}\n"));
  EXPECT_EQ(s.name, "defaults");  // from the file name
  EXPECT_EQ(s.rates.haptic_hz, 1000.0);
  EXPECT_EQ(s.rates.command_hz, 40.0);
  EXPECT_EQ(s.command.profile.moving_time_s, 0.15);
  EXPECT_EQ(s.haptics.coupling.max_force_n, 3.3);
  EXPECT_TRUE(s.mapping.params.R_BD.isApprox(*RotationPreset("touch_to_robot")));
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

TEST(ScenarioLoaderTest, BadInputNamesFileLineColumnAndKey) {
  EXPECT_EQ(ErrorOf("duration_s: 5\nhaptics:\n  stifness_n_per_m: 3\n").substr(0, 47),
            "bad.yaml:3:3: haptics.stifness_n_per_m: unknown");
  EXPECT_EQ(ErrorOf("haptics: {max_force_n: lots}\n"),
            "bad.yaml:1:24: haptics.max_force_n: expected a number in (0, 100], got 'lots'");
  EXPECT_EQ(ErrorOf("master: {source: keyboard}\n"),
            "bad.yaml:1:18: master.source: expected one of synthetic, recorded, touch, udp, got "
            "'keyboard'");
  EXPECT_EQ(ErrorOf("mapping: {offset_m: [0, 0]}\n"),
            "bad.yaml:1:21: mapping.offset_m: expected a list of 3 numbers");
  EXPECT_EQ(ErrorOf("master: {source: recorded, recorded: {file: nowhere.csv}}\n").substr(0, 79),
            "bad.yaml:1:45: master.recorded.file: expected an existing file, no such file '/");
  EXPECT_EQ(ErrorOf("robot: {model: no/scene.xml}\n").substr(0, 67),
            "bad.yaml:1:16: robot.model: expected an existing file, no such file");
  EXPECT_EQ(ErrorOf("rates: {haptic_hz: 1000, physics_dt_s: 0.0015}\n").substr(0, 60),
            "bad.yaml: rates: the haptic period 1/haptic_hz must be a who");
  EXPECT_EQ(ErrorOf("expect: {feedback.bogus: {max: 1}}\n").substr(0, 60),
            "bad.yaml:1:26: expect.feedback.bogus: unknown summary figure");
  EXPECT_EQ(ErrorOf("expect: {feedback.max_force_n: {min: 2, max: 1}}\n"),
            "bad.yaml:1:32: expect.feedback.max_force_n: min is above max");
  EXPECT_EQ(ErrorOf("name: two words\n").substr(0, 30), "bad.yaml: name: expected a pla");
  EXPECT_EQ(ErrorOf("mapping: {rotation: matrix, matrix: [[1, 0, 0], [0, 1, 0], [0, 0, -1]]}\n")
                .substr(0, 40),
            "bad.yaml: mapping: rotation must be orth");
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
    EXPECT_EQ(
        std::string(e.what()),
        "--set haptics.deadband_m: haptics.deadband_m: expected a number in [0, 0.1], got -1");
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

}  // namespace
}  // namespace teleop::app
