// Obstacles from a topic, beside the scenario's: geometry_msgs/PolygonStamped
// whose points are the circles, x and y the centre (m, the motion-capture
// frame) and z the radius (m). Each message replaces the previous topic set;
// an empty polygon clears it. Points with a non-finite value or a radius ≤ 0
// are dropped with a warning. `rostopic pub` can send one, no custom message needed.
#pragma once

#include <string>
#include <vector>

#include <geometry_msgs/PolygonStamped.h>
#include <ros/ros.h>

#include "conav/rt/obstacle_board.hpp"

namespace conav::ros {

/// The circles a PolygonStamped encodes; `dropped` counts the unusable points.
std::vector<core::Circle> circlesFromPolygon(const geometry_msgs::PolygonStamped& msg, std::size_t* dropped = nullptr);

class RosObstacleSubscriber {
 public:
  RosObstacleSubscriber(::ros::NodeHandle& nh, const std::string& topic, rt::ObstacleBoard& board);

 private:
  void onObstacles(const geometry_msgs::PolygonStamped::ConstPtr& msg);
  rt::ObstacleBoard& board_;
  std::string topic_;
  ::ros::Subscriber sub_;
};

}  // namespace conav::ros
