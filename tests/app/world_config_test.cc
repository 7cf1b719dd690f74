// world: in a scenario file: defaults, the spring asked for by a stiffness, --set, the resolved
// YAML, every bad value with its key, and `teleop run` finding the box where the scenario puts it.
#include "app/sim/world_config.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "app/model/source_tree.h"
#include "app/scenario/scenario_loader.h"
#include "tests/support/run_cli.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    LoadScenario(testing::WriteTempFile("bad.yaml", text), overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "no error";
}

TEST(WorldConfigTest, DefaultsAreTheShippedBoxWithTheMjcfContact) {
  const Scenario s = LoadScenario(testing::WriteTempFile("defaults.yaml", "name: d\n"));
  EXPECT_EQ(s.world.box.center_m, Eigen::Vector3d(0.40, 0.0, 0.05));
  EXPECT_EQ(s.world.box.size_m, Eigen::Vector3d(0.10, 0.10, 0.10));
  EXPECT_EQ(s.world.box.contact, BoxContact::kMjcf);
  EXPECT_EQ(s.world.box.friction, 1.0);
  // the resolved file says which contact, and has no stiffness that is not used
  const std::string yaml = ResolvedYaml(s);
  EXPECT_NE(yaml.find("contact: mjcf"), std::string::npos) << yaml;
  EXPECT_EQ(yaml.find("stiffness_n_per_m: 5000"), std::string::npos) << yaml;
}

TEST(WorldConfigTest, AStiffnessAsksForTheSpringAndRoundTrips) {
  const Scenario s = LoadScenario(testing::WriteTempFile("spring.yaml", R"(
world:
  box: {center_m: [0.45, 0.02, 0.04], size_m: [0.12, 0.2, 0.08], stiffness_n_per_m: 8000,
        friction: 0.4}
)"));
  EXPECT_EQ(s.world.box.contact, BoxContact::kSpring);
  EXPECT_EQ(s.world.box.stiffness_n_per_m, 8000.0);
  EXPECT_EQ(s.world.box.damping_ns_per_m, 200.0);  // the default
  EXPECT_EQ(s.world.box.center_m, Eigen::Vector3d(0.45, 0.02, 0.04));
  EXPECT_EQ(s.world.box.size_m, Eigen::Vector3d(0.12, 0.2, 0.08));
  EXPECT_EQ(s.world.box.friction, 0.4);
  const std::string yaml = ResolvedYaml(s);
  EXPECT_NE(yaml.find("contact: spring"), std::string::npos) << yaml;
  const Scenario back = LoadScenario(testing::WriteTempFile("back.yaml", yaml));
  EXPECT_EQ(back.world.box.contact, BoxContact::kSpring);
  EXPECT_EQ(back.world.box.stiffness_n_per_m, 8000.0);
  EXPECT_EQ(back.world.box.damping_ns_per_m, 200.0);
  EXPECT_EQ(back.world.box.center_m, s.world.box.center_m);
  EXPECT_EQ(back.world.box.size_m, s.world.box.size_m);
  EXPECT_EQ(back.world.box.friction, 0.4);
}

TEST(WorldConfigTest, EveryKeyCanBeSetFromTheCommandLine) {
  const Scenario s =
      LoadScenario(testing::WriteTempFile("set.yaml", "name: s\n"),
                   {"world.box.stiffness_n_per_m=20000", "world.box.damping_ns_per_m=30",
                    "world.box.friction=0.7", "world.box.center_m=[0.5, 0, 0.05]",
                    "world.box.size_m=[0.1, 0.1, 0.1]"});
  EXPECT_EQ(s.world.box.contact, BoxContact::kSpring);
  EXPECT_EQ(s.world.box.stiffness_n_per_m, 20000.0);
  EXPECT_EQ(s.world.box.damping_ns_per_m, 30.0);
  EXPECT_EQ(s.world.box.friction, 0.7);
  EXPECT_EQ(s.world.box.center_m.x(), 0.5);
  // a choice key too
  const Scenario m =
      LoadScenario(testing::WriteTempFile("mjcf.yaml", "name: m\n"), {"world.box.contact=spring"});
  EXPECT_EQ(m.world.box.contact, BoxContact::kSpring);
  EXPECT_EQ(m.world.box.stiffness_n_per_m, 5000.0);
}

TEST(WorldConfigTest, BadValuesNameTheirKey) {
  const std::pair<const char*, const char*> cases[] = {
      {"world: {box: {size_m: [0.1, 0, 0.1]}}", "world.box.size_m"},
      {"world: {box: {size_m: [0.1, 0.1]}}", "world.box.size_m"},
      {"world: {box: {center_m: [0.4, 0, .nan]}}", "world.box.center_m"},
      {"world: {box: {stiffness_n_per_m: 0}}", "world.box.stiffness_n_per_m"},
      {"world: {box: {damping_ns_per_m: -1}}", "world.box.damping_ns_per_m"},
      {"world: {box: {friction: -0.1}}", "world.box.friction"},
      {"world: {box: {contact: rubber}}", "world.box.contact"},
      {"world: {box: {contact: mjcf, stiffness_n_per_m: 100}}", "contact: spring"},
      {"world: {box: {colour: red}}", "world.box.colour"},
      {"world: {ball: {}}", "world.ball"},
      {"world: {box: {center_m: [0.4, 0, 0.04]}}", "below the floor"},
      {"world: {box: {center_m: [0.05, 0.05, 0.05]}}", "overlaps the robot's base"},
      {"world: {box: {center_m: [0.1, 0, 0.05], size_m: [0.2, 0.1, 0.1]}}", "robot's base"},
  };
  for (const auto& [yaml, expected] : cases) {
    const std::string error = ErrorOf(yaml);
    EXPECT_NE(error.find(expected), std::string::npos) << yaml << "\n" << error;
    EXPECT_NE(error.find("bad.yaml"), std::string::npos) << error;
  }
  // a box beside the base, clear of it, and one resting on the floor are fine
  EXPECT_EQ(ErrorOf("world: {box: {center_m: [0.0, 0.2, 0.05]}}"), "no error");
  EXPECT_EQ(ErrorOf("world: {box: {center_m: [0.4, 0, 0.3], size_m: [0.1, 0.1, 0.6]}}"),
            "no error");
  EXPECT_NE(ErrorOf("name: b\n", {"world.box.size_m=[0.1, 0.1, -0.1]"}).find("world.box.size_m"),
            std::string::npos);
}

// `teleop run` of box_press with the box somewhere else: the summary's contact follows it
struct RunOutcome {
  int code;
  std::string summary, resolved, err;
};

RunOutcome RunBoxPress(const std::string& out_name, const std::vector<std::string>& sets) {
  const std::string out = ::testing::TempDir() + "/world_config_test/" + out_name;
  std::vector<std::string> args = {"run", SourceTreeRoot() + "/scenarios/box_press.yaml", "--out",
                                   out, "--quiet"};
  for (const std::string& s : sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  const testing::CliResult r = testing::RunTeleop(args);
  auto slurp = [](const std::string& path) {
    std::ifstream in(path);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  return {r.code, slurp(out + "/summary.json"), slurp(out + "/scenario.resolved.yaml"), r.err};
}

double SummaryNumber(const std::string& summary, const std::string& group, const std::string& key) {
  const std::size_t g = summary.find("\"" + group + "\"");
  if (g == std::string::npos) return NAN;
  const std::size_t k = summary.find("\"" + key + "\"", g);
  if (k == std::string::npos) return NAN;
  const std::size_t colon = summary.find(':', k);
  const std::string value = summary.substr(colon + 1, 30);
  if (value.find("null") < value.find_first_of(",}")) return NAN;
  return std::stod(value);
}

TEST(WorldConfigTest, RunFindsTheBoxWhereTheScenarioPutsIt) {
  // the shipped press: the gripper meets the top at z = 0.10
  const RunOutcome here = RunBoxPress("here", {});
  ASSERT_NE(here.summary, "") << here.err;
  const double first_here = SummaryNumber(here.summary, "contact", "first_contact_s");
  ASSERT_TRUE(std::isfinite(first_here)) << here.summary;
  // the box moved 30 cm to the side: the same press meets nothing
  const RunOutcome aside = RunBoxPress("aside", {"world.box.center_m=[0.40, 0.30, 0.05]"});
  ASSERT_NE(aside.summary, "") << aside.err;
  EXPECT_EQ(SummaryNumber(aside.summary, "contact", "ticks"), 0.0) << aside.summary;
  EXPECT_NE(aside.resolved.find("0.3"), std::string::npos);
  // a box 2 cm taller: met earlier on the way down; a stiff spring box: met, and in the YAML
  const RunOutcome taller = RunBoxPress(
      "taller", {"world.box.center_m=[0.40, 0, 0.06]", "world.box.size_m=[0.1, 0.1, 0.12]"});
  const double first_taller = SummaryNumber(taller.summary, "contact", "first_contact_s");
  ASSERT_TRUE(std::isfinite(first_taller)) << taller.summary << taller.err;
  EXPECT_LT(first_taller, first_here - 0.02);
  const RunOutcome spring = RunBoxPress("spring", {"world.box.stiffness_n_per_m=20000"});
  EXPECT_TRUE(std::isfinite(SummaryNumber(spring.summary, "contact", "first_contact_s")))
      << spring.summary << spring.err;
  EXPECT_NE(spring.resolved.find("stiffness_n_per_m: 20000"), std::string::npos) << spring.resolved;
}

}  // namespace
}  // namespace teleop::app
