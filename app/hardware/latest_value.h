#pragma once
/// LatestValue<T>: hands the newest complete value of a trivially copyable T from one producer
/// thread to one consumer thread, e.g. from the 1 kHz OpenHaptics servo thread to the pipeline
/// thread and back.
///
/// Contract
/// - One thread publishes, one thread reads (they may be the same thread). Handing either role to
///   another thread needs a happens-before between the two (a join, a mutex), like any object.
/// - Read() gives the newest value published before it, copied whole: never a mix of two values,
///   and never a value older than one it already returned. Values published between two reads
///   are skipped; only the newest counts.
/// - Publish() and Read() are wait-free, lock-free (one atomic byte exchange each), noexcept and
///   allocation-free: the storage lives inside the object. Both are RT-safe.
///
/// How: a triple buffer. The producer owns one slot, the consumer another, and the third sits in
/// the middle with a "fresh" bit. Publish writes the producer's slot and swaps it into the middle;
/// Read swaps the middle out only when it is fresh. Each slot has exactly one owner at a time, so
/// the copies themselves are plain (no torn read is possible, no retry loop as in a seqlock, and
/// the C++ memory model is satisfied without copying T through atomics).

#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace teleop::app {

template <typename T>
class LatestValue {
  static_assert(std::is_trivially_copyable_v<T>, "LatestValue<T> needs a trivially copyable T");
  static_assert(std::atomic<std::uint8_t>::is_always_lock_free, "needs a lock-free atomic byte");

 public:
  LatestValue() = default;
  LatestValue(const LatestValue&) = delete;
  LatestValue& operator=(const LatestValue&) = delete;

  /// Producer: makes `value` the newest one. RT-safe.
  void Publish(const T& value) noexcept {
    slots_[back_] = value;
    // release: the slot's contents travel with it; acquire: the slot we get back is done with
    const std::uint8_t previous = middle_.exchange(back_ | kFresh, std::memory_order_acq_rel);
    back_ = previous & kIndexMask;
  }

  /// Consumer: copies the newest value into *out and returns true; returns false (and leaves *out
  /// alone) while nothing has been published yet. RT-safe.
  bool Read(T* out) noexcept {
    // only the producer can change the middle in between, and it always leaves it fresh
    if ((middle_.load(std::memory_order_relaxed) & kFresh) != 0) {
      const std::uint8_t previous = middle_.exchange(front_, std::memory_order_acq_rel);
      front_ = previous & kIndexMask;
      has_value_ = true;
    }
    if (!has_value_) return false;
    *out = slots_[front_];
    return true;
  }

 private:
  static constexpr std::uint8_t kFresh = 0x4;
  static constexpr std::uint8_t kIndexMask = 0x3;

  std::array<T, 3> slots_{};
  std::uint8_t back_{0};                             ///< the producer's slot
  alignas(64) std::atomic<std::uint8_t> middle_{1};  ///< the slot in between, and the fresh bit
  alignas(64) std::uint8_t front_{2};                ///< the consumer's slot
  bool has_value_{false};                            ///< consumer: a value was ever taken
};

}  // namespace teleop::app
