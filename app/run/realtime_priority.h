#pragma once
/// RealtimePriority: while alive, the calling thread runs under SCHED_FIFO (POSIX real-time
/// scheduling, sched(7)), so a paced loop wakes on time even when every core is busy: under the
/// default scheduler a waking thread may wait out other threads' time slices, several
/// milliseconds on a loaded 2-core machine, which a 1 kHz loop counts as overruns. The thread's
/// previous policy comes back on destruction (a child process started later, gnuplot say, must
/// not inherit it).
///
/// Raising needs CAP_SYS_NICE (root) or an RLIMIT_RTPRIO grant (e.g. /etc/security/limits.conf:
/// `@realtime - rtprio 20`); without it the thread stays as it was and raised() says so. A loop
/// stuck at 100 % CPU cannot lock the machine up: the kernel's RT throttling
/// (/proc/sys/kernel/sched_rt_runtime_us) leaves the other threads 5 % of each second.

#include <pthread.h>

namespace teleop::app {

class RealtimePriority {
 public:
  /// `priority`: the SCHED_FIFO priority, 1–99 (low values suffice: no other RT work runs).
  explicit RealtimePriority(int priority = 20);
  ~RealtimePriority();
  RealtimePriority(const RealtimePriority&) = delete;
  RealtimePriority& operator=(const RealtimePriority&) = delete;

  bool raised() const { return raised_; }

 private:
  pthread_t thread_;
  int old_policy_{SCHED_OTHER};
  sched_param old_param_{};
  bool raised_{false};
};

}  // namespace teleop::app
