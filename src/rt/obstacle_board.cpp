#include "conav/rt/obstacle_board.hpp"

namespace conav::rt {

ObstacleBoard::ObstacleBoard(std::vector<core::Circle> fixed)
    : fixed_(std::move(fixed)), buffer_(fixed_), latest_(fixed_) {}

void ObstacleBoard::setDynamic(const std::vector<core::Circle>& dynamic) {
  std::lock_guard<std::mutex> lock(update_mutex_);
  latest_ = fixed_;
  latest_.insert(latest_.end(), dynamic.begin(), dynamic.end());
  buffer_.back() = latest_;
  buffer_.publish();
  if (planner_ != nullptr) planner_->setObstacles(latest_);
  updates_.fetch_add(1, std::memory_order_relaxed);
}

void ObstacleBoard::attach(core::RealtimePlanner* planner) {
  std::lock_guard<std::mutex> lock(update_mutex_);
  planner_ = planner;
  if (planner_ != nullptr) planner_->setObstacles(latest_);
}

bool ObstacleBoard::refresh() { return buffer_.update(); }

}  // namespace conav::rt
