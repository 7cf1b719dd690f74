#pragma once
/// Runs jobs in worker processes, at most N at a time, so that a job that crashes (a signal, an
/// abort, a wild pointer) or leaks takes down only its own process, never the study.
///
/// Each job is a fork(2) of the calling process: the child inherits everything loaded so far
/// (copy-on-write, so the study's scenarios are read once), runs the job's function, sends the
/// function's message back on a pipe and leaves with _exit(2) and the function's return value.
/// Its standard output goes to /dev/null (a job reports through its message and its files); its
/// standard error stays the caller's. The pipe is close-on-exec, so programs the job starts
/// (gnuplot, ffmpeg) never hold it open: it reaches end-of-file exactly when the child exits.
///
/// Not thread-safe, and the caller must be single-threaded when it starts a job (fork copies only
/// the calling thread).

#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace teleop::app {

/// The name every child gives itself (its comm, as ps and top show it; at most 15 characters):
/// the launcher stays "teleop", so a person, or a test that kills workers, can tell them apart
/// from it and from what the launcher itself starts.
inline constexpr const char* kWorkerProcessName = "teleop worker";

/// What a job's child process did.
struct JobEnd {
  std::size_t job{0};  ///< the job number given to Start
  /// How it ended: exited with `exit_code` (signal 0), or killed by `signal` (exit_code -1).
  int exit_code{-1};
  int signal{0};
  std::string message;  ///< what the job's function wrote to *message (at most 16 KiB)
  double wall_s{0.0};   ///< from fork to the end of the child
};

/// "killed by signal 11 (Segmentation fault)" or "exited with 4": for a job that did not return.
std::string DescribeAbnormalEnd(const JobEnd& end);

class WorkerPool {
 public:
  /// The function a child runs: returns its exit code (0..255) and may set *message.
  using Job = std::function<int(std::string* message)>;

  WorkerPool() = default;
  /// Waits for every child still running (they are not killed).
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Forks a child that runs `job`. Throws DeviceIoError if the pipe or the fork fails.
  void Start(std::size_t job_number, const Job& job);

  /// Waits until a child ends or `timeout` passes, and returns the jobs that ended (possibly
  /// none; a signal to the caller also returns early, with none).
  std::vector<JobEnd> Wait(std::chrono::milliseconds timeout);

  /// Sends `signal` to every running child.
  void SignalAll(int signal);

  std::size_t running() const { return children_.size(); }

 private:
  struct Child {
    pid_t pid;
    int fd;  ///< read end of its message pipe
    std::size_t job;
    std::chrono::steady_clock::time_point start;
    std::string message;
  };
  JobEnd Reap(Child* child);

  std::vector<Child> children_;
};

}  // namespace teleop::app
