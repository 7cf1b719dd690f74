// The soak on the hardware path (issue 15): `teleop run --backend hardware` as a child process for
// TELEOP_SOAK_S seconds (60 by default; tests/soak/soak.sh runs it for longer) against the
// emulated Dynamixel bus with 1 % of the replies corrupted or lost (seed TELEOP_SOAK_SEED) and the
// elbow's servo restarting halfway through (silent 0.8 s, back with torque off and its RAM reset).
//
// Asserted: the run ends with exit 0, its log has every tick of the pacer exactly once
// (t = k / haptic_hz for k = 0 .. ticks−1), the arm holds while the servo is away (the other
// servos' goals do not move), the servo is set up again (torque on, profile written) and the
// summary says so with a warning, the line faults are counted, and the child's resident set grows
// by less than 1 MB after the first minute while the ticks run (after the first quarter of a
// shorter run; VmRSS of /proc/<pid>/status every 0.25 s). Nothing is
// asserted about time: a loaded machine makes more overruns, which are counted and printed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/hardware/dynamixel_control_table.h"
#include "tests/support/child_teleop.h"
#include "tests/support/dynamixel_emulator.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

using testing::DynamixelEmulator;
using testing::DynamixelEmulatorOptions;
using Clock = std::chrono::steady_clock;

constexpr int kRebootedServo = 4;  // the elbow
constexpr double kSilentS = 0.8;
constexpr int kHeldServos[] = {1, 2, 6, 7, 8};

double EnvNumber(const char* name, double fallback) {
  const char* text = std::getenv(name);
  return text != nullptr && *text != '\0' ? std::atof(text) : fallback;
}

// VmRSS of `pid` [kB], or −1 once it is gone
long ResidentKb(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::atol(line.c_str() + 6);
  }
  return -1;
}

double Number(const std::string& json, const std::string& key) {
  const std::size_t at = json.find("\"" + key + "\":");
  return at == std::string::npos ? std::nan("") : std::atof(json.c_str() + at + key.size() + 3);
}

// the value of "key" inside the group "group": {...} of summary.json
double Figure(const std::string& json, const std::string& group, const std::string& key) {
  const std::size_t at = json.find("\"" + group + "\":");
  if (at == std::string::npos) return std::nan("");
  const std::size_t end = json.find('}', at);
  return Number(json.substr(at, end - at), key);
}

struct RssSample {
  double t_s;
  long kb;
};

TEST(DynamixelSoakTest, ALongRunOnANoisyBusWithAServoRestartLosesNothingAndRecovers) {
  const double duration_s = EnvNumber("TELEOP_SOAK_S", 60.0);
  const auto seed = static_cast<std::uint64_t>(EnvNumber("TELEOP_SOAK_SEED", 1.0));
  const double reboot_at_s = 0.5 * duration_s;
  // the first minute, or the first quarter of a shorter run, is the warm-up
  const double warm_s = std::min(60.0, 0.25 * duration_s);
  ASSERT_GE(duration_s, 8.0) << "TELEOP_SOAK_S: at least 8 s";

  const std::string dir = testing::TestTempDir();
  char scenario_text[1024];
  std::snprintf(scenario_text, sizeof(scenario_text),
                "name: dxl_soak\n"
                "duration_s: %.3f\n"
                "robot:\n"
                "  q_initial: [0, -0.543559, 0.935556, 0, -0.391997, 0]\n"
                "master:\n"
                "  source: synthetic\n"
                "  synthetic: {kind: circle, radius_m: 0.03, frequency_hz: 0.25, axis: [0, 0, 1]}\n"
                "ik: {k_t_per_s: 20, k_r_per_s: 20}\n",
                duration_s);
  const std::string scenario = testing::WriteTempFile("dxl_soak.yaml", scenario_text);
  const std::string out = dir + "/out";

  DynamixelEmulatorOptions options;
  options.q_initial << 0, -0.543559, 0.935556, 0, -0.391997, 0;
  options.reply_fault_probability = 0.01;
  options.seed = seed;
  DynamixelEmulator emulator(options);

  const Clock::time_point start = Clock::now();
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(Clock::now() - start).count();
  };
  std::vector<std::string> args = {
      "run",        scenario,    "--out",    out,     "--quiet",
      "--no-plots", "--backend", "hardware", "--set", "robot.port=" + emulator.port()};
  // more arguments for the child, space-separated (tests/soak/soak.sh passes them on)
  if (const char* extra = std::getenv("TELEOP_SOAK_ARGS")) {
    std::istringstream words(extra);
    for (std::string word; words >> word;) args.push_back(word);
  }
  const pid_t pid = testing::SpawnTeleop(args, dir + "/child");
  ASSERT_GT(pid, 0);

  std::vector<RssSample> rss;
  bool rebooted = false;
  std::vector<std::vector<std::uint32_t>> held_goals;  // while the servo is away
  int status = 0;
  pid_t done = 0;
  // the run's own deadline, with room for the start, the end and a loaded machine
  const double give_up_s = duration_s * 1.6 + 60.0;
  while ((done = waitpid(pid, &status, WNOHANG)) == 0 && elapsed_s() < give_up_s) {
    const long kb = ResidentKb(pid);
    if (kb > 0) rss.push_back({elapsed_s(), kb});
    if (!rebooted && elapsed_s() >= reboot_at_s) {
      emulator.RebootServo(kRebootedServo, kSilentS);
      rebooted = true;
      // the backend notices at its next state read (10 ms); then the goals stand still
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
      while (emulator.Rebooting(kRebootedServo)) {
        std::vector<std::uint32_t> goals;
        for (int id : kHeldServos) goals.push_back(emulator.Register(id, kDxlGoalPosition));
        held_goals.push_back(goals);
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
      }
      continue;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  if (done == 0) {
    kill(pid, SIGKILL);
    waitpid(pid, &status, 0);
    FAIL() << "the run did not end within " << give_up_s << " s";
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
  ASSERT_EQ(code, 0) << testing::ReadWholeFile(dir + "/child/stderr");
  ASSERT_TRUE(rebooted);

  // every tick in the log, once, in order
  const long ticks = std::lround(duration_s * 1000.0);
  std::ifstream log(out + "/log.csv");
  std::string line;
  ASSERT_TRUE(std::getline(log, line));
  ASSERT_EQ(line.rfind("t,", 0), 0u) << line;
  const std::size_t fresh_column = [&] {
    std::size_t column = 0;
    for (std::size_t at = 0; at < line.size(); ++at) {
      if (line.compare(at, 6, ",fresh") == 0 && (at + 6 == line.size() || line[at + 6] == ',')) {
        return column + 1;
      }
      if (line[at] == ',') ++column;
    }
    return std::string::npos;
  }();
  ASSERT_NE(fresh_column, std::string::npos) << line;
  long rows = 0, gaps = 0, stale_rows = 0;
  while (std::getline(log, line)) {
    const double t = std::atof(line.c_str());
    if (std::abs(t - rows * 1e-3) > 1e-9) ++gaps;
    std::size_t at = 0;
    for (std::size_t c = 0; c < fresh_column && at != std::string::npos; ++c) {
      at = line.find(',', at + 1);
    }
    if (at != std::string::npos && line[at + 1] == '0') ++stale_rows;
    ++rows;
  }
  EXPECT_EQ(rows, ticks);
  EXPECT_EQ(gaps, 0);

  // the arm held while the servo was away
  ASSERT_FALSE(held_goals.empty());
  for (const std::vector<std::uint32_t>& goals : held_goals) EXPECT_EQ(goals, held_goals.front());
  // and the restarted servo is set up again: torque on, the profile of the last command
  EXPECT_EQ(emulator.Register(kRebootedServo, kDxlTorqueEnable), 1u);
  EXPECT_GT(emulator.Register(kRebootedServo, kDxlProfileVelocity), 0u);
  EXPECT_EQ(emulator.reboots(), 1);

  const std::string summary = testing::ReadWholeFile(out + "/summary.json");
  EXPECT_EQ(Number(summary, "ticks"), static_cast<double>(ticks));
  EXPECT_EQ(Figure(summary, "dynamixel", "restarts"), 1.0);
  EXPECT_GE(Figure(summary, "dynamixel", "away"), 1.0);
  EXPECT_GE(Figure(summary, "dynamixel", "longest_away_s"), 0.5 * kSilentS);
  EXPECT_NE(summary.find("servo ID 4 (elbow) restarted"), std::string::npos) << summary;
  const double line_faults =
      Figure(summary, "dynamixel", "bad_crc") + Figure(summary, "dynamixel", "timeouts") +
      Figure(summary, "dynamixel", "wrong_id") + Figure(summary, "dynamixel", "malformed");
  const long noise = emulator.corrupted_replies() + emulator.lost_replies();
  // every corrupted or lost reply failed an attempt (two in one attempt count once), and the
  // restart's silence failed some more
  EXPECT_GT(noise, 0);
  EXPECT_GT(line_faults, 0.5 * noise);
  EXPECT_GT(Figure(summary, "dynamixel", "retries"), 0.0);
  EXPECT_GE(Figure(summary, "pacer", "overruns"), 0.0);

  // the resident set after the warm-up, while the ticks run: the run is paced on the wall clock
  // and starts after the child does, so it cannot have ended before duration_s; what follows
  // (the MCAP's summary, the report) is the end, not growth
  long warm_kb = -1, end_kb = -1, peak_kb = -1, exit_kb = -1;
  for (const RssSample& s : rss) {
    exit_kb = s.kb;
    if (s.t_s > duration_s) continue;
    if (s.t_s >= warm_s && warm_kb < 0) warm_kb = s.kb;
    if (warm_kb > 0) peak_kb = std::max(peak_kb, s.kb);
    end_kb = s.kb;
  }
  ASSERT_GT(warm_kb, 0);
  if (std::getenv("TELEOP_SOAK_RSS") != nullptr) {
    for (const RssSample& s : rss) std::printf("soak: rss %.1f s %ld kB\n", s.t_s, s.kb);
  }
  EXPECT_LT(peak_kb - warm_kb, 1024)
      << "kB after " << warm_s << " s: " << warm_kb << " -> peak " << peak_kb;

  // the figures, for tests/soak/soak.sh and the README
  std::printf(
      "soak: duration %.0f s, seed %llu\n"
      "soak: ticks %ld of %ld, lost ticks %ld, time gaps %ld, ticks without a fresh state %ld\n"
      "soak: replies %ld, corrupted %ld, lost %ld; attempts failed: bad CRC %.0f, timeout %.0f, "
      "wrong ID %.0f, malformed %.0f; retries %.0f; state reads %.0f, missed on every attempt "
      "%.0f\n"
      "soak: servo %d restarted at %.1f s (silent %.1f s): away periods %.0f, longest %.3f s, "
      "restarts recovered %.0f\n"
      "soak: RSS %ld kB at %.0f s, %ld kB at the end of the ticks (peak after warm-up %ld kB, "
      "growth %+ld kB), %ld kB while writing the outputs\n"
      "soak: pacer overruns %.0f of %ld ticks, real-time scheduling %.0f\n",
      duration_s, static_cast<unsigned long long>(seed), rows, ticks, ticks - rows, gaps,
      stale_rows, emulator.replies(), emulator.corrupted_replies(), emulator.lost_replies(),
      Figure(summary, "dynamixel", "bad_crc"), Figure(summary, "dynamixel", "timeouts"),
      Figure(summary, "dynamixel", "wrong_id"), Figure(summary, "dynamixel", "malformed"),
      Figure(summary, "dynamixel", "retries"), Figure(summary, "dynamixel", "state_reads"),
      Figure(summary, "dynamixel", "missed_reads"), kRebootedServo, reboot_at_s, kSilentS,
      Figure(summary, "dynamixel", "away"), Figure(summary, "dynamixel", "longest_away_s"),
      Figure(summary, "dynamixel", "restarts"), warm_kb, warm_s, end_kb, peak_kb, peak_kb - warm_kb,
      exit_kb, Figure(summary, "pacer", "overruns"), ticks, Figure(summary, "pacer", "realtime"));
}

}  // namespace
}  // namespace teleop::app
