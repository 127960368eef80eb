#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "conav/core/local_planner.hpp"
#include "conav/core/obstacles.hpp"

using namespace conav::core;

TEST(DirectRolloutPlanner, StraightAheadIsFound) {
  Params params;
  DirectRolloutPlanner planner(params);
  const PlanResult r = planner.plan({{0, 0, 0}, {1, 0, 0}, {}}, {});
  ASSERT_TRUE(r.found());
  EXPECT_NEAR(r.path.back().x, 1.0, params.planner.goal_tolerance);
  EXPECT_NEAR(r.path.length(), 1.0, 0.06);
}

TEST(DirectRolloutPlanner, BlockedLineGivesNoPath) {
  Params params;
  DirectRolloutPlanner planner(params);
  // Obstacle between q_r and q_g = (1, 0): the direct rollout meets it; the goal itself is clear.
  const std::vector<Circle> obstacles{{Vec2(0.5, 0.0), 0.1}};
  const PlanResult r = planner.plan({{0, 0, 0}, {1.2, 0, 0}, obstacles}, {});
  EXPECT_EQ(r.status, PlanStatus::NoPath);
  EXPECT_TRUE(r.path.empty());
}

TEST(PreparePlan, RejectsBadInput) {
  Params params;
  PlanResult r;
  EXPECT_FALSE(preparePlan(params, {{NAN, 0, 0}, {1, 0, 0}, {}}, r));
  EXPECT_EQ(r.status, PlanStatus::InvalidInput);
  const std::vector<Circle> around{{Vec2(0.1, 0.0), 0.1}};
  EXPECT_FALSE(preparePlan(params, {{0, 0, 0}, {1, 0, 0}, around}, r));
  EXPECT_EQ(r.status, PlanStatus::StartInCollision);
  const std::vector<Circle> wall{{Vec2(3.0, 0.0), 2.0}};  // q_g stays inside up to max_t_ahead
  EXPECT_FALSE(preparePlan(params, {{0.5, 0, 0}, {1, 0, 0}, wall}, r));
  EXPECT_EQ(r.status, PlanStatus::GoalBlocked);
}
