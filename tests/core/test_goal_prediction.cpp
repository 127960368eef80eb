#include <gtest/gtest.h>

#include <vector>

#include "conav/core/goal_prediction.hpp"
#include "conav/core/obstacles.hpp"

using namespace conav::core;

TEST(GoalPrediction, Eq4ByHand) {
  const Pose2 g = predictGoal({1.0, 2.0, 0.5}, {0.8, -0.6, 0.2}, 1.5);
  EXPECT_NEAR(g.x, 1.0 + 1.2, 1e-12);
  EXPECT_NEAR(g.y, 2.0 - 0.9, 1e-12);
  EXPECT_NEAR(g.theta, 0.8, 1e-12);
}

TEST(GoalPrediction, ExtendedUntilOutsideObstacle) {
  // Driving +x at 1 m/s; t_ahead = 1 puts q_g at x = 1, inside a circle at x = 1.25, r = 0.3
  // grown by 0.2, which spans x ∈ [0.75, 1.75]. Δ = 0.1 → first free at x = 1.8 (8 extensions).
  const std::vector<Circle> obstacles{{Vec2(1.25, 0.0), 0.3}};
  const GoalPrediction g = extendGoal({0, 0, 0}, {1, 0, 0}, 1.0, obstacles, 0.2, 0.1, 4.0);
  EXPECT_TRUE(g.free);
  EXPECT_EQ(g.extensions, 8);
  EXPECT_NEAR(g.t_ahead, 1.8, 1e-12);
  EXPECT_NEAR(g.goal.x, 1.8, 1e-12);
  EXPECT_NEAR(g.predicted.x, 1.0, 1e-12);
  EXPECT_FALSE(insideAny(g.goal.position(), obstacles, 0.2));
}

TEST(GoalPrediction, GivesUpAtMaxLookAhead) {
  const std::vector<Circle> wall{{Vec2(2.0, 0.0), 2.0}};
  const GoalPrediction g = extendGoal({0, 0, 0}, {1, 0, 0}, 1.0, wall, 0.2, 0.1, 2.0);
  EXPECT_FALSE(g.free);
  EXPECT_LE(g.t_ahead, 2.0 + 1e-12);
}

TEST(GoalPrediction, FreeGoalIsNotExtended) {
  const GoalPrediction g = extendGoal({0, 0, 0}, {1, 0, 0}, 1.0, {}, 0.2, 0.1, 4.0);
  EXPECT_TRUE(g.free);
  EXPECT_EQ(g.extensions, 0);
}

TEST(SearchArea, Algorithm1Lines6And7) {
  const SearchArea a = searchArea({1.0, 2.0, 0.3}, {-0.5, 3.0, 1.0}, 0.4, 0.7);
  EXPECT_DOUBLE_EQ(a.xmin, -0.9);
  EXPECT_DOUBLE_EQ(a.xmax, 1.4);
  EXPECT_DOUBLE_EQ(a.ymin, 1.6);
  EXPECT_DOUBLE_EQ(a.ymax, 3.4);
  EXPECT_DOUBLE_EQ(a.theta_min, 0.3 - 0.7);
  EXPECT_DOUBLE_EQ(a.theta_max, 0.3 + 0.7);
  EXPECT_TRUE(a.containsPosition(Vec2(0.0, 2.5)));
  EXPECT_FALSE(a.containsPosition(Vec2(2.0, 2.5)));
}

TEST(ActiveObstacles, WithinDetectionRadiusOfTheEdge) {
  const std::vector<Circle> all{{Vec2(2.0, 0.0), 0.5}, {Vec2(3.0, 0.0), 0.5}, {Vec2(0.0, -1.0), 0.2}};
  std::vector<Circle> active;
  EXPECT_EQ(selectActive(Vec2(0, 0), all, 1.5, active), 2u);  // edges at 1.5 (in), 2.5 (out), 0.8 (in)
  EXPECT_DOUBLE_EQ(active[0].center.x(), 2.0);
  EXPECT_DOUBLE_EQ(active[1].center.y(), -1.0);
  const NearestObstacle n = nearestObstacle(Vec2(0, 0), active);
  EXPECT_EQ(n.index, 1);
  EXPECT_NEAR(n.distance, 0.8, 1e-12);
  EXPECT_NEAR(n.away.y(), 1.0, 1e-12);  // u_c points from the obstacle's centre to the robot
}

TEST(SearchArea, CoverHoldsAWayAroundEveryObstacleItMeets) {
  // q_r (-2, 0) to q_g (2, 0) with ε = 1: the box spans y ∈ [-1, 1]; a 1 m disc at the origin, grown by
  // λ_sf_obs 0.2, needs y up to ±1.2 and the robot's 2R = 0.18 beside it.
  const SearchArea box = searchArea({-2, 0, 0}, {2, 0, 0}, 1.0, 1.0);
  const std::vector<Circle> obstacles{{Vec2(0, 0), 1.0}, {Vec2(0, 5), 0.3}};
  const SearchArea cover = coverObstacles(box, obstacles, 0.2, 0.18);
  EXPECT_NEAR(cover.ymax, 1.38, 1e-12);
  EXPECT_NEAR(cover.ymin, -1.38, 1e-12);
  EXPECT_DOUBLE_EQ(cover.xmin, box.xmin);  // already wide enough along x
  EXPECT_DOUBLE_EQ(cover.theta_max, box.theta_max);
  // The far obstacle does not meet the box and does not grow it.
  EXPECT_LT(cover.ymax, 4.0);
  const SearchArea none = coverObstacles(box, {}, 0.2, 0.18);
  EXPECT_DOUBLE_EQ(none.ymax, box.ymax);
}
