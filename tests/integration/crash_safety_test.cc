// Crash safety of a run's outputs: a child `teleop run` (the built binary) is killed with SIGKILL
// (no destructor, no signal handler runs) after a random delay spread over its whole duration, so
// that kills land while it loads, simulates, encodes the video, commits run.mcap and log.csv,
// plots, writes the report and swaps its folder in (most at a uniform random moment of the run,
// some just after a short phase's file appears, which uniform moments rarely hit). Before each kill
// the output folder holds a complete earlier run; after it, the folder must be exactly that earlier
// run (every file's bytes) or a complete new one (or absent), with no partial file under a final
// name (app/report/atomic_file.h, AtomicFolder). The seed is printed; TELEOP_CRASH_SEED=N repeats a
// sequence, TELEOP_CRASH_KILLS=N changes the number of kills (50).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/io/time_series_csv.h"
#include "app/model/source_tree.h"
#include "app/report/atomic_file.h"
#include "app/study/worker_pool.h"
#include "tests/support/child_teleop.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using testing::ReadWholeFile;

// a folder's files (relative path → FNV-1a hash of the bytes), recursively
using Contents = std::map<std::string, std::uint64_t>;

std::uint64_t Fnv1a(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : bytes) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h;
}

Contents ContentsOf(const std::string& dir) {
  Contents files;
  std::error_code error;
  if (!fs::is_directory(dir, error)) return files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (!entry.is_directory()) {
      files[entry.path().lexically_relative(dir).string()] =
          Fnv1a(ReadWholeFile(entry.path().string()));
    }
  }
  return files;
}

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

struct RunConfig {
  bool video{false};
  double duration_s{0.3};
};

std::vector<std::string> Args(const std::string& out, const RunConfig& c) {
  std::vector<std::string> args = {
      "run",   SourceTreeRoot() + "/scenarios/free_motion.yaml", "--out", out, "--quiet",
      "--set", "duration_s=" + std::to_string(c.duration_s)};
  if (c.video) {
    args.insert(args.end(),
                {"--render", "--set", "render.width=320", "--set", "render.height=240"});
  }
  return args;
}

std::vector<std::string> ExpectedFiles(const RunConfig& c) {
  std::vector<std::string> files = {"scenario.resolved.yaml",
                                    "log.csv",
                                    "run.mcap",
                                    "summary.json",
                                    "report.html",
                                    "plots/force.png",
                                    "plots/joints.png",
                                    "plots/tracking.png",
                                    "plots/tracking_error.png"};
  if (c.video) files.push_back("video.mp4");
  return files;
}

// "" when `dir` holds the complete outputs of a run of `c`, else what is wrong
std::string WhyNotComplete(const std::string& dir, const RunConfig& c,
                           const std::string& also = "") {
  const Contents contents = ContentsOf(dir);
  std::vector<std::string> expected = ExpectedFiles(c);
  if (!also.empty()) expected.push_back(also);
  if (contents.size() != expected.size()) {
    return "holds " + std::to_string(contents.size()) + " files, expected " +
           std::to_string(expected.size());
  }
  for (const std::string& f : expected) {
    if (contents.count(f) == 0) return "no " + f;
  }
  double ticks = -1.0;
  try {
    const YAML::Node summary = YAML::LoadFile(dir + "/summary.json");
    if (summary["interrupted"].as<bool>()) return "summary.json: interrupted";
    if (std::abs(summary["duration_s"].as<double>() - c.duration_s) > 1e-9) {
      return "summary.json: another run's duration_s";
    }
    ticks = summary["ticks"].as<double>();
  } catch (const YAML::Exception& e) {
    return std::string("summary.json does not parse: ") + e.what();
  }
  const std::string log = ReadWholeFile(dir + "/log.csv");
  if (log.empty() || log.back() != '\n') return "log.csv: the last line is cut";
  TimeSeriesCsv rows;
  if (const std::string error = ReadTimeSeriesCsv(dir + "/log.csv", &rows); !error.empty()) {
    return "log.csv: " + error;
  }
  if (static_cast<double>(rows.rows()) != ticks) return "log.csv: not one row per tick";
  const std::string magic("\x89MCAP0\r\n", 8);
  const std::string mcap = ReadWholeFile(dir + "/run.mcap");
  if (mcap.size() < 16 || mcap.compare(0, 8, magic) != 0 ||
      mcap.compare(mcap.size() - 8, 8, magic) != 0) {
    return "run.mcap: no footer magic";
  }
  const std::string report = ReadWholeFile(dir + "/report.html");
  if (report.find("</html>") == std::string::npos) return "report.html is cut";
  for (const std::string& f : expected) {
    if (!EndsWith(f, ".png")) continue;
    const std::string png = ReadWholeFile(dir + "/" + f);
    if (png.size() < 12 || png.compare(png.size() - 8, 4, "IEND") != 0) return f + " is cut";
  }
  if (c.video) {
    const std::string mp4 = ReadWholeFile(dir + "/video.mp4");
    if (mp4.find("moov") == std::string::npos || mp4.find("mdat") == std::string::npos) {
      return "video.mp4 is cut";
    }
  }
  return "";
}

// what the killed process was doing, read from its staging folder (a dead process's stays as it
// was at the kill until the next run removes it) and from where its main thread slept
std::string PhaseOf(const std::string& staging, bool final_is_new, const std::string& wchan,
                    const RunConfig& c) {
  const auto has = [&](const std::string& f) { return fs::exists(staging + "/" + f); };
  if (staging.empty()) return final_is_new ? "exiting after the swap" : "loading";
  if (final_is_new) return "removing the earlier folder";
  if (has("report.html")) return "swapping the folder in";
  if (has("summary.json")) {
    for (const char* png : {"force.png", "joints.png", "tracking.png", "tracking_error.png"}) {
      if (!has(std::string("plots/") + png)) return "plotting";
    }
    return "writing the report";
  }
  if (has("run.mcap") || has("log.csv")) return "committing run.mcap, log.csv, summary";
  if (c.video && has("video.mp4.partial") && wchan.find("do_wait") != std::string::npos) {
    return "encoding the video";
  }
  if (has("log.csv.partial")) return "simulating (log, run.mcap, video streamed)";
  return "creating the writers";
}

// the processes `pid`'s threads started (gnuplot, ffmpeg), which outlive it when it is killed
std::vector<pid_t> ChildrenOf(pid_t pid) {
  std::vector<pid_t> children;
  std::error_code error;
  const std::string tasks = "/proc/" + std::to_string(pid) + "/task";
  for (fs::directory_iterator it(tasks, error), end; !error && it != end; it.increment(error)) {
    std::istringstream list(ReadWholeFile(it->path().string() + "/children"));
    for (pid_t child; list >> child;) children.push_back(child);
  }
  return children;
}

// whether `pid` is a study's worker process (app/study/worker_pool.h names them)
bool IsWorker(pid_t pid) {
  std::ifstream comm("/proc/" + std::to_string(pid) + "/comm");
  std::string name;
  std::getline(comm, name);
  return name == kWorkerProcessName;
}

// waits (up to 30 s) until the processes `pids` have ended
void WaitUntilGone(const std::vector<pid_t>& pids) {
  const auto deadline = Clock::now() + std::chrono::seconds(30);
  for (const pid_t p : pids) {
    // gone, or a zombie its new parent has not reaped yet
    while (Clock::now() < deadline && kill(p, 0) == 0 &&
           ReadWholeFile("/proc/" + std::to_string(p) + "/stat").find(") Z ") ==
               std::string::npos) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
}

int EnvInt(const char* name, int fallback) {
  const char* text = std::getenv(name);
  return text != nullptr ? std::atoi(text) : fallback;
}

// simulated seconds of a run: short, with everything a run writes
constexpr double kDuration_s = 0.3;

TEST(CrashSafety, SigkillAtRandomMomentsLeavesTheEarlierRunOrTheNewOneWhole) {
  const std::string dir = testing::TestTempDir();
  const std::string out = dir + "/out";
  fs::remove_all(out);
  const unsigned seed = static_cast<unsigned>(
      EnvInt("TELEOP_CRASH_SEED", static_cast<int>(std::random_device()() & 0x7fffffff)));
  const int kills = EnvInt("TELEOP_CRASH_KILLS", 50);
  std::printf("crash safety: seed %u (TELEOP_CRASH_SEED=%u repeats it), %d kills\n", seed, seed,
              kills);
  std::mt19937 random(seed);

  // one complete run of each configuration: the first earlier result, and its wall time, over
  // which the kills are spread
  std::map<bool, double> wall_s;
  RunConfig previous;
  for (const bool video : {false,
#ifdef TELEOP_WITH_RENDER
                           true
#endif
       }) {
    previous = RunConfig{video, kDuration_s};
    const auto start = Clock::now();
    const testing::ChildResult r = testing::RunTeleopBinary(Args(out, previous), dir + "/child");
    ASSERT_EQ(r.code, 0) << r.err;
    wall_s[video] = std::chrono::duration<double>(Clock::now() - start).count();
    ASSERT_EQ(WhyNotComplete(out, previous), "");
    std::printf("crash safety: a complete run%s takes %.2f s\n", video ? " with video" : "",
                wall_s[video]);
  }

  std::map<std::string, int> phases, outcomes;
  int partial_under_final_name = 0;
  int ended_before_the_kill = 0;
  std::size_t orphans = 0;
  for (int i = 0; i < kills; ++i) {
    // the folder holds a complete earlier run (after an outcome "none", a new one is made)
    if (!fs::exists(out)) {
      ASSERT_EQ(testing::RunTeleopBinary(Args(out, previous), dir + "/child").code, 0);
    }
    ASSERT_EQ(WhyNotComplete(out, previous), "") << "before kill " << i;
    const Contents earlier = ContentsOf(out);

    // every tenth run records a video, when this build renders; each run's duration differs, so
    // its summary tells it from the earlier one
    RunConfig config{wall_s.count(true) > 0 && i % 10 == 9, kDuration_s + 0.002 * (i + 1)};
    // most kills at a uniform random moment of the run; every fifth a random 0-0.5 ms after a
    // file of a short phase appears (uniform moments rarely land in those)
    const double delay_s =
        std::uniform_real_distribution<double>(0.0, wall_s[config.video])(random);
    const char* const kMarkers[] = {"log.csv", "summary.json", "report.html.partial", "report.html",
                                    ""};
    std::string marker = i % 5 == 2 ? kMarkers[(i / 5) % 5] : "-";
    // every other video run: while ffmpeg finishes the video (the run waits for it)
    if (config.video && i % 20 == 19) marker = "@encoding";
    const double after_marker_s = std::uniform_real_distribution<double>(0.0, 0.0005)(random);
    const std::uint64_t earlier_summary = earlier.at("summary.json");
    const auto start = Clock::now();
    const pid_t pid = testing::SpawnTeleop(Args(out, config), dir + "/child");
    int status = 0;
    bool ended = false;
    std::optional<Clock::time_point> seen;
    const auto due = [&] {
      if (marker == "-") return Clock::now() - start >= std::chrono::duration<double>(delay_s);
      if (!seen) {
        // "": the new folder swapped in (its summary.json replaced the earlier one)
        bool there = false;
        if (marker.empty()) {
          there = Fnv1a(ReadWholeFile(out + "/summary.json")) != earlier_summary;
        } else if (marker == "@encoding") {
          there = ReadWholeFile("/proc/" + std::to_string(pid) + "/wchan").find("do_wait") !=
                  std::string::npos;
        } else {
          for (const std::string& s : StagingFolders(out)) {
            there = there || (s.find("-" + std::to_string(pid) + "-") != std::string::npos &&
                              fs::exists(s + "/" + marker));
          }
        }
        if (there) seen = Clock::now();
      }
      return seen && Clock::now() - *seen >= std::chrono::duration<double>(after_marker_s);
    };
    while (!(ended = waitpid(pid, &status, WNOHANG) == pid) && !due()) {
      // (a marker is looked for without pause: its phase may last a millisecond)
      if (marker == "-") std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    if (ended) {
      // the machine is faster than it was: the kills are spread over the shorter run from now on
      if (marker == "-") {
        wall_s[config.video] = std::chrono::duration<double>(Clock::now() - start).count();
      }
      ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
          << ReadWholeFile(dir + "/child/stderr");
      ASSERT_EQ(WhyNotComplete(out, config), "");
      previous = config;
      ++ended_before_the_kill;
      --i;
      ASSERT_LT(ended_before_the_kill, kills) << "the runs keep ending before their kill";
      continue;
    }
    const std::string wchan = ReadWholeFile("/proc/" + std::to_string(pid) + "/wchan");
    const std::vector<pid_t> children = ChildrenOf(pid);
    kill(pid, SIGKILL);
    const int code = testing::WaitForExit(pid);
    if (code == 0) {  // it ended between the last look and the kill
      previous = config;
      ++ended_before_the_kill;
      --i;
      continue;
    }
    // what the killed run had started (a gnuplot drawing a PNG, an ffmpeg the video) goes on
    // alone into the staging folder: every fourth kill lets it finish and judges the folder once
    // it is done too; the others kill it as well (as the OOM killer or a Slurm job's end kills
    // the whole group), which keeps the test short
    if (i % 4 == 0) {
      orphans += children.size();
    } else {
      for (const pid_t child : children) kill(child, SIGKILL);
    }
    WaitUntilGone(children);

    // the staging folder the killed process left, if any
    std::string staging;
    for (const std::string& s : StagingFolders(out)) {
      if (s.find(".staging-" + std::to_string(pid) + "-") != std::string::npos) staging = s;
    }
    const Contents after = ContentsOf(out);
    for (const auto& [name, hash] : after) {
      partial_under_final_name += name.find(".partial") != std::string::npos;
      EXPECT_EQ(name.find(".partial"), std::string::npos) << "kill " << i << ": " << name;
    }
    std::string outcome;
    if (!fs::exists(out)) {
      outcome = "none";
    } else if (after == earlier) {
      outcome = "previous kept";
    } else {
      const std::string why = WhyNotComplete(out, config);
      EXPECT_EQ(why, "") << "kill " << i << " after " << delay_s << " s (seed " << seed
                         << "): the folder is neither the earlier run nor a complete new one";
      partial_under_final_name += !why.empty();
      outcome = why.empty() ? "new complete" : "MIXED";
    }
    EXPECT_EQ(code, 1000 + SIGKILL);
    const std::string phase = PhaseOf(staging, outcome == "new complete", wchan, config);
    if (std::getenv("TELEOP_CRASH_VERBOSE") != nullptr) {
      std::printf("  kill %2d %s%s: %s, %s\n", i,
                  marker == "-" ? ("after " + std::to_string(delay_s) + " s").c_str()
                                : ("at " + (marker.empty() ? "the swap" : marker)).c_str(),
                  config.video ? " (video)" : "", phase.c_str(), outcome.c_str());
    }
    ++phases[phase];
    ++outcomes[outcome];
    if (outcome == "new complete") previous = config;
  }

  // the next run removes what the killed ones left beside the folder, and completes
  ASSERT_EQ(testing::RunTeleopBinary(Args(out, previous), dir + "/child").code, 0);
  EXPECT_EQ(WhyNotComplete(out, previous), "");
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".staging-"), std::string::npos)
        << entry.path();
  }

  std::printf("crash safety: %d kills (seed %u)\n  where they landed:\n", kills, seed);
  for (const auto& [phase, n] : phases) std::printf("    %3d  %s\n", n, phase.c_str());
  std::printf("  outcomes:\n");
  for (const auto& [outcome, n] : outcomes) std::printf("    %3d  %s\n", n, outcome.c_str());
  std::printf("  partial files under a final name: %d\n", partial_under_final_name);
  std::printf("  runs that ended before their kill (not counted): %d\n", ended_before_the_kill);
  std::printf("  gnuplot or ffmpeg processes left to finish alone after their run's kill: %zu\n",
              orphans);
  EXPECT_EQ(partial_under_final_name, 0);
  EXPECT_EQ(outcomes.count("MIXED"), 0u);
}

// A study's run is a run's folder too: its worker process (a fork of `teleop sweep`) is killed
// at a random moment; runs/<id>/ is then the earlier run or the new one, whole, and the launcher
// records the kill in result.json beside it
TEST(CrashSafety, AKilledStudyRunLeavesItsEarlierFolderOrTheNewOneWhole) {
  const std::string dir = testing::TestTempDir();
  const std::string root = dir + "/study";
  const std::string run = root + "/runs/0000";
  fs::remove_all(root);
  const auto args = [&](double duration_s) {
    return std::vector<std::string>{"sweep",
                                    SourceTreeRoot() + "/scenarios/free_motion.yaml",
                                    "--keep",
                                    "all",
                                    "--out",
                                    root,
                                    "--quiet",
                                    "--set",
                                    "duration_s=" + std::to_string(duration_s)};
  };
  const auto start = Clock::now();
  ASSERT_EQ(testing::RunTeleopBinary(args(kDuration_s), dir + "/child").code, 0);
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  RunConfig previous{false, kDuration_s};
  ASSERT_EQ(WhyNotComplete(run, previous, "result.json"), "");
  const unsigned seed = std::random_device()();
  std::printf("crash safety of a study's run: seed %u\n", seed);
  std::mt19937 random(seed);
  std::map<std::string, int> outcomes;
  for (int i = 0; i < EnvInt("TELEOP_CRASH_STUDY_KILLS", 8); ++i) {
    Contents earlier = ContentsOf(run);
    earlier.erase("result.json");
    const RunConfig config{false, kDuration_s + 0.002 * (i + 1)};
    const pid_t launcher = testing::SpawnTeleop(args(config.duration_s), dir + "/child");
    const double delay_s = std::uniform_real_distribution<double>(0.1, wall_s)(random);
    const auto begun = Clock::now();
    std::this_thread::sleep_until(begun + std::chrono::duration<double>(delay_s));
    std::vector<pid_t> orphans;
    for (const pid_t w : ChildrenOf(launcher)) {
      // the launcher's workers only: not what it starts otherwise (LeakSanitizer's tracer, a task
      // of the launcher's own while it checks for leaks at its exit: killed, the launcher spins)
      if (!IsWorker(w)) continue;
      const std::vector<pid_t> children = ChildrenOf(w);
      orphans.insert(orphans.end(), children.begin(), children.end());
      kill(w, SIGKILL);
    }
    const int code = testing::WaitForExit(launcher);
    WaitUntilGone(orphans);
    Contents after = ContentsOf(run);
    const std::string result = ReadWholeFile(run + "/result.json");
    after.erase("result.json");
    for (const auto& [name, hash] : after) {
      EXPECT_EQ(name.find(".partial"), std::string::npos) << name;
    }
    std::string outcome;
    if (after == earlier) {
      outcome = "previous kept";
    } else {
      EXPECT_EQ(WhyNotComplete(run, config, "result.json"), "") << "kill " << i;
      outcome = "new complete";
      previous = config;
    }
    if (code == 3) {
      // the worker was killed: recorded so (a run that had ended first is exit 0)
      EXPECT_NE(result.find("\"status\": \"error\""), std::string::npos) << result;
      EXPECT_NE(result.find("signal 9"), std::string::npos) << result;
    } else {
      EXPECT_EQ(code, 0) << ReadWholeFile(dir + "/child/stderr");
      outcome = "ended before the kill";
    }
    ++outcomes[outcome];
  }
  std::printf("crash safety of a study's run:");
  for (const auto& [outcome, n] : outcomes) std::printf(" %d %s;", n, outcome.c_str());
  std::printf("\n");
}

std::vector<std::string> Names(const std::vector<std::string>& paths) {
  std::vector<std::string> names;
  for (const std::string& p : paths) names.push_back(fs::path(p).filename().string());
  return names;
}

// AtomicFolder on its own: what killed owners left is removed (or, for a folder renamed aside by
// the two-rename fallback, put back), a live owner's staging folder is left alone
TEST(CrashSafety, AtomicFolderRemovesOnlyWhatDeadOwnersLeft) {
  const std::string dir = testing::TestTempDir();
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = dir + "/out";
  const std::string dead = dir + "/.out.staging-1-dead";
  const std::string live = dir + "/.out.staging-live";
  // a dead owner that had renamed the earlier folder aside (no final folder now) ...
  fs::create_directories(dead + ".old");
  std::ofstream(dead + ".old/summary.json") << "{\"earlier\": true}\n";
  fs::create_directories(dead + "/plots");
  std::ofstream(dead + ".lock");
  // ... and a live one (its lock held here)
  fs::create_directories(live);
  std::ofstream(live + ".lock");
  const int held = open((live + ".lock").c_str(), O_RDWR);
  ASSERT_EQ(flock(held, LOCK_EX), 0);
  {
    AtomicFolder folder(out, [](const std::string&) { return false; });
    EXPECT_EQ(ReadWholeFile(out + "/summary.json"), "{\"earlier\": true}\n");
    EXPECT_FALSE(fs::exists(dead));
    EXPECT_FALSE(fs::exists(dead + ".lock"));
    EXPECT_TRUE(fs::exists(live));
    EXPECT_EQ(Names(StagingFolders(out)), Names({folder.staging(), live}));
    std::ofstream(folder.staging() + "/summary.json") << "{}\n";
    std::ofstream(out + "/notes.txt") << "mine\n";  // not the run's: kept
    folder.Commit();
  }
  EXPECT_EQ(ReadWholeFile(out + "/summary.json"), "{}\n");
  EXPECT_EQ(ReadWholeFile(out + "/notes.txt"), "mine\n");
  EXPECT_EQ(Names(StagingFolders(out)), Names({live}));
  close(held);
  {
    AtomicFolder next(out, [](const std::string&) { return false; });
  }  // not committed
  EXPECT_TRUE(StagingFolders(out).empty());
  EXPECT_EQ(ReadWholeFile(out + "/summary.json"), "{}\n");
}

// a folder that holds things but no run's outputs is not replaced: refused before the run
TEST(CrashSafety, ARunRefusesAFolderThatIsNotARunsFolder) {
  const std::string dir = testing::TestTempDir();
  fs::remove_all(dir + "/mine");
  fs::create_directories(dir + "/mine");
  std::ofstream(dir + "/mine/thesis.tex") << "\\begin{document}\n";
  const testing::ChildResult r =
      testing::RunTeleopBinary({"run", SourceTreeRoot() + "/scenarios/free_motion.yaml", "--out",
                                dir + "/mine", "--quiet", "--set", "duration_s=0.05"},
                               dir + "/child");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(dir + "/mine: not a run's folder (it holds thesis.tex"), std::string::npos)
      << r.err;
  EXPECT_EQ(ContentsOf(dir + "/mine").size(), 1u);
}

}  // namespace
}  // namespace teleop::app
