// The shipped scenarios against their committed baselines (scenarios/baselines/<name>.yaml): every
// figure of each run, not only the min/max bounds of its expectations, so a change of the force
// fed back on contact shows here. Each scenario runs headless in process (the code path of
// `teleop run`) and its summary.json goes through `teleop check` with the committed tolerances.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/model/source_tree.h"
#include "app/run/scenario_runner.h"
#include "app/scenario/scenario_loader.h"
#include "tests/support/mujoco_warning_guard.h"
#include "tests/support/run_cli.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> ShippedScenarios() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(SourceTreeRoot() + "/scenarios")) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string BaselinePath(const std::string& name) {
  return SourceTreeRoot() + "/scenarios/baselines/" + name + ".yaml";
}

// runs the shipped scenario `name`; returns the path of its summary.json
std::string RunShipped(const std::string& name) {
  testing::MujocoWarningGuard guard;
  RunOptions options;
  options.out_dir = testing::TestTempDir() + "/" + name;
  options.plots = false;
  RunScenario(LoadScenario(SourceTreeRoot() + "/scenarios/" + name + ".yaml"), options);
  EXPECT_TRUE(guard.Warnings().empty()) << guard.Warnings().front();
  return options.out_dir + "/summary.json";
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class ShippedBaselineTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ShippedBaselineTest, EveryFigureMatchesTheCommittedBaseline) {
  const std::string name = GetParam();
  ASSERT_TRUE(fs::exists(BaselinePath(name)))
      << "no baseline for scenarios/" << name << ".yaml; README.md, \"Baselines\", says how";
  const std::string summary = RunShipped(name);
  const std::string junit = testing::TestTempDir() + "/junit.xml";
  const testing::CliResult r =
      testing::RunTeleop({"check", summary, "--baseline", BaselinePath(name), "--junit", junit});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(": no changes"), std::string::npos) << r.out;
  EXPECT_NE(Slurp(junit).find("<testsuite name=\"" + name + "\" tests=\"1\" failures=\"0\" "
                              "errors=\"0\""),
            std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShippedBaselineTest, ::testing::ValuesIn(ShippedScenarios()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

// the check can fail: one figure of box_press moved by a part in a million in a copy of its
// summary is reported as the change it is
TEST(BaselineTest, AFigureMovedBeyondItsToleranceFailsTheCheck) {
  const std::string summary = RunShipped("box_press");
  std::string text = Slurp(summary);
  const std::string figure = "\"contact_mean_n\": ";
  const std::size_t at = text.find(figure);
  ASSERT_NE(at, std::string::npos);
  const std::size_t begin = at + figure.size();
  const std::size_t end = text.find_first_of(",\n", begin);
  const double was = std::stod(text.substr(begin, end - begin));
  char moved[32];
  std::snprintf(moved, sizeof(moved), "%.17g", was * (1 + 1e-6));
  text.replace(begin, end - begin, moved);
  const std::string copy = testing::WriteTempFile("summary.json", text);

  const testing::CliResult r =
      testing::RunTeleop({"check", copy, "--baseline", BaselinePath("box_press")});
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  std::istringstream lines(r.out);
  std::string line;
  std::vector<std::string> rows;
  while (std::getline(lines, line)) rows.push_back(line);
  ASSERT_EQ(rows.size(), 3u) << r.out;  // header, the one change, the count
  EXPECT_EQ(rows[1].rfind("box_press  feedback.contact_mean_n  ", 0), 0u) << r.out;
  EXPECT_NE(rows[1].find(moved), std::string::npos) << r.out;
  EXPECT_NE(rows[2].find("1 change, 0 failed, 0 in error"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace teleop::app
