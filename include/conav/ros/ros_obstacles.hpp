// Obstacles from a topic, beside the scenario's: geometry_msgs/PolygonStamped
// whose points are the circles, x and y the centre (m, the motion-capture
// frame) and z the radius (m). Each message replaces the previous topic set;
// an empty polygon clears it. Points with a non-finite value or a radius ≤ 0
// are dropped with a warning. `rostopic pub` can send one, no custom message needed.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include <geometry_msgs/PolygonStamped.h>
#include <ros/ros.h>

#include "conav/rt/obstacle_board.hpp"
#include "conav/rt/publisher_gate.hpp"

namespace conav::ros {

/// The circles a PolygonStamped encodes; `dropped` counts the unusable points.
std::vector<core::Circle> circlesFromPolygon(const geometry_msgs::PolygonStamped& msg, std::size_t* dropped = nullptr);

/// Takes obstacle sets from one publisher only (`publisher`, or the first one seen):
/// a message from another is refused, counted and reported on stderr.
class RosObstacleSubscriber {
 public:
  RosObstacleSubscriber(::ros::NodeHandle& nh, const std::string& topic, rt::ObstacleBoard& board,
                        const std::string& publisher = "");
  std::size_t refused() const { return refused_.load(std::memory_order_relaxed); }

 private:
  void onObstacles(const ::ros::MessageEvent<const geometry_msgs::PolygonStamped>& event);
  rt::ObstacleBoard& board_;
  std::string topic_;
  rt::PublisherGate gate_;
  std::atomic<std::size_t> refused_{0};
  ::ros::Subscriber sub_;
};

}  // namespace conav::ros
