// A bounded wait-free single-producer single-consumer queue: the force loop
// pushes its log records, the log writer thread pops them. push() never
// blocks or allocates; when the queue is full the record is dropped and counted.
#pragma once

#include <atomic>
#include <cstddef>
#include <vector>

namespace conav::rt {

template <typename T>
class SpscQueue {
 public:
  /// Room for `capacity` elements (rounded up to a power of two); allocates here only.
  explicit SpscQueue(std::size_t capacity) {
    std::size_t n = 2;
    while (n < capacity + 1) n <<= 1;
    slots_.resize(n);
    mask_ = n - 1;
  }

  /// Producer: false (and nothing stored) when full.
  bool push(const T& value) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = (head + 1) & mask_;
    if (next == tail_.load(std::memory_order_acquire)) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[head] = value;
    head_.store(next, std::memory_order_release);
    return true;
  }

  /// Consumer: false when empty.
  bool pop(T& out) {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = slots_[tail];
    tail_.store((tail + 1) & mask_, std::memory_order_release);
    return true;
  }

  std::size_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::vector<T> slots_;
  std::size_t mask_ = 1;
  std::atomic<std::size_t> head_{0};
  std::atomic<std::size_t> tail_{0};
  std::atomic<std::size_t> dropped_{0};
};

}  // namespace conav::rt
