// `teleop` run in-process: output format, usage errors and exit codes.
#include "app/cli/cli.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "app/build_info.h"
#include "app/cli/suggest.h"
#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/scenario/scenario.h"
#include "core/dynamics/gravity.h"
#include "core/dynamics/static_derivatives.h"
#include "tests/support/run_cli.h"
#include "tests/support/temp_file.h"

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
  // the "sleep" case of tests/support/vx300s_reference.h: (0.137089955, 0, 0.105441454), quat
  // (0.968912, 0, 0.247404, 0)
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

/// Runs `command` in the source tree; its exit status.
int Shell(const std::string& command) {
  return std::system(("cd '" + SourceTreeRoot() + "' && " + command + " >/dev/null 2>&1").c_str());
}

TEST(CliTest, VersionNamesTheProjectVersionAndTheCommitBuiltFrom) {
  const CliResult r = RunTeleop({"--version"});
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(r.out, std::string("teleop ") + BuildVersion() + " (commit " + BuildCommit() + ")\n");
  EXPECT_TRUE(r.err.empty()) << r.err;
  // the version is the one project() declares
  std::ifstream cmake(SourceTreeRoot() + "/CMakeLists.txt");
  const std::string text((std::istreambuf_iterator<char>(cmake)), {});
  std::smatch match;
  ASSERT_TRUE(std::regex_search(text, match, std::regex(R"(project\(\w+ VERSION ([0-9.]+))")));
  EXPECT_EQ(BuildVersion(), match[1].str());
  // the commit: a full hash this repository has (maybe with local edits), or unknown without git
  const std::string commit = BuildCommit();
  if (Shell("git rev-parse --show-toplevel") != 0) {
    EXPECT_EQ(commit, "unknown");
  } else {
    ASSERT_TRUE(std::regex_match(commit, std::regex("[0-9a-f]{40}(-dirty)?"))) << commit;
    EXPECT_EQ(Shell("git cat-file -e " + commit.substr(0, 40) + "^{commit}"), 0) << commit;
  }
}

TEST(CliTest, AnUnknownCommandOrOptionSuggestsTheNearest) {
  const std::string scenario = SourceTreeRoot() + "/scenarios/free_motion.yaml";
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"rnu", scenario},
       "teleop: unknown command 'rnu'; did you mean 'run'?\n"
       "Run 'teleop --help' for the commands.\n"},
      {{"validte", scenario},
       "teleop: unknown command 'validte'; did you mean 'validate'?\n"
       "Run 'teleop --help' for the commands.\n"},
      {{"frobnicate"},
       "teleop: unknown command 'frobnicate'\nRun 'teleop --help' for the commands.\n"},
      {{"--verison"},
       "teleop: unknown option '--verison'; did you mean '--version'?\n"
       "Run 'teleop --help' for usage.\n"},
      {{"run", scenario, "--outt", "x"},
       "teleop run: unknown option '--outt'; did you mean '--out'?\n"
       "Run 'teleop run --help' for usage.\n"},
      {{"validate", "--sett=duration_s=1", scenario},
       "teleop validate: unknown option '--sett'; did you mean '--set'?\n"
       "Run 'teleop validate --help' for usage.\n"},
      {{"run", scenario, "--no-plot"},
       "teleop run: unknown option '--no-plot'; did you mean '--no-plots'?\n"
       "Run 'teleop run --help' for usage.\n"},
      {{"run", scenario, "-x"},
       "teleop run: unknown option '-x'\nRun 'teleop run --help' for usage.\n"},
  };
  for (const auto& [args, message] : cases) {
    const CliResult r = RunTeleop(args);
    EXPECT_EQ(r.code, kExitBadInput) << ::testing::PrintToString(args);
    EXPECT_EQ(r.err, message) << ::testing::PrintToString(args);
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
}

TEST(CliTest, AMissingCommandOrScenarioPointsToTheHelp) {
  CliResult r = RunTeleop({});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err,
            "teleop: a command is required (fk, filter, run, seiko, validate, sweep, check)\n"
            "Run 'teleop --help' for usage.\n");
  for (const char* command : {"run", "validate"}) {
    r = RunTeleop({command});
    EXPECT_EQ(r.code, kExitBadInput);
    EXPECT_EQ(r.err, std::string("teleop ") + command + ": scenario is required\nRun 'teleop " +
                         command + " --help' for usage.\n");
  }
  r = RunTeleop({"run", "--help"});
  EXPECT_EQ(r.code, kExitOk);
  EXPECT_NE(r.out.find("scenario TEXT ... REQUIRED"), std::string::npos) << r.out;
}

TEST(SuggestTest, EditDistanceCountsEditsAndAdjacentSwaps) {
  EXPECT_EQ(EditDistance("", ""), 0u);
  EXPECT_EQ(EditDistance("run", "run"), 0u);
  EXPECT_EQ(EditDistance("", "abc"), 3u);
  EXPECT_EQ(EditDistance("rnu", "run"), 1u);         // one swap
  EXPECT_EQ(EditDistance("--outt", "--out"), 1u);    // one deletion
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);  // two substitutions, one insertion
  EXPECT_EQ(EditDistance("ca", "abc"), 3u);  // optimal string alignment: no edit of a swapped pair
  EXPECT_EQ(EditDistance("abc", "ca"), 3u);
}

TEST(SuggestTest, NearestNameOnlyWhenCloseEnough) {
  const std::vector<std::string> commands = {"fk", "filter", "run", "seiko", "validate"};
  EXPECT_EQ(NearestName("rnu", commands), "run");
  EXPECT_EQ(NearestName("rn", commands), "run");
  EXPECT_EQ(NearestName("fitler", commands), "filter");
  EXPECT_EQ(NearestName("seik", commands), "seiko");
  EXPECT_EQ(NearestName("run", commands), "");  // a known name is no typo
  EXPECT_EQ(NearestName("x", commands), "");
  EXPECT_EQ(NearestName("fx", commands), "");  // half of a short name changed is another word
  EXPECT_EQ(NearestName("frobnicate", commands), "");
  EXPECT_EQ(NearestName("--telemetry-evry", {"--telemetry", "--telemetry-every"}),
            "--telemetry-every");
  EXPECT_EQ(NearestName("ab", {"abc", "abd"}), "abc");  // a tie: the first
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
  const std::string out = testing::TestTempDir() + "/out";
  // expectations met: 0, and the output directory is named
  CliResult r = RunTeleop({"run", scenario, "--out", out, "--quiet", "--set", "duration_s=0.5"});
  EXPECT_TRUE(std::ifstream(out + "/plots/force.png").good());
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_NE(r.out.find(out), std::string::npos);
  // an expectation that cannot hold: 1, with the FAIL line (the --set bound joins the file's
  // max: 0.5; a min above it would be bad input)
  r = RunTeleop({"run", scenario, "--out", out, "--no-plots", "--set", "duration_s=0.5", "--set",
                 "expect.feedback.max_force_n.min=0.4"});
  EXPECT_EQ(r.code, kExitExpectationFailed);
  EXPECT_NE(r.out.find("FAIL  feedback.max_force_n"), std::string::npos) << r.out;
  // bad input: 2; a device that is not there (a port in this test's own folder): 3
  EXPECT_EQ(RunTeleop({"run", scenario, "--set", "rates.haptic_hz=abc"}).code, kExitBadInput);
  const std::string port = testing::TestTempDir() + "/ttyDXL";
  r = RunTeleop(
      {"run", scenario, "--out", out, "--backend", "hardware", "--set", "robot.port=" + port});
  EXPECT_EQ(r.code, kExitDeviceError);
  EXPECT_NE(r.err.find(port), std::string::npos) << r.err;
  EXPECT_EQ(RunTeleop({"run", scenario, "--backend", "warp"}).code, kExitBadInput);
}

TEST(CliRunTest, AnEmptyPathOptionIsAnError) {
  const std::string scenario = SourceTreeRoot() + "/scenarios/free_motion.yaml";
  CliResult r = RunTeleop({"run", scenario, "--out", "", "--set", "duration_s=0.1"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err,
            "teleop run: --out: expected a path, got an empty string\n"
            "Run 'teleop run --help' for usage.\n");
  r = RunTeleop({"run", scenario, "--out", testing::TestTempDir() + "/out", "--record-trace", "",
                 "--set", "duration_s=0.1"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_NE(r.err.find("--record-trace: expected a path"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(testing::TestTempDir() + "/out"));
}

TEST(CliRunTest, ValidateChecksEveryFileAndReportsEach) {
  const std::string free_motion = SourceTreeRoot() + "/scenarios/free_motion.yaml";
  const std::string box_press = SourceTreeRoot() + "/scenarios/box_press.yaml";
  const std::string bad = testing::WriteTempFile("bad.yaml", "name: [x\n");
  const std::string missing = testing::TestTempDir() + "/missing.yaml";
  CliResult r = RunTeleop({"validate", free_motion, bad, box_press, missing});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.out,
            free_motion + ": ok (free_motion, 8 s)\n" + box_press + ": ok (box_press, 8.5 s)\n");
  // one line each, in order (the loader may print the path normalised: match the file names)
  const std::size_t first = r.err.find("bad.yaml:");
  const std::size_t second = r.err.find("missing.yaml:");
  EXPECT_EQ(r.err.rfind("teleop validate: ", 0), 0u) << r.err;
  EXPECT_NE(first, std::string::npos) << r.err;
  EXPECT_NE(second, std::string::npos) << r.err;
  EXPECT_LT(first, second) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 2) << r.err;
  r = RunTeleop({"validate", free_motion, "--set", "duration_s=1", box_press});  // one value each
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_EQ(r.out,
            free_motion + ": ok (free_motion, 1 s)\n" + box_press + ": ok (box_press, 1 s)\n");
}

constexpr const char* kShortRun = "duration_s: 0.2\n";

TEST(CliRunTest, SeveralScenariosRunEachIntoItsFolderAndExitWithTheWorst) {
  const std::string alpha =
      testing::WriteTempFile("alpha.yaml", std::string("name: alpha\n") + kShortRun);
  const std::string beta = testing::WriteTempFile(
      "beta.yaml", std::string("name: beta\n") + kShortRun +
                       "expect: {feedback.max_force_n: {min: 1}}\n");  // free motion: fails
  const std::string port = testing::TestTempDir() + "/ttyDXL";         // nothing there
  const std::string gamma = testing::WriteTempFile(
      "gamma.yaml", std::string("name: gamma\n") + kShortRun +
                        "robot: {backend: hardware, port: '" + port + "'}\n");
  const std::string out = testing::TestTempDir() + "/out";
  // an expectation fails (1) and a device is missing (3): 3, and the runs after it still run
  CliResult r = RunTeleop({"run", beta, gamma, alpha, "--out", out, "--quiet", "--no-plots"});
  EXPECT_EQ(r.code, kExitDeviceError) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out + "/alpha/summary.json"));
  EXPECT_TRUE(std::filesystem::exists(out + "/beta/summary.json"));
  EXPECT_FALSE(std::filesystem::exists(out + "/gamma/summary.json"));
  EXPECT_NE(r.out.find("-> " + out + "/alpha\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("FAIL  feedback.max_force_n"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("teleop run: serial port " + port), std::string::npos) << r.err;
  // 0 and 1: 1
  EXPECT_EQ(RunTeleop({"run", alpha, beta, "--out", out, "--quiet", "--no-plots"}).code,
            kExitExpectationFailed);
  // one scenario: --out is its own folder
  r = RunTeleop({"run", alpha, "--out", out + "/one", "--quiet", "--no-plots"});
  EXPECT_EQ(r.code, kExitOk) << r.err;
  EXPECT_TRUE(std::filesystem::exists(out + "/one/summary.json"));
}

TEST(CliRunTest, SeveralScenariosAreAllCheckedBeforeAnyRuns) {
  const std::string alpha =
      testing::WriteTempFile("alpha.yaml", std::string("name: alpha\n") + kShortRun);
  const std::string other =
      testing::WriteTempFile("other.yaml", std::string("name: alpha\n") + kShortRun);
  const std::string bad = testing::WriteTempFile("bad.yaml", "name: [x\n");
  const std::string out = testing::TestTempDir() + "/out";
  CliResult r = RunTeleop({"run", alpha, bad, "--out", out, "--quiet"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err.rfind("teleop run: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find("bad.yaml:"), std::string::npos) << r.err;
  r = RunTeleop({"run", alpha, other, "--out", out, "--quiet"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err, "teleop run: " + alpha + " and " + other +
                       " are both named 'alpha'; their outputs would go to one folder\n");
  r = RunTeleop({"run", alpha, bad, "--out", out, "--quiet", "--record-trace", out + "/t.csv"});
  EXPECT_EQ(r.code, kExitBadInput);
  r = RunTeleop({"run", alpha, SourceTreeRoot() + "/scenarios/free_motion.yaml", "--out", out,
                 "--quiet", "--record-trace", out + "/t.csv"});
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.err, "teleop run: --record-trace: records one scenario, 2 were given\n");
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(CliRunTest, ATestCannotRunTheRealArm) {
  // RunTeleop asks RealDevicePort first and refuses whatever it names. Only the guard itself is
  // exercised here, never RunTeleop with a port outside the allowed places: if the guard broke,
  // such a test would itself open the device it is meant to protect. No device path is written
  // here either: the default port comes from the scenario's defaults, and "outside the test's
  // folder" is shown with a path that is no device.
  static const std::string scenario = SourceTreeRoot() + "/scenarios/free_motion.yaml";
  const std::string default_port = RobotConfig{}.port;
  ASSERT_FALSE(default_port.empty());
  EXPECT_EQ(testing::RealDevicePort({"run", scenario, "--backend", "hardware"}), default_port);
  const std::string elsewhere = "/nonexistent/teleop_test_port";  // not in TestTempDir()
  EXPECT_EQ(testing::RealDevicePort({"run", scenario, "--set", "robot.backend=hardware", "--set",
                                     "robot.port=" + elsewhere}),
            elsewhere);
  EXPECT_EQ(testing::RealDevicePort({"run", scenario, "--backend", "hardware", "--set",
                                     "robot.port=" + testing::TestTempDir() + "/port"}),
            "");
  EXPECT_EQ(testing::RealDevicePort({"run", scenario, "--set", "robot.port=" + elsewhere}), "");
  EXPECT_EQ(testing::RealDevicePort({"validate", scenario, "--backend", "hardware"}), "");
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
  const CliResult r = RunTeleop({"run", scenario, "--out", testing::TestTempDir() + "/out",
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
