#include "app/study/local_launcher.h"

#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <thread>

#include "app/cli/report_exception.h"
#include "app/run/scenario_runner.h"
#include "app/study/study_loader.h"
#include "app/study/worker_pool.h"

namespace teleop::app {
namespace {

using Clock = std::chrono::steady_clock;

/// "1:05" or "1:02:05".
std::string Duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char text[32];
  if (s >= 3600) {
    std::snprintf(text, sizeof(text), "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(text, sizeof(text), "%ld:%02ld", s / 60, s % 60);
  }
  return text;
}

RunOutcome OutcomeOf(const std::string& id, const JobEnd& end) {
  RunOutcome outcome;
  outcome.id = id;
  outcome.wall_s = end.wall_s;
  outcome.message = end.message;
  outcome.exit_code = end.signal != 0 ? kExitDeviceError : end.exit_code;
  if (end.signal != 0) {
    outcome.status = RunStatus::kError;
    outcome.message = DescribeAbnormalEnd(end) + (end.message.empty() ? "" : ": " + end.message);
  } else if (end.exit_code == kExitOk) {
    outcome.status = RunStatus::kOk;
    outcome.message.clear();
  } else if (end.exit_code == kExitExpectationFailed) {
    outcome.status = RunStatus::kFailed;
  } else {
    outcome.status = RunStatus::kError;
    if (end.exit_code == kExitInterrupted) outcome.message = "interrupted";
    if (outcome.message.empty()) outcome.message = DescribeAbnormalEnd(end);
  }
  // one line, as results.csv's message column wants
  std::replace(outcome.message.begin(), outcome.message.end(), '\n', ' ');
  while (!outcome.message.empty() && outcome.message.back() == ' ') outcome.message.pop_back();
  return outcome;
}

/// The progress line: redrawn in place on a terminal; elsewhere a line per tenth of the runs.
class ProgressLine {
 public:
  ProgressLine(const LocalLaunchOptions& options, std::size_t total)
      : out_(options.progress),
        terminal_(options.terminal),
        label_(options.label),
        total_(total),
        start_(Clock::now()) {}

  void Record(const RunOutcome& outcome) {
    ++done_;
    failed_ += outcome.status == RunStatus::kFailed;
    errors_ += outcome.status == RunStatus::kError;
    if (out_ == nullptr) return;
    if (outcome.status != RunStatus::kOk) {
      Clear();
      *out_ << "  run " << outcome.id << " " << RunStatusName(outcome.status) << ": "
            << outcome.message << "\n";
    }
    const std::size_t tenth = std::max<std::size_t>(1, (total_ + 9) / 10);
    if (terminal_ || done_ % tenth == 0 || done_ == total_) Draw();
  }

  void Finish() {
    if (out_ != nullptr && terminal_ && drawn_) *out_ << "\n" << std::flush;
  }

 private:
  void Clear() {
    if (terminal_ && drawn_) *out_ << "\r\033[K";
  }
  void Draw() {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    std::string line = label_ + ": " + std::to_string(done_) + "/" + std::to_string(total_) +
                       " runs, " + std::to_string(failed_) + " failed, " + std::to_string(errors_) +
                       (errors_ == 1 ? " error" : " errors");
    if (done_ < total_) {
      line += ", ETA " + Duration(elapsed / done_ * (total_ - done_));
    } else {
      line += " in " + Duration(elapsed);
    }
    if (terminal_) {
      *out_ << "\r\033[K" << line << std::flush;
      drawn_ = true;
    } else {
      *out_ << line << "\n" << std::flush;
    }
  }

  std::ostream* out_;
  bool terminal_;
  std::string label_;
  std::size_t total_;
  Clock::time_point start_;
  std::size_t done_{0}, failed_{0}, errors_{0};
  bool drawn_{false};
};

}  // namespace

Shard ParseShard(const std::string& text) {
  const std::size_t slash = text.find('/');
  const auto number = [](const std::string& s, std::size_t* value) {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) {
      return false;
    }
    *value = std::stoul(s);
    return true;
  };
  Shard shard;
  if (slash == std::string::npos || !number(text.substr(0, slash), &shard.index) ||
      !number(text.substr(slash + 1), &shard.count) || shard.count == 0 ||
      shard.index >= shard.count) {
    throw StudyError("--shard " + text + ": expected I/N with whole numbers 0 <= I < N");
  }
  return shard;
}

std::pair<std::size_t, std::size_t> ShardRange(std::size_t run_count, Shard shard) {
  // 64-bit products: 10⁷ runs × 10⁹ shards stays far below 2⁶⁴
  const auto bound = [&](std::size_t i) {
    return static_cast<std::size_t>(static_cast<unsigned long long>(i) * run_count / shard.count);
  };
  return {bound(shard.index), bound(shard.index + 1)};
}

int DefaultJobs() {
  if (const char* slurm = std::getenv("SLURM_CPUS_PER_TASK")) {
    char* end = nullptr;
    const long n = std::strtol(slurm, &end, 10);
    if (end != slurm && *end == '\0' && n >= 1 && n <= 4096) return static_cast<int>(n);
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0 && CPU_COUNT(&set) > 0) return CPU_COUNT(&set);
  return static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

StudyRunFunction TeleopStudyRun(const Study& study, const StudyScenarios& scenarios,
                                KeepOutputs keep, const std::atomic<int>* interrupts,
                                bool report) {
  return [&study, &scenarios, keep, interrupts, report](const StudyRun& run, const std::string& run_dir,
                                                std::string* message) -> int {
    try {
      const Scenario scenario = StudyRunScenario(scenarios, study, run);
      RunOptions options;
      options.out_dir = run_dir;
      options.write_log = keep != KeepOutputs::kSummaries;
      options.plots = keep == KeepOutputs::kAll;
      options.video = keep == KeepOutputs::kAll;
      options.interrupts = interrupts;
      options.report = report;
      const RunResult result = RunScenario(scenario, options);
      if (result.interrupted) return kExitInterrupted;
      if (result.all_expectations_met) return kExitOk;
      *message = FailedExpectationsMessage(result);
      return kExitExpectationFailed;
    } catch (...) {
      std::ostringstream err;
      const int code = ReportException("teleop run", err);
      *message = err.str();
      return code;
    }
  };
}

LocalLaunchReport LaunchLocally(const std::vector<StudyRun>& runs,
                                const StudyRunFunction& run_function,
                                const LocalLaunchOptions& options) {
  LocalLaunchReport report;
  report.recorded.assign(runs.size(), false);
  // what is to do: every run, or (--resume) those not complete; a run to do loses its old record
  // first, so an interruption never leaves a stale result.json that looks like this run's
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string dir = RunDir(options.root, runs[i].id);
    if (options.resume && RunIsComplete(dir, options.resolved_yaml.at(i))) {
      report.recorded[i] = true;
      ++report.skipped;
      continue;
    }
    ForgetRunOutcome(dir);
    todo.push_back(i);
  }

  ProgressLine progress(options, todo.size());
  const auto interrupted = [&] { return options.interrupts != nullptr && *options.interrupts > 0; };
  WorkerPool pool;
  std::size_t next = 0;
  bool passed_on = false;
  while (pool.running() > 0 || (next < todo.size() && !interrupted())) {
    while (!interrupted() && next < todo.size() && pool.running() < std::size_t(options.jobs)) {
      const std::size_t i = todo[next++];
      const StudyRun& run = runs[i];
      const std::string dir = RunDir(options.root, run.id);
      pool.Start(i, [&run_function, &run, dir](std::string* message) {
        return run_function(run, dir, message);
      });
    }
    if (interrupted() && !passed_on) {
      // a signal sent to the launcher alone (kill, scancel) reaches its runs too
      pool.SignalAll(SIGINT);
      passed_on = true;
    }
    for (const JobEnd& end : pool.Wait(std::chrono::milliseconds(200))) {
      const RunOutcome outcome = OutcomeOf(runs[end.job].id, end);
      WriteRunOutcome(RunDir(options.root, outcome.id), outcome);
      report.recorded[end.job] = true;
      if (options.on_recorded) options.on_recorded(end.job);
      ++report.ran;
      report.failed += outcome.status == RunStatus::kFailed;
      report.errors += outcome.status == RunStatus::kError;
      progress.Record(outcome);
    }
  }
  progress.Finish();
  report.interrupted = interrupted();
  return report;
}

}  // namespace teleop::app
