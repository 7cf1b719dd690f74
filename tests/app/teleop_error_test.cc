// The one error hierarchy: each error class's exit code, ReportException's mapping of what else
// can arrive, and every kind thrown through `teleop run` from a real bad input.
#include "app/teleop_error.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "app/cli/report_exception.h"
#include "app/hardware/device_error.h"
#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "app/render/osmesa_context.h"
#include "app/report/atomic_file.h"
#include "app/run/video_recording.h"
#include "app/scenario/yaml_fields.h"
#include "app/sim/mujoco_handles.h"
#include "app/sources/recorded_trace.h"
#include "tests/support/run_cli.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

static_assert(std::is_base_of_v<BadInputError, ScenarioError>);
static_assert(std::is_base_of_v<BadInputError, TraceError>);
static_assert(std::is_base_of_v<BadInputError, ModelError>);
static_assert(std::is_base_of_v<BadInputError, MujocoLoadError>);
static_assert(std::is_base_of_v<DeviceIoError, DeviceError>);
static_assert(std::is_base_of_v<DeviceIoError, OutputError>);
static_assert(std::is_base_of_v<DeviceIoError, RenderError>);
static_assert(std::is_base_of_v<TeleopError, BadInputError>);
static_assert(std::is_base_of_v<TeleopError, DeviceIoError>);

/// The exit code and message one catch of the base gives for `error`.
template <class Error>
std::pair<ExitCode, std::string> CaughtAsBase(const Error& error) {
  try {
    throw error;
  } catch (const TeleopError& e) {
    return {e.exit_code(), e.what()};
  }
}

TEST(TeleopErrorTest, EachKindCarriesItsExitCode) {
  using Caught = std::pair<ExitCode, std::string>;
  EXPECT_EQ(CaughtAsBase(ScenarioError("s")), Caught(kExitBadInput, "s"));
  EXPECT_EQ(CaughtAsBase(TraceError("t")), Caught(kExitBadInput, "t"));
  EXPECT_EQ(CaughtAsBase(ModelError("m")), Caught(kExitBadInput, "m"));
  EXPECT_EQ(CaughtAsBase(MujocoLoadError("j")), Caught(kExitBadInput, "j"));
  EXPECT_EQ(CaughtAsBase(DeviceError("d")), Caught(kExitDeviceError, "d"));
  EXPECT_EQ(CaughtAsBase(OutputError("o")), Caught(kExitDeviceError, "o"));
  EXPECT_EQ(CaughtAsBase(RenderError("r")), Caught(kExitDeviceError, "r"));
}

/// Throws `error` from a scope that holds a Hold, as a backend would; ReportException's code, what
/// it wrote, and whether the Hold's destructor ran.
struct Reported {
  int code;
  std::string message;
  bool released;
};
template <class Thrown>
Reported ReportThrown(const Thrown& error) {
  struct Hold {
    bool* released;
    ~Hold() { *released = true; }
  };
  bool released = false;
  std::ostringstream err;
  int code = -1;
  try {
    const Hold hold{&released};
    throw error;
  } catch (...) {
    code = ReportException("teleop run", err);
  }
  return {code, err.str(), released};
}

TEST(ReportExceptionTest, EveryExceptionBecomesAMessageAndAnExitCode) {
  Reported r = ReportThrown(DeviceError("serial port /x: cannot open"));
  EXPECT_EQ(r.code, kExitDeviceError);
  EXPECT_EQ(r.message, "teleop run: serial port /x: cannot open\n");
  EXPECT_TRUE(r.released);
  r = ReportThrown(ScenarioError("a.yaml:3:1: rates.haptic_hz: expected a number"));
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.message, "teleop run: a.yaml:3:1: rates.haptic_hz: expected a number\n");
  // a core constructor's Validate() failure: bad input, but named as our own check
  r = ReportThrown(std::invalid_argument("OneEuroParams: min_cutoff_hz must be > 0"));
  EXPECT_EQ(r.code, kExitBadInput);
  EXPECT_EQ(r.message,
            "teleop run: internal configuration check failed (the scenario check should have "
            "caught this first; please report it): OneEuroParams: min_cutoff_hz must be > 0\n");
  EXPECT_TRUE(r.released);
  r = ReportThrown(std::runtime_error("socket: Permission denied"));
  EXPECT_EQ(r.code, kExitDeviceError);
  EXPECT_EQ(r.message, "teleop run: socket: Permission denied\n");
  r = ReportThrown(42);
  EXPECT_EQ(r.code, kExitDeviceError);
  EXPECT_EQ(r.message, "teleop run: unknown error\n");
  EXPECT_TRUE(r.released);
}

// ---- each kind through `teleop run`, from a real input ----

class TeleopErrorRunTest : public ::testing::Test {
 protected:
  /// `teleop run free_motion.yaml --out <own>/out` with `extra` arguments, 0.2 s, no plots.
  testing::CliResult Run(std::vector<std::string> extra) {
    std::vector<std::string> args = {"run",     SourceTreeRoot() + "/scenarios/free_motion.yaml",
                                     "--out",   out_,
                                     "--quiet", "--no-plots",
                                     "--set",   "duration_s=0.2"};
    args.insert(args.end(), extra.begin(), extra.end());
    return testing::RunTeleop(args);
  }
  /// The run failed with `code`, printed nothing on stdout, left no result, and err holds `text`.
  void ExpectFailed(const testing::CliResult& r, int code, const std::string& text) {
    EXPECT_EQ(r.code, code) << r.err;
    EXPECT_EQ(r.err.rfind("teleop run: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(text), std::string::npos) << text << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(std::filesystem::exists(out_ + "/summary.json"));
    EXPECT_FALSE(std::filesystem::exists(out_ + "/log.csv"));
  }
  const std::string dir_ = testing::TestTempDir();
  const std::string out_ = dir_ + "/out";
};

TEST_F(TeleopErrorRunTest, BadYamlIsAScenarioErrorExitTwo) {
  const std::string bad = testing::WriteTempFile("bad.yaml", "name: x\nrates: [1\n");
  const testing::CliResult r = testing::RunTeleop({"run", bad, "--out", out_, "--quiet"});
  ExpectFailed(r, kExitBadInput, "bad.yaml:");
  EXPECT_NE(r.err.find("not valid YAML"), std::string::npos) << r.err;
}

TEST_F(TeleopErrorRunTest, ABadTraceIsATraceErrorExitTwo) {
  const std::string trace =
      testing::WriteTempFile("bad.csv", "t,x,y,z,clutch,button2\n0,0,0,0,0,0\n0.001,0,abc,0,0,0\n");
  ExpectFailed(Run({"--set", "master.source=recorded", "--set", "master.recorded.file=" + trace}),
               kExitBadInput, "bad.csv:3: column 'y'");
}

TEST_F(TeleopErrorRunTest, ABrokenUrdfIsAModelErrorExitTwo) {
  const std::string urdf =
      testing::WriteTempFile("broken.urdf", "<robot name=\"x\"><link name=\"a\"/>\n");
  ExpectFailed(Run({"--set", "robot.urdf=" + urdf}), kExitBadInput,
               "broken.urdf: not a valid URDF");
}

TEST_F(TeleopErrorRunTest, ABrokenMjcfIsAMujocoLoadErrorExitTwo) {
  const std::string mjcf =
      testing::WriteTempFile("broken.xml", "<mujoco><worldbody><body></mujoco>\n");
  ExpectFailed(Run({"--set", "robot.model=" + mjcf}), kExitBadInput, "broken.xml: XML parse error");
}

TEST_F(TeleopErrorRunTest, AMissingSerialPortIsADeviceErrorExitThree) {
  const std::string port = dir_ + "/ttyDXL";  // this test's own folder: nothing is there
  ExpectFailed(Run({"--backend", "hardware", "--set", "robot.port=" + port}), kExitDeviceError,
               "serial port " + port + ": cannot open");
}

TEST_F(TeleopErrorRunTest, AnOutThatIsAFileIsAnOutputErrorExitThree) {
  const std::string file = testing::WriteTempFile("a_file", "x");
  const testing::CliResult r =
      testing::RunTeleop({"run", SourceTreeRoot() + "/scenarios/free_motion.yaml", "--out", file,
                          "--quiet", "--no-plots", "--set", "duration_s=0.2"});
  ExpectFailed(r, kExitDeviceError, file + ": cannot create directory");
}

TEST_F(TeleopErrorRunTest, AnUnknownCameraIsAScenarioErrorExitTwo) {
  // checked against the scene before anything runs (CheckScenarioInputs), so it is bad input
  ExpectFailed(Run({"--render", "--set", "render.camera=nosuch"}), kExitBadInput,
               "render.camera: expected a camera of robot.model");
}

TEST_F(TeleopErrorRunTest, AnEncoderThatCannotStartIsARenderErrorExitThree) {
  // a PATH without ffmpeg: the video encoder cannot be started, a fault of this machine
  const char* path = std::getenv("PATH");
  const std::string saved = path != nullptr ? path : "";
  const std::string empty_bin = dir_ + "/bin";
  std::filesystem::create_directories(empty_bin);
  setenv("PATH", empty_bin.c_str(), 1);
  const testing::CliResult r = Run({"--render"});
  setenv("PATH", saved.c_str(), 1);
  ExpectFailed(r, kExitDeviceError,
               RenderingAvailable() ? "cannot start ffmpeg" : "this build has no renderer");
}

}  // namespace
}  // namespace teleop::app
