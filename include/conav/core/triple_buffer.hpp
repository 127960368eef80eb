// A wait-free single-producer single-consumer triple buffer: the writer always
// has a slot to fill, the reader always has the newest complete value, and
// neither ever waits on the other. The hand-over between the real-time planner
// thread and the force loop.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

namespace conav::core {

template <typename T>
class TripleBuffer {
 public:
  TripleBuffer() = default;
  explicit TripleBuffer(const T& initial) : slots_{initial, initial, initial} {}

  /// Before either side runs: prepares every slot (e.g. reserves a vector's
  /// capacity, so that filling back() never allocates).
  template <typename F>
  void forEachSlot(F&& f) {
    for (T& slot : slots_) f(slot);
  }

  /// Writer side: the slot to fill; then publish().
  T& back() { return slots_[back_]; }
  /// Writer side: makes back() the newest value (the old middle becomes back()).
  void publish() {
    const std::uint8_t prev = state_.exchange(static_cast<std::uint8_t>(back_ | kFresh), std::memory_order_acq_rel);
    back_ = prev & kIndex;
  }

  /// Reader side: takes the newest published value if there is one. Returns
  /// true when front() changed since the last call.
  bool update() {
    if ((state_.load(std::memory_order_relaxed) & kFresh) == 0) return false;
    const std::uint8_t prev = state_.exchange(front_, std::memory_order_acq_rel);
    front_ = prev & kIndex;
    return true;
  }
  /// Reader side: the value taken by the last update() (initial value before).
  const T& front() const { return slots_[front_]; }
  T& front() { return slots_[front_]; }

 private:
  static constexpr std::uint8_t kIndex = 3;
  static constexpr std::uint8_t kFresh = 4;
  std::array<T, 3> slots_{};
  std::uint8_t back_ = 0;                 // writer's own
  std::uint8_t front_ = 1;                // reader's own
  std::atomic<std::uint8_t> state_{2};    // middle index | fresh flag
};

}  // namespace conav::core
