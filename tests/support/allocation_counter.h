#pragma once
/// Counts global operator new calls in a test binary that links allocation_counter.cc, so a test
/// can prove that a real-time call allocates nothing:
///   AllocationCounter counter;  f();  EXPECT_EQ(counter.count(), 0);

#include <cstddef>

namespace teleop::testing {

/// Total number of operator new calls in this process so far.
std::size_t GlobalAllocationCount();

class AllocationCounter {
 public:
  AllocationCounter() : start_(GlobalAllocationCount()) {}
  /// Allocations since construction.
  std::size_t count() const { return GlobalAllocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace teleop::testing
