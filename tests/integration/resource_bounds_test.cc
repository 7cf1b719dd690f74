// Resource bounds with the built binary: a run that cannot fit on the disk is refused before it
// writes anything (exit 2, with the estimate), in `teleop run` and as an error row of a study;
// a file system that fills while a run writes is exit 3 naming the file, with no new output under
// a final name. The disk is "filled" without privilege: the child runs under RLIMIT_FSIZE with
// SIGXFSZ ignored, so a write past the limit fails with EFBIG as a full disk fails with ENOSPC.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "app/model/source_tree.h"
#include "app/run/output_estimate.h"
#include "app/study/results_table.h"
#include "tests/support/child_teleop.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;
using testing::ReadWholeFile;
using testing::RunTeleopBinary;

std::string Scenario(const std::string& name) {
  return SourceTreeRoot() + "/scenarios/" + name + ".yaml";
}

// `teleop args...` with no file larger than `max_file_bytes` (its stdout and stderr too)
testing::ChildResult RunTeleopWithFileLimit(const std::vector<std::string>& args,
                                            const std::string& dir, rlim_t max_file_bytes) {
  fs::create_directories(dir);
  const pid_t pid = fork();
  if (pid == 0) {
    // the disposition "ignored" survives execv: write() then fails with EFBIG instead of a signal
    signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{max_file_bytes, max_file_bytes};
    if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(126);
    const pid_t teleop = testing::SpawnTeleop(args, dir);
    _exit(testing::WaitForExit(teleop) & 0xFF);
  }
  const int code = testing::WaitForExit(pid);
  return {code, ReadWholeFile(dir + "/stdout"), ReadWholeFile(dir + "/stderr")};
}

// the files of `dir` with their contents, recursively
std::vector<std::pair<std::string, std::string>> Contents(const std::string& dir) {
  std::vector<std::pair<std::string, std::string>> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) {
      files.emplace_back(entry.path().lexically_relative(dir).string(),
                         ReadWholeFile(entry.path().string()));
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

// the largest run the loader allows: 3600 s at 10 kHz (3.6e7 ticks), every tick logged, an
// uncompressed run.mcap (in `teleop run`) and 240 fps of 1280x720 video: over 200 GB
const std::vector<std::string> kHugeRun = {"--set", "duration_s=3600",
                                           "--set", "rates.haptic_hz=10000",
                                           "--set", "rates.physics_dt_s=0.0001",
                                           "--set", "render.enabled=true",
                                           "--set", "render.fps=240",
                                           "--set", "render.width=1280",
                                           "--set", "render.height=720"};

// skips when this machine's disk could hold even that
void SkipIfTheDiskHoldsTheHugeRun(const std::string& dir) {
  const std::optional<double> free = FreeDiskBytes(dir);
  if (!free || *free > 200e9) GTEST_SKIP() << "the disk has room for the largest run";
}

TEST(ResourceBounds, ARunThatCannotFitIsRefusedBeforeItWritesAnything) {
  const std::string dir = testing::TestTempDir();
  fs::remove_all(dir + "/out");
  SkipIfTheDiskHoldsTheHugeRun(dir);
  std::vector<std::string> args = {"run",     Scenario("free_motion"), "--out", dir + "/out",
                                   "--quiet", "--mcap-compression",    "none"};
  args.insert(args.end(), kHugeRun.begin(), kHugeRun.end());
  const testing::ChildResult r = RunTeleopBinary(args, dir + "/run");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(dir + "/out: this run would write about "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("log.csv 3.6e+07 rows × "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("GB free; log fewer rows (rates.log_every)"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(ResourceBounds, AStudyRunThatCannotFitIsAnErrorRowWithTheEstimate) {
  const std::string dir = testing::TestTempDir();
  fs::remove_all(dir + "/study");
  SkipIfTheDiskHoldsTheHugeRun(dir);
  std::vector<std::string> args = {"sweep", Scenario("free_motion"), "--keep", "all",
                                   "--out", dir + "/study",          "--quiet"};
  args.insert(args.end(), kHugeRun.begin(), kHugeRun.end());
  const testing::ChildResult r = RunTeleopBinary(args, dir + "/run");
  EXPECT_EQ(r.code, 3) << r.out << r.err;  // a study with an error row (ResultsExitCode)
  const ResultsTable table = ReadResultsCsv(dir + "/study/results.csv");
  ASSERT_EQ(table.runs.size(), 1u);
  EXPECT_EQ(table.runs[0].status, RunStatus::kError);
  EXPECT_NE(table.runs[0].message.find("this run would write about "), std::string::npos)
      << table.runs[0].message;
  EXPECT_NE(table.runs[0].message.find("video.mp4 ≈ "), std::string::npos) << table.runs[0].message;
  EXPECT_FALSE(fs::exists(dir + "/study/runs/0000/log.csv"));
}

struct DiskFullCase {
  const char* name;
  std::vector<std::string> options;
  rlim_t max_file_bytes;
  const char* failed_file;  ///< the message names <out>/<failed_file>, then <reason>
  const char* reason;
  /// the log, run.mcap and summary are committed before this file is written (the plots): then
  /// only the plots must be the earlier run's
  bool after_commit{false};
};

class DiskFull : public ::testing::TestWithParam<DiskFullCase> {};

// an earlier complete run, then the same run on a "full disk": exit 3 naming the file, and the
// folder holds exactly the earlier run's files (nothing new under a final name, no .partial)
TEST_P(DiskFull, IsExit3NamingTheFileAndLeavesTheEarlierOutputs) {
  const DiskFullCase& c = GetParam();
  const std::string dir = testing::TestTempDir();
  fs::remove_all(dir + "/out");
  std::vector<std::string> args = {
      "run", Scenario("free_motion"), "--out", dir + "/out", "--quiet", "--set", "duration_s=3"};
  args.insert(args.end(), c.options.begin(), c.options.end());
  std::vector<std::string> first = args;
  first.insert(first.end(), {"--set", "haptics.stiffness_n_per_m=300"});  // other bytes
  ASSERT_LE(RunTeleopBinary(first, dir + "/first").code, 1);
  const auto earlier = Contents(dir + "/out");
  ASSERT_GE(earlier.size(), 4u);

  const testing::ChildResult r = RunTeleopWithFileLimit(args, dir + "/full", c.max_file_bytes);
  EXPECT_EQ(r.code, 3) << r.err;
  const std::size_t named = r.err.find(dir + "/out/" + c.failed_file);
  EXPECT_NE(named, std::string::npos) << r.err;
  EXPECT_NE(r.err.find(c.reason, named), std::string::npos) << r.err;
  auto after = Contents(dir + "/out");
  std::vector<std::pair<std::string, std::string>> expected = earlier;
  if (c.after_commit) {
    const auto plots_only = [](std::vector<std::pair<std::string, std::string>>* files) {
      files->erase(std::remove_if(files->begin(), files->end(),
                                  [](const auto& f) { return f.first.rfind("plots/", 0) != 0; }),
                   files->end());
    };
    for (const auto& f : after) EXPECT_EQ(f.first.find(".partial"), std::string::npos) << f.first;
    plots_only(&after);
    plots_only(&expected);
    ASSERT_EQ(expected.size(), 4u);
  }
  ASSERT_EQ(after.size(), expected.size());
  for (std::size_t i = 0; i < after.size(); ++i) {
    EXPECT_EQ(after[i].first, expected[i].first);
    EXPECT_TRUE(after[i].second == expected[i].second) << after[i].first << " changed";
  }
}

// free_motion for 3 s: log.csv about 2.7 MB, run.mcap about 1.4 MB (zstd) or 5.1 MB (none)
std::vector<DiskFullCase> DiskFullCases() {
  return {// the log fills the disk while the run goes on: its writer thread fails, and the run
          // finds it when it commits the log (without run.mcap, which would fail first: it is
          // committed first)
          DiskFullCase{
              "LogCsv", {"--no-mcap"}, 512 * 1024, "log.csv", ": write failed (File too large"},
          // the same in a paced run
          DiskFullCase{"LogCsvPaced",
                       {"--speed", "max", "--no-mcap"},
                       512 * 1024,
                       "log.csv",
                       ": write failed (File too large"},
          // run.mcap (written beside the loop) is the larger file: it fails, the log does not
          DiskFullCase{"RunMcap",
                       {"--mcap-compression", "none", "--set", "rates.log_every=1"},
                       4 * 1024 * 1024,
                       "run.mcap",
                       ": write failed (File too large"},
          // a 20-ms log (18 kB) fits, the plots (30 to 85 kB each) do not: gnuplot exits 0 with its
          // PNG cut short, which must not be renamed into place
          DiskFullCase{"Plots",
                       {"--no-mcap", "--no-report", "--set", "duration_s=0.02"},
                       24 * 1024,
                       "plots/",
                       ": write failed (gnuplot's PNG is cut short",
                       true},
#ifdef TELEOP_WITH_RENDER
          // a log of 3 rows, the video (about 30 kB) does not fit: ffmpeg cannot write its end
          DiskFullCase{"Video",
                       {"--render", "--no-mcap", "--no-report", "--no-plots", "--set",
                        "rates.log_every=1000", "--set", "duration_s=2"},
                       6 * 1024,
                       "video.mp4",
                       ": ffmpeg failed to encode the video"}
#endif
  };
}

INSTANTIATE_TEST_SUITE_P(Writers, DiskFull, ::testing::ValuesIn(DiskFullCases()),
                         [](const ::testing::TestParamInfo<DiskFullCase>& info) {
                           return info.param.name;
                         });

}  // namespace
}  // namespace teleop::app
