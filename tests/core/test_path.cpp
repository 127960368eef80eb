#include <gtest/gtest.h>

#include "conav/core/path.hpp"

using namespace conav::core;

TEST(Path, ArcLengthAndProjection) {
  const Path p({{0, 0, 0}, {1, 0, 0}, {1, 1, kPi / 2}});
  EXPECT_DOUBLE_EQ(p.length(), 2.0);
  EXPECT_DOUBLE_EQ(p.arcLength(1), 1.0);
  const PathProjection pr = projectOntoPath(p, Vec2(0.5, -0.3));
  ASSERT_TRUE(pr.valid);
  EXPECT_NEAR(pr.distance, 0.3, 1e-12);
  EXPECT_NEAR(pr.point.x(), 0.5, 1e-12);
  EXPECT_NEAR(pr.toward.y(), 1.0, 1e-12);  // u_o from the robot toward the path
  EXPECT_NEAR(pr.arc, 0.5, 1e-12);
  EXPECT_NEAR(remainingLength(p, pr), 1.5, 1e-12);
  const PathProjection second = projectOntoPath(p, Vec2(1.2, 0.6));
  EXPECT_EQ(second.segment, 1u);
  EXPECT_NEAR(second.distance, 0.2, 1e-12);
  EXPECT_NEAR(second.toward.x(), -1.0, 1e-12);
}

TEST(Path, EmptyAndSinglePoint) {
  Path p;
  EXPECT_FALSE(projectOntoPath(p, Vec2(0, 0)).valid);
  p.push_back({1, 1, 0});
  const PathProjection pr = projectOntoPath(p, Vec2(1, 0));
  EXPECT_TRUE(pr.valid);
  EXPECT_NEAR(pr.distance, 1.0, 1e-12);
}

TEST(Path, AssignReusesCapacity) {
  Path p;
  p.reserve(100);
  const std::vector<Pose2> poses(50, Pose2{});
  p.assign(poses);
  const auto* before = p.poses().data();
  p.assign(poses);
  EXPECT_EQ(before, p.poses().data());
}
