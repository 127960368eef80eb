#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "conav/core/nh_rrt_star.hpp"
#include "conav/core/obstacles.hpp"
#include "conav/core/random.hpp"

using namespace conav::core;

namespace {

struct Problem {
  PlanRequest request;
  std::vector<Circle> obstacles;
};

// Paper-protocol-like local problems: 5 random circles in a 5 m arena, the robot
// somewhere outside λ_sf_obs, moving at 1 m/s.
std::vector<Problem> problems(int n, std::uint64_t seed, const Params& params) {
  Random rng(seed);
  std::vector<Problem> out;
  while (static_cast<int>(out.size()) < n) {
    Problem p;
    for (int i = 0; i < 5; ++i) p.obstacles.push_back({Vec2(rng.uniform(-2, 2), rng.uniform(-2, 2)), rng.uniform(0.2, 0.5)});
    const Pose2 pose{rng.uniform(-2.5, 2.5), rng.uniform(-2.5, 2.5), rng.uniform(-kPi, kPi)};
    if (insideAny(pose.position(), p.obstacles, params.planner.lambda_sf_obs + 0.05)) continue;
    p.request.pose = pose;
    p.request.velocity = unicycleRate(pose, {1.0, 0.0});
    out.push_back(std::move(p));
  }
  for (auto& p : out) p.request.obstacles = p.obstacles;
  return out;
}

PlanBudget budget(std::uint64_t seed) {
  PlanBudget b;
  b.iterations = 300;
  b.seed = seed;
  return b;
}

}  // namespace

TEST(NhRrtStar, EveryPathKeepsTheSafeDistance) {
  const Params params;
  NhRrtStarPlanner planner(params);
  int found = 0;
  for (const Problem& p : problems(200, 1, params)) {
    const PlanResult r = planner.plan(p.request, budget(7));
    if (!r.found()) continue;
    ++found;
    for (const Pose2& q : r.path.poses())
      for (const Circle& c : p.obstacles)
        ASSERT_GE(distanceToEdge(q.position(), c), params.planner.lambda_sf_obs - 1e-9);
    // The path starts at q_r and ends in the goal region.
    EXPECT_DOUBLE_EQ(r.path[0].x, p.request.pose.x);
    EXPECT_LE((r.path.back().position() - r.goal.goal.position()).norm(), params.planner.goal_tolerance + 1e-9);
  }
  EXPECT_GT(found, 150);
}

TEST(NhRrtStar, PathsAreDrivableRollouts) {
  const Params params;
  NhRrtStarPlanner planner(params);
  int checked = 0;
  for (const Problem& p : problems(60, 2, params)) {
    const PlanResult r = planner.plan(p.request, budget(3));
    if (!r.found()) continue;
    for (std::size_t i = 1; i < r.path.size(); ++i) {
      const Pose2 &a = r.path[i - 1], &b = r.path[i];
      const double ds = (b.position() - a.position()).norm();
      ASSERT_LE(ds, params.planner.rollout_step + 1e-9);
      if (ds < 1e-6) continue;
      // Heading continuity: every step moves along the mean heading (an arc, not a jump sideways)...
      const double motion = std::atan2(b.y - a.y, b.x - a.x);
      const double mean = a.theta + 0.5 * wrapAngle(b.theta - a.theta);
      EXPECT_LT(std::abs(wrapAngle(motion - mean)), 1e-6);
      // ...and turns no tighter than the curvature limit, except at a rewired joint (≤ connect tolerance).
      const double turn = std::abs(wrapAngle(b.theta - a.theta));
      EXPECT_LE(turn, params.planner.max_curvature * ds + 0.15 + 1e-9);
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(NhRrtStar, SameSeedSamePathBitForBit) {
  const Params params;
  const auto ps = problems(20, 3, params);
  for (const Problem& p : ps) {
    NhRrtStarPlanner a(params), b(params);
    const PlanResult ra = a.plan(p.request, budget(11)), rb = b.plan(p.request, budget(11));
    ASSERT_EQ(ra.status, rb.status);
    ASSERT_EQ(ra.path.size(), rb.path.size());
    for (std::size_t i = 0; i < ra.path.size(); ++i) {
      EXPECT_EQ(ra.path[i].x, rb.path[i].x);
      EXPECT_EQ(ra.path[i].theta, rb.path[i].theta);
    }
  }
}

TEST(NhRrtStar, FindsAWayAroundAnObstacleOnTheLine) {
  // Goal predicted inside the inflated obstacle → extended behind it; the path must go around.
  const Params params;
  NhRrtStarPlanner planner(params);
  const std::vector<Circle> obstacles{{Vec2(0.0, 0.05), 0.45}};
  const PlanResult r = planner.plan({{-1.3, 0.0, 0.0}, {1.0, 0.0, 0.0}, obstacles}, budget(1));
  ASSERT_TRUE(r.found()) << toString(r.status);
  EXPECT_GT(r.goal.extensions, 0);
  EXPECT_GT(r.goal.goal.x, 0.65);
  double max_offset = 0.0;
  for (const Pose2& q : r.path.poses()) max_offset = std::max(max_offset, std::abs(q.y - 0.05));
  EXPECT_GT(max_offset, 0.65);  // it left the line by more than the inflated radius
}

TEST(NhRrtStar, WalledInGivesNoPath) {
  // A ring of overlapping circles around the robot: q_g outside is unreachable.
  const Params params;
  std::vector<Circle> ring;
  for (int i = 0; i < 16; ++i) ring.push_back({Vec2(0.9 * std::cos(i * kPi / 8), 0.9 * std::sin(i * kPi / 8)), 0.25});
  NhRrtStarPlanner planner(params);
  const PlanResult r = planner.plan({{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, ring}, budget(5));
  EXPECT_EQ(r.status, PlanStatus::NoPath);
  EXPECT_TRUE(r.path.empty());
}

TEST(NhRrtStar, BadInputGivesADefinedResult) {
  Params params;
  NhRrtStarPlanner planner(params);
  EXPECT_EQ(planner.plan({{NAN, 0, 0}, {1, 0, 0}, {}}, budget(1)).status, PlanStatus::InvalidInput);
  EXPECT_EQ(planner.plan({{0, 0, 0}, {NAN, 0, 0}, {}}, budget(1)).status, PlanStatus::InvalidInput);
  const std::vector<Circle> close{{Vec2(0.3, 0.0), 0.2}};
  EXPECT_EQ(planner.plan({{0, 0, 0}, {1, 0, 0}, close}, budget(1)).status, PlanStatus::StartInCollision);
  // Zero obstacles: the direct rollout.
  const PlanResult free = planner.plan({{0, 0, 0}, {1, 0, 0}, {}}, budget(1));
  ASSERT_TRUE(free.found());
  EXPECT_NEAR(free.path.length(), 1.0, 0.06);
  // Coincident obstacles behave like one.
  const std::vector<Circle> twins{{Vec2(1.5, 1.5), 0.3}, {Vec2(1.5, 1.5), 0.3}};
  EXPECT_TRUE(planner.plan({{0, 0, 0}, {1, 0, 0}, twins}, budget(1)).found());
  // Zero-size search area: stopped robot (q_g = q_r) and ε = 0.
  params.planner.epsilon = 0.0;
  NhRrtStarPlanner tight(params);
  const PlanResult still = tight.plan({{0, 0, 0}, {0, 0, 0}, {}}, budget(1));
  EXPECT_TRUE(still.found());
  EXPECT_EQ(still.path.size(), 1u);
}

TEST(ReedsSheppBaseline, FindsPathsThatKeepTheSafeDistance) {
  const Params params;
  ReedsSheppRrtStarPlanner planner(params);
  PlanBudget b;
  // A wall-clock budget: generous, so that a loaded or sanitized build still finds most paths.
  b.seconds = 0.25;
  int found = 0;
  for (const Problem& p : problems(10, 4, params)) {
    const PlanResult r = planner.plan(p.request, b);
    if (!r.found()) continue;
    ++found;
    for (const Pose2& q : r.path.poses())
      for (const Circle& c : p.obstacles) EXPECT_GE(distanceToEdge(q.position(), c), params.planner.lambda_sf_obs - 0.02);
  }
  EXPECT_GT(found, 5);
}
