// LatestValue: the newest value, whole, from one thread to another.
#include "app/hardware/latest_value.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <thread>

#include "tests/support/allocation_counter.h"

namespace teleop::app {
namespace {

struct Pair {
  int a;
  double b;
};

TEST(LatestValueTest, NothingBeforeTheFirstPublish) {
  LatestValue<Pair> value;
  Pair out{7, 7.5};
  EXPECT_FALSE(value.Read(&out));
  EXPECT_EQ(out.a, 7);  // untouched
  EXPECT_EQ(out.b, 7.5);
}

TEST(LatestValueTest, TheNewestValueWinsAndStaysUntilReplaced) {
  LatestValue<Pair> value;
  value.Publish({1, 0.5});
  Pair out{};
  ASSERT_TRUE(value.Read(&out));
  EXPECT_EQ(out.a, 1);
  EXPECT_EQ(out.b, 0.5);
  // several publishes between two reads: only the last counts
  value.Publish({2, 1.5});
  value.Publish({3, 2.5});
  value.Publish({4, 3.5});
  ASSERT_TRUE(value.Read(&out));
  EXPECT_EQ(out.a, 4);
  EXPECT_EQ(out.b, 3.5);
  // no publish since: the same value again
  ASSERT_TRUE(value.Read(&out));
  EXPECT_EQ(out.a, 4);
  // one more, after reads, on every slot rotation
  for (int k = 5; k < 20; ++k) {
    value.Publish({k, 0.0});
    ASSERT_TRUE(value.Read(&out));
    EXPECT_EQ(out.a, k);
  }
}

TEST(LatestValueTest, PublishAndReadAllocateNothing) {
  LatestValue<Pair> value;
  Pair out{};
  testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    value.Publish({k, 0.0});
    if (k % 3 == 0) value.Read(&out);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(out.a, 999);
}

// 256 bytes: a copy takes long enough that a broken hand-over would be caught mid-way
struct Wide {
  std::array<std::uint64_t, 32> fields;
};

TEST(LatestValueTest, TwoThreadsNeverSeeAMixOrAStepBack) {
  LatestValue<Wide> value;
  std::atomic<bool> stop{false};
  std::atomic<std::uint64_t> published{0};
  std::thread writer([&] {
    Wide w;
    for (std::uint64_t n = 1; !stop.load(std::memory_order_relaxed); ++n) {
      w.fields.fill(n);
      value.Publish(w);
      published.store(n, std::memory_order_relaxed);
    }
  });

  // the reader checks every value it gets for 0.2 s, and on until it has seen the writer move
  // 100 times (a loaded machine may run the two threads side by side only now and then)
  long mixed = 0, backwards = 0, changes = 0;
  std::uint64_t last = 0;
  const auto start = std::chrono::steady_clock::now();
  const auto enough = start + std::chrono::milliseconds(200);
  const auto give_up = start + std::chrono::seconds(5);
  Wide w;
  for (auto now = start; now < give_up && (now < enough || changes < 100);
       now = std::chrono::steady_clock::now()) {
    if (!value.Read(&w)) continue;
    for (std::uint64_t f : w.fields) mixed += f != w.fields[0] ? 1 : 0;
    if (w.fields[0] < last) ++backwards;
    if (w.fields[0] != last) ++changes;
    last = w.fields[0];
  }
  stop = true;
  writer.join();

  EXPECT_EQ(mixed, 0);
  EXPECT_EQ(backwards, 0);
  // the test saw the writer make progress under it (else it proved nothing)
  EXPECT_GE(changes, 100);
  // after the writer is done, the very last value is the one read
  ASSERT_TRUE(value.Read(&w));
  EXPECT_EQ(w.fields[0], published.load());
  EXPECT_EQ(w.fields[31], published.load());
}

}  // namespace
}  // namespace teleop::app
