// The worker pool: each job in its own process, its exit code and message back to the caller, and
// a job that crashes ends only itself.
#include "app/study/worker_pool.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <map>

#include "tests/support/crash_with_signal.h"

namespace teleop::app {
namespace {

using std::chrono::milliseconds;

/// Waits for every job; returns their ends by job number.
std::map<std::size_t, JobEnd> WaitForAll(WorkerPool* pool) {
  std::map<std::size_t, JobEnd> ends;
  while (pool->running() > 0) {
    for (JobEnd& end : pool->Wait(milliseconds(1000))) ends[end.job] = std::move(end);
  }
  return ends;
}

TEST(WorkerPool, ReturnsEachJobsExitCodeAndMessage) {
  WorkerPool pool;
  pool.Start(7, [](std::string* message) {
    *message = "seven";
    return 1;
  });
  pool.Start(8, [](std::string*) { return 0; });
  EXPECT_EQ(pool.running(), 2u);
  const std::map<std::size_t, JobEnd> ends = WaitForAll(&pool);
  ASSERT_EQ(ends.size(), 2u);
  EXPECT_EQ(ends.at(7).exit_code, 1);
  EXPECT_EQ(ends.at(7).signal, 0);
  EXPECT_EQ(ends.at(7).message, "seven");
  EXPECT_EQ(ends.at(8).exit_code, 0);
  EXPECT_EQ(ends.at(8).message, "");
  EXPECT_GT(ends.at(8).wall_s, 0.0);
}

TEST(WorkerPool, AChildNamesItselfAWorker) {
  WorkerPool pool;
  pool.Start(1, [](std::string* message) {
    std::ifstream comm("/proc/self/comm");
    std::getline(comm, *message);
    return 0;
  });
  const std::map<std::size_t, JobEnd> ends = WaitForAll(&pool);
  ASSERT_EQ(ends.size(), 1u);
  EXPECT_EQ(ends.at(1).message, kWorkerProcessName);
}

TEST(WorkerPool, AJobThatCrashesEndsOnlyItself) {
  WorkerPool pool;
  pool.Start(0, [](std::string* message) -> int {
    *message = "about to crash";
    testing::CrashWithSigsegv();
    return 0;
  });
  pool.Start(1, [](std::string*) -> int { std::abort(); });
  pool.Start(2, [](std::string* message) {
    *message = "fine";
    return 0;
  });
  const std::map<std::size_t, JobEnd> ends = WaitForAll(&pool);
  ASSERT_EQ(ends.size(), 3u);
  EXPECT_EQ(ends.at(0).signal, SIGSEGV);
  EXPECT_EQ(ends.at(0).message, "");  // a message is sent when the job returns, and it never did
  EXPECT_EQ(DescribeAbnormalEnd(ends.at(0)), "crashed: killed by signal 11 (Segmentation fault)");
  EXPECT_EQ(ends.at(1).signal, SIGABRT);
  EXPECT_EQ(ends.at(2).exit_code, 0);
  EXPECT_EQ(ends.at(2).message, "fine");
}

TEST(WorkerPool, AnExceptionIsExit3WithItsMessage) {
  WorkerPool pool;
  pool.Start(0, [](std::string*) -> int { throw std::runtime_error("disk full"); });
  const std::map<std::size_t, JobEnd> ends = WaitForAll(&pool);
  EXPECT_EQ(ends.at(0).exit_code, 3);
  EXPECT_EQ(ends.at(0).message, "disk full");
}

TEST(WorkerPool, JobsRunAtTheSameTime) {
  // two jobs that each wait for the other's file: they finish only if both run at once
  const std::string dir = ::testing::TempDir();
  const std::string a = dir + "/pool_a_" + std::to_string(getpid());
  const std::string b = dir + "/pool_b_" + std::to_string(getpid());
  const auto job = [](const std::string& mine, const std::string& other) {
    return [mine, other](std::string*) {
      std::FILE* f = std::fopen(mine.c_str(), "w");
      if (f != nullptr) std::fclose(f);
      for (int i = 0; i < 2000; ++i) {
        if (access(other.c_str(), F_OK) == 0) return 0;
        usleep(5000);
      }
      return 4;  // the other never started
    };
  };
  WorkerPool pool;
  pool.Start(0, job(a, b));
  pool.Start(1, job(b, a));
  const std::map<std::size_t, JobEnd> ends = WaitForAll(&pool);
  EXPECT_EQ(ends.at(0).exit_code, 0);
  EXPECT_EQ(ends.at(1).exit_code, 0);
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(WorkerPool, ALongMessageIsCutAt16KiB) {
  WorkerPool pool;
  pool.Start(0, [](std::string* message) {
    *message = std::string(100000, 'x');
    return 2;
  });
  const std::map<std::size_t, JobEnd> ends = WaitForAll(&pool);
  EXPECT_EQ(ends.at(0).exit_code, 2);
  EXPECT_EQ(ends.at(0).message.size(), 16u * 1024u);
}

TEST(WorkerPool, WaitReturnsNothingWhenNoJobEndsInTime) {
  WorkerPool pool;
  pool.Start(0, [](std::string*) {
    usleep(300000);
    return 0;
  });
  EXPECT_TRUE(pool.Wait(milliseconds(10)).empty());
  EXPECT_EQ(pool.running(), 1u);
  EXPECT_EQ(WaitForAll(&pool).at(0).exit_code, 0);
}

}  // namespace
}  // namespace teleop::app
