// The real-time schedule of Algorithm 1: a planner thread that replans
// continuously from the newest robot state with a wall-clock budget and hands
// the newest path to the force loop through wait-free triple buffers. The force
// loop never waits on the planner: publishState() and takeNewest() do no
// locking, no allocation and no system calls. The thread paces itself on an
// injectable clock (core::Clock), so that a test drives it on a manual clock.
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#include "conav/core/clock.hpp"
#include "conav/core/local_planner.hpp"
#include "conav/core/triple_buffer.hpp"

namespace conav::core {

struct RealtimePlannerOptions {
  double budget_s = 0.005;     ///< wall-clock budget of one replan
  double min_period_s = 0.0;   ///< at least this long between replan starts (0: back to back)
  std::uint64_t seed = 1;      ///< plan i uses mixSeed(seed ^ mixSeed(i))
  Clock* clock = nullptr;      ///< what min_period_s and the idle wait count on (nullptr: the steady clock)
};

class RealtimePlanner {
 public:
  /// `planner` is used from the planner thread only and must outlive this object.
  RealtimePlanner(LocalPlanner& planner, const Params& params, std::vector<Circle> obstacles,
                  RealtimePlannerOptions options = {});
  ~RealtimePlanner();
  RealtimePlanner(const RealtimePlanner&) = delete;
  RealtimePlanner& operator=(const RealtimePlanner&) = delete;

  void start();
  /// Stops the thread after its current plan (at most one budget).
  void stop();
  bool running() const { return running_.load(std::memory_order_relaxed); }

  // ---- force-loop side (one thread), wait-free ---------------------------------
  /// The newest robot state; the planner picks it up at its next replan.
  void publishState(const Pose2& pose, const PoseRate& velocity);
  /// The newest finished plan if one arrived since the last call, else nullptr.
  /// The pointer stays valid until the next call.
  const PlanResult* takeNewest();

  // ---- obstacle side (one thread, e.g. a ROS callback) ------------------------
  /// Replaces the obstacle set used by the next replans (allocates; not for the force loop).
  void setObstacles(const std::vector<Circle>& obstacles);

  /// Plans finished so far (any status).
  std::uint64_t plansCompleted() const { return plans_.load(std::memory_order_relaxed); }

 private:
  struct State {
    Pose2 pose;
    PoseRate velocity;
    std::uint64_t sequence = 0;  ///< 0: nothing published yet
  };
  void loop();

  LocalPlanner& planner_;
  Clock& clock_;
  Params params_;
  RealtimePlannerOptions options_;
  TripleBuffer<State> state_;
  TripleBuffer<std::vector<Circle>> obstacles_;
  TripleBuffer<PlanResult> result_;
  std::uint64_t state_sequence_ = 0;  // force-loop side
  std::atomic<bool> running_{false};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> plans_{0};
  std::thread thread_;
};

}  // namespace conav::core
