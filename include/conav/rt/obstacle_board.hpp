// The obstacle set of a hardware run: the scenario's obstacles (the paper
// projected them on the floor) plus, optionally, the newest set received on a
// topic. The force loop reads it wait-free; updates come from one other thread
// at a time (a ROS callback) and are forwarded to the real-time planner.
#pragma once

#include <atomic>
#include <mutex>
#include <vector>

#include "conav/core/geometry.hpp"
#include "conav/core/realtime_planner.hpp"
#include "conav/core/triple_buffer.hpp"

namespace conav::rt {

class ObstacleBoard {
 public:
  explicit ObstacleBoard(std::vector<core::Circle> fixed);

  /// Update side (any thread; serialised here): replaces the topic obstacles. Allocates.
  void setDynamic(const std::vector<core::Circle>& dynamic);
  /// Update side: forwards this and every later update to `planner` (nullptr: stop forwarding).
  void attach(core::RealtimePlanner* planner);

  /// Loop side (one thread): takes the newest set; true when it changed.
  bool refresh();
  /// Loop side: fixed ∪ newest dynamic, as of the last refresh().
  const std::vector<core::Circle>& current() const { return buffer_.front(); }

  const std::vector<core::Circle>& fixed() const { return fixed_; }
  std::uint64_t updates() const { return updates_.load(std::memory_order_relaxed); }

 private:
  const std::vector<core::Circle> fixed_;
  core::TripleBuffer<std::vector<core::Circle>> buffer_;
  std::mutex update_mutex_;                 // update side only; the loop never takes it
  std::vector<core::Circle> latest_;        // guarded by update_mutex_
  core::RealtimePlanner* planner_ = nullptr; // guarded by update_mutex_
  std::atomic<std::uint64_t> updates_{0};
};

}  // namespace conav::rt
