#include "conav/ros/ros_obstacles.hpp"

#include <cmath>

#include "conav/core/log.hpp"

namespace conav::ros {

std::vector<core::Circle> circlesFromPolygon(const geometry_msgs::PolygonStamped& msg, std::size_t* dropped) {
  std::vector<core::Circle> out;
  out.reserve(msg.polygon.points.size());
  std::size_t bad = 0;
  for (const auto& p : msg.polygon.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || !(p.z > 0.0f)) {
      ++bad;
      continue;
    }
    core::Circle c;
    c.center = core::Vec2(static_cast<double>(p.x), static_cast<double>(p.y));
    c.radius = static_cast<double>(p.z);
    out.push_back(c);
  }
  if (dropped != nullptr) *dropped = bad;
  return out;
}

RosObstacleSubscriber::RosObstacleSubscriber(::ros::NodeHandle& nh, const std::string& topic, rt::ObstacleBoard& board,
                                             const std::string& publisher)
    : board_(board), topic_(topic), gate_(publisher, 0.0) {
  sub_ = nh.subscribe(topic_, 1, &RosObstacleSubscriber::onObstacles, this);
}

void RosObstacleSubscriber::onObstacles(const ::ros::MessageEvent<const geometry_msgs::PolygonStamped>& event) {
  const geometry_msgs::PolygonStamped::ConstPtr& msg = event.getMessage();
  char why[256] = {};
  if (gate_.admit(event.getPublisherName(), rt::Clock::now(), why, sizeof why) != rt::PublisherGate::Verdict::Admit) {
    if (refused_.fetch_add(1, std::memory_order_relaxed) == 0)
      log::warning("conav-ros", log::format("obstacles '%s': refused: %s", topic_.c_str(), why));
    return;
  }
  std::size_t dropped = 0;
  const std::vector<core::Circle> circles = circlesFromPolygon(*msg, &dropped);
  if (dropped > 0)
    log::warning("conav-ros", log::format("obstacles '%s': dropped %zu point(s) with a non-finite value or radius <= 0",
                                          topic_.c_str(), dropped));
  board_.setDynamic(circles);
}

}  // namespace conav::ros
