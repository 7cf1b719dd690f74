#include "app/study/worker_pool.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>

#include "app/teleop_error.h"

namespace teleop::app {
namespace {

constexpr std::size_t kMaxMessageBytes = 16 * 1024;

std::string SystemError(const std::string& what) {
  return "worker pool: " + what + ": " + std::strerror(errno);
}

/// The child's side: stdout to /dev/null, run, send the message, leave without running the
/// parent's atexit handlers or static destructors (they belong to the parent).
[[noreturn]] void RunChild(int fd, const WorkerPool::Job& job) {
  ::prctl(PR_SET_NAME, kWorkerProcessName);
  const int null_fd = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (null_fd >= 0) {
    std::fflush(stdout);
    ::dup2(null_fd, STDOUT_FILENO);
    ::close(null_fd);
  }
  std::string message;
  int code = 3;
  try {
    code = job(&message);
  } catch (const std::exception& e) {
    message = e.what();
  } catch (...) {
    message = "an unknown exception";
  }
  if (message.size() > kMaxMessageBytes) message.resize(kMaxMessageBytes);
  // a pipe holds 64 KiB, so this never blocks on a parent that reads only after the end
  std::size_t written = 0;
  while (written < message.size()) {
    const ssize_t n = ::write(fd, message.data() + written, message.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    written += static_cast<std::size_t>(n);
  }
  std::fflush(nullptr);
  ::_exit(code & 0xff);
}

}  // namespace

std::string DescribeAbnormalEnd(const JobEnd& end) {
  if (end.signal != 0) {
    return "crashed: killed by signal " + std::to_string(end.signal) + " (" +
           strsignal(end.signal) + ")";
  }
  return "exited with " + std::to_string(end.exit_code);
}

WorkerPool::~WorkerPool() {
  for (Child& child : children_) {
    ::close(child.fd);
    int status = 0;
    while (::waitpid(child.pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

void WorkerPool::Start(std::size_t job_number, const Job& job) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw DeviceIoError(SystemError("pipe"));
  std::fflush(nullptr);  // nothing buffered is written twice
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw DeviceIoError(SystemError("fork"));
  }
  if (pid == 0) {
    ::close(fds[0]);
    // the other children's pipes are close-on-exec but not closed by fork: close them, so each
    // pipe's only writer is its own child
    for (const Child& child : children_) ::close(child.fd);
    RunChild(fds[1], job);
  }
  ::close(fds[1]);
  children_.push_back({pid, fds[0], job_number, start, {}});
}

JobEnd WorkerPool::Reap(Child* child) {
  ::close(child->fd);
  int status = 0;
  while (::waitpid(child->pid, &status, 0) < 0) {
    if (errno != EINTR) break;
  }
  JobEnd end;
  end.job = child->job;
  end.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - child->start).count();
  end.message = std::move(child->message);
  if (WIFEXITED(status)) {
    end.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    end.signal = WTERMSIG(status);
  }
  return end;
}

std::vector<JobEnd> WorkerPool::Wait(std::chrono::milliseconds timeout) {
  std::vector<JobEnd> ended;
  if (children_.empty()) return ended;
  std::vector<pollfd> fds;
  fds.reserve(children_.size());
  for (const Child& child : children_) fds.push_back({child.fd, POLLIN, 0});
  // poll is never restarted after a signal handler (signal(7)): a Ctrl-C returns at once
  const int ready = ::poll(fds.data(), fds.size(), static_cast<int>(timeout.count()));
  if (ready <= 0) return ended;
  std::vector<Child> still_running;
  for (std::size_t i = 0; i < children_.size(); ++i) {
    Child& child = children_[i];
    bool at_end = false;
    if (fds[i].revents != 0) {
      char buffer[4096];
      const ssize_t n = ::read(child.fd, buffer, sizeof(buffer));
      if (n > 0) {
        if (child.message.size() < kMaxMessageBytes) child.message.append(buffer, n);
      } else if (n == 0 || errno != EINTR) {
        at_end = true;  // end of file: the child has exited (or is exiting)
      }
    }
    if (at_end) {
      ended.push_back(Reap(&child));
    } else {
      still_running.push_back(std::move(child));
    }
  }
  children_ = std::move(still_running);
  return ended;
}

void WorkerPool::SignalAll(int signal) {
  for (const Child& child : children_) ::kill(child.pid, signal);
}

}  // namespace teleop::app
