#include "conav/ros/ros_obstacles.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace conav::ros;

namespace {
geometry_msgs::Point32 point(float x, float y, float z) {
  geometry_msgs::Point32 p;
  p.x = x;
  p.y = y;
  p.z = z;
  return p;
}
}  // namespace

TEST(RosObstacles, PolygonPointsAreCirclesWithTheRadiusInZ) {
  geometry_msgs::PolygonStamped msg;
  msg.polygon.points = {point(1.0f, 2.0f, 0.3f), point(-0.5f, 0.25f, 0.1f)};
  std::size_t dropped = 99;
  const auto circles = circlesFromPolygon(msg, &dropped);
  ASSERT_EQ(circles.size(), 2u);
  EXPECT_EQ(dropped, 0u);
  EXPECT_FLOAT_EQ(static_cast<float>(circles[0].center.x()), 1.0f);
  EXPECT_FLOAT_EQ(static_cast<float>(circles[0].center.y()), 2.0f);
  EXPECT_FLOAT_EQ(static_cast<float>(circles[0].radius), 0.3f);
  EXPECT_FLOAT_EQ(static_cast<float>(circles[1].center.x()), -0.5f);
}

TEST(RosObstacles, UnusablePointsAreDroppedAndCounted) {
  geometry_msgs::PolygonStamped msg;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  msg.polygon.points = {point(nan, 0, 0.2f), point(0, 0, 0.0f), point(0, 0, -1.0f), point(0, 1, 0.2f)};
  std::size_t dropped = 0;
  const auto circles = circlesFromPolygon(msg, &dropped);
  ASSERT_EQ(circles.size(), 1u);
  EXPECT_EQ(dropped, 3u);
  EXPECT_TRUE(circlesFromPolygon(geometry_msgs::PolygonStamped{}).empty());  // empty: clears the topic set
}
