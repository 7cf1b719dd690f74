// `teleop` run in-process: output format, usage errors and exit codes.
#include "app/cli/cli.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "core/dynamics/gravity.h"
#include "core/dynamics/static_derivatives.h"
#include "tests/support/run_cli.h"

namespace teleop::app {
namespace {

using testing::CliResult;
using testing::RunTeleop;

TEST(CliTest, FkPrintsHomePose) {
  const CliResult r = RunTeleop({"fk", "0", "0", "0", "0", "0", "0"});
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(
      r.out,
      "0.536494000 0.000000000 0.427050000 1.000000000 0.000000000 0.000000000 0.000000000\n");
}

TEST(CliTest, FkPrintsSleepPoseWithNegativeAngles) {
  // fact sheet §2 case 1: (0.137089955, 0, 0.105441454), quat (0.968912, 0, 0.247404, 0)
  const CliResult r = RunTeleop({"fk", "0", "-1.85", "1.55", "0", "0.8", "0"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  std::istringstream line(r.out);
  double v[7];
  for (double& x : v) line >> x;
  EXPECT_NEAR(v[0], 0.137089955, 1e-9);
  EXPECT_NEAR(v[2], 0.105441454, 1e-9);
  EXPECT_NEAR(v[3], 0.968912, 1e-6);
  EXPECT_NEAR(v[5], 0.247404, 1e-6);
}

TEST(CliTest, FkWithMujocoModelAgreesWithUrdf) {
  const std::vector<std::string> q = {"0.3", "-0.5", "0.7", "0.2", "1.1", "-0.4"};
  std::vector<std::string> args = {"fk"};
  args.insert(args.end(), q.begin(), q.end());
  const CliResult urdf = RunTeleop(args);
  args.push_back("--model");
  args.push_back(DefaultSceneModelPath());
  const CliResult mjcf = RunTeleop(args);
  ASSERT_EQ(mjcf.code, kExitOk) << mjcf.err;
  EXPECT_EQ(urdf.out, mjcf.out);
}

TEST(CliTest, UsageErrorsExitTwoWithAMessage) {
  const std::vector<std::vector<std::string>> bad = {
      {},                                         // no command
      {"fk"},                                     // no angles
      {"fk", "0", "0", "0"},                      // too few
      {"fk", "0", "0", "0", "0", "0", "0", "0"},  // too many
      {"fk", "0", "x", "0", "0", "0", "0"},       // not a number
      {"frobnicate"},                             // unknown command
      {"fk", "0", "0", "0", "0", "0", "0", "--urdf", "/nonexistent.urdf"},
  };
  for (const auto& args : bad) {
    const CliResult r = RunTeleop(args);
    EXPECT_EQ(r.code, kExitBadInput) << ::testing::PrintToString(args);
    EXPECT_FALSE(r.err.empty());
    EXPECT_TRUE(r.out.empty());
  }
}

TEST(CliTest, OutOfRangeAndNonFiniteAnglesNameTheJoint) {
  CliResult r =
      RunTeleop({"fk", "0", "0", "2.0", "0", "0", "0"});  // elbow upper limit 92° = 1.6057
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("elbow"), std::string::npos) << r.err;
  r = RunTeleop({"fk", "0", "0", "0", "0", "nan", "0"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("wrist_angle"), std::string::npos) << r.err;
}

TEST(CliTest, HelpExitsZero) {
  CliResult r = RunTeleop({"--help"});
  EXPECT_EQ(r.code, kExitOk);
  EXPECT_NE(r.out.find("fk"), std::string::npos);
  r = RunTeleop({"fk", "--help"});
  EXPECT_EQ(r.code, kExitOk);
  EXPECT_NE(r.out.find("ee_gripper_link"), std::string::npos);
}

}  // namespace
}  // namespace teleop::app

namespace teleop::app {
namespace {

TEST(CliRunTest, ValidateAcceptsTheShippedScenariosAndRejectsBadOnes) {
  for (const char* name :
       {"box_press", "free_motion", "rrmc_circle", "tremor_filtering", "recorded_replay"}) {
    const CliResult r = RunTeleop({"validate", SourceTreeRoot() + "/scenarios/" + name + ".yaml"});
    EXPECT_EQ(r.code, kExitOk) << name << ": " << r.err;
  }
  const CliResult bad = RunTeleop({"validate", SourceTreeRoot() + "/scenarios/box_press.yaml",
                                   "--set", "haptics.max_force_n=-1"});
  EXPECT_EQ(bad.code, kExitBadInput);
  EXPECT_NE(bad.err.find("haptics.max_force_n"), std::string::npos) << bad.err;
  EXPECT_EQ(RunTeleop({"validate", "/nonexistent.yaml"}).code, kExitBadInput);
}

TEST(CliRunTest, RunExitCodes) {
  const std::string scenario = SourceTreeRoot() + "/scenarios/free_motion.yaml";
  const std::string out = ::testing::TempDir() + "/cli_run";
  // expectations met: 0, and the output directory is named
  CliResult r = RunTeleop({"run", scenario, "--out", out, "--quiet", "--set", "duration_s=0.5"});
  EXPECT_TRUE(std::ifstream(out + "/plots/force.png").good());
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find(out), std::string::npos);
  // an expectation that cannot hold: 1, with the FAIL line
  r = RunTeleop({"run", scenario, "--out", out, "--no-plots", "--set", "duration_s=0.5", "--set",
                 "expect.feedback.max_force_n.min=1"});
  EXPECT_EQ(r.code, kExitExpectationFailed);
  EXPECT_NE(r.out.find("FAIL  feedback.max_force_n"), std::string::npos) << r.out;
  // bad input: 2; a device that is not there: 3
  EXPECT_EQ(RunTeleop({"run", scenario, "--set", "rates.haptic_hz=abc"}).code, kExitBadInput);
  r = RunTeleop({"run", scenario, "--out", out, "--backend", "hardware"});
  EXPECT_EQ(r.code, kExitDeviceError);
  EXPECT_NE(r.err.find("/dev/ttyDXL"), std::string::npos) << r.err;
  EXPECT_EQ(RunTeleop({"run", scenario, "--backend", "warp"}).code, kExitBadInput);
}

}  // namespace
}  // namespace teleop::app

namespace teleop::app {
namespace {

std::vector<double> Numbers(const std::string& text, const std::string& label) {
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    std::string name;
    words >> name;
    if (name != label) continue;
    std::vector<double> v;
    for (double x; words >> x;) v.push_back(x);
    return v;
  }
  return {};
}

TEST(CliSeikoTest, SolvesAStaticPressAndTheTorquesBalanceIt) {
  const CliResult r = RunTeleop({"seiko", "--contact", "0.4", "0", "0.1", "--force", "5"});
  ASSERT_EQ(r.code, kExitOk) << r.err;
  const std::vector<double> q = Numbers(r.out, "q"), tau = Numbers(r.out, "tau"),
                            lambda = Numbers(r.out, "lambda"),
                            residual = Numbers(r.out, "residual");
  ASSERT_EQ(q.size(), 6u);
  ASSERT_EQ(tau.size(), 6u);
  ASSERT_EQ(lambda.size(), 3u);
  EXPECT_NEAR(lambda[2], 5.0, 1e-3);  // the box pushes the tool up by 5 N
  EXPECT_LT(residual.at(0), 1e-6);
  // independently: the printed torques hold gravity and the 5 N push at the printed pose
  const SerialChain chain = LoadUrdfChain(DefaultUrdfPath());
  const JointVector qv(q.data());
  EXPECT_LT((chain.Forward(qv).translation() - Eigen::Vector3d(0.4, 0, 0.1)).norm(), 1e-4);
  const JointVector expected =
      GravityTorques(chain, qv) - ContactTorques(chain, qv, Eigen::Vector3d::Zero(),
                                                 Eigen::Vector3d(lambda[0], lambda[1], lambda[2]));
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(tau[i], expected[i], 1e-5) << i;  // 6 printed decimals
}

TEST(CliSeikoTest, BadOrImpossibleRequests) {
  EXPECT_EQ(RunTeleop({"seiko", "--force", "-1"}).code, kExitBadInput);
  EXPECT_EQ(RunTeleop({"seiko", "--force", "50"}).code, kExitBadInput);  // above 20 N
  EXPECT_EQ(RunTeleop({"seiko", "--contact", "0", "0"}).code, kExitBadInput);
  EXPECT_EQ(RunTeleop({"seiko", "--contact", "5", "0", "0"}).code, kExitBadInput);
  const CliResult far = RunTeleop({"seiko", "--contact", "0.9", "0", "0.1"});
  EXPECT_EQ(far.code, kExitExpectationFailed);
  EXPECT_NE(far.err.find("cannot reach"), std::string::npos) << far.err;
}

TEST(CliRunTest, TouchWithoutOpenHapticsSaysHowToGetIt) {
#ifdef TELEOP_HAVE_OPENHAPTICS
  GTEST_SKIP() << "this build has OpenHaptics; touch_tests covers the backend";
#else
  const std::string scenario = SourceTreeRoot() + "/scenarios/free_motion.yaml";
  const CliResult r = RunTeleop({"run", scenario, "--out", ::testing::TempDir() + "/cli_touch",
                                 "--quiet", "--set", "master.source=touch"});
  EXPECT_EQ(r.code, kExitDeviceError);
  EXPECT_EQ(r.err,
            "teleop run: master.source: touch: this build has no OpenHaptics; install OpenHaptics "
            "and configure with -DTELEOP_WITH_OPENHAPTICS=ON\n");
  EXPECT_TRUE(r.out.empty()) << r.out;
#endif
}

}  // namespace
}  // namespace teleop::app
