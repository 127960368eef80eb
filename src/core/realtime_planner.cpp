#include "conav/core/realtime_planner.hpp"

#include <chrono>

#include "conav/core/obstacles.hpp"
#include "conav/core/random.hpp"

namespace conav::core {

RealtimePlanner::RealtimePlanner(LocalPlanner& planner, const Params& params, std::vector<Circle> obstacles,
                                 RealtimePlannerOptions options)
    : planner_(planner),
      clock_(options.clock != nullptr ? *options.clock : steadyClock()),
      params_(params),
      options_(options),
      obstacles_(obstacles) {}

RealtimePlanner::~RealtimePlanner() { stop(); }

void RealtimePlanner::start() {
  if (running_.exchange(true)) return;
  stop_.store(false);
  clock_.enter();
  thread_ = std::thread([this] {
    loop();
    clock_.leave();
  });
}

void RealtimePlanner::stop() {
  stop_.store(true);
  clock_.cancel();
  if (thread_.joinable()) thread_.join();
  running_.store(false);
}

void RealtimePlanner::publishState(const Pose2& pose, const PoseRate& velocity) {
  State& s = state_.back();
  s.pose = pose;
  s.velocity = velocity;
  s.sequence = ++state_sequence_;
  state_.publish();
}

const PlanResult* RealtimePlanner::takeNewest() { return result_.update() ? &result_.front() : nullptr; }

void RealtimePlanner::setObstacles(const std::vector<Circle>& obstacles) {
  obstacles_.back() = obstacles;
  obstacles_.publish();
}

void RealtimePlanner::loop() {
  std::vector<Circle> active;
  std::vector<Pose2> warm;  // planner.warm_start: this thread's newest path (the force loop's P is not shared)
  const bool warm_start = params_.planner.warm_start == Switch::On;
  std::uint64_t last_sequence = 0;
  auto last_start = clock_.now() - std::chrono::hours(1);
  while (!stop_.load(std::memory_order_relaxed)) {
    state_.update();
    obstacles_.update();
    const State& s = state_.front();
    const auto now = clock_.now();
    if (s.sequence == 0 || s.sequence == last_sequence || seconds(now - last_start) < options_.min_period_s) {
      clock_.sleepUntil(now + std::chrono::microseconds(100), &stop_);
      continue;
    }
    last_sequence = s.sequence;
    last_start = now;
    selectActive(s.pose.position(), Span<Circle>(obstacles_.front()), params_.guidance.detection_radius, active);
    PlanBudget budget;
    budget.iterations = 1 << 30;
    budget.seconds = options_.budget_s;
    budget.seed = mixSeed(options_.seed ^ mixSeed(plans_.load(std::memory_order_relaxed)));
    PlanRequest request{s.pose, s.velocity, Span<Circle>(active)};
    if (warm_start) request.warm_start = warm;
    result_.back() = planner_.plan(request, budget);
    if (warm_start) {  // the newest path found; none after a plan that found none (the scene moved on)
      if (result_.back().found()) warm = result_.back().path.poses();
      else warm.clear();
    }
    result_.publish();
    plans_.fetch_add(1, std::memory_order_relaxed);
  }
}

}  // namespace conav::core
