// The planner's fast paths: the inline inverse tangents (planner.fast_trig), the rollout they drive, the
// per-rollout obstacle subset (PlanningObstacles::nearby) and the search's reset between solves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/SE2StateSpace.h>

#include "conav/core/fast_trig.hpp"
#include "conav/core/nh_rrt_star.hpp"
#include "conav/core/random.hpp"
#include "conav/core/steering.hpp"

using namespace conav::core;
namespace ob = ompl::base;

TEST(FastTrig, AtanIsWithinTwoUlpOfLibm) {
  Random rng(11);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    // Every reduction branch: |x| below 0.66, up to tan(3π/8), and beyond (out to 1e6).
    const double x = std::tan(rng.uniform(-0.5 * kPi + 1e-6, 0.5 * kPi - 1e-6));
    worst = std::max(worst, std::abs(fastAtan(x) - std::atan(x)));
  }
  EXPECT_LE(worst, 4.5e-16);
  EXPECT_EQ(fastAtan(0.0), 0.0);
  EXPECT_TRUE(std::signbit(fastAtan(-0.0)));
  EXPECT_NEAR(fastAtan(1e300), 0.5 * kPi, 1e-16);
  EXPECT_NEAR(fastAtan(-1e300), -0.5 * kPi, 1e-16);
}

TEST(FastTrig, Atan2IsWithinFourUlpOfLibmWithItsQuadrants) {
  Random rng(12);
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double a = rng.uniform(-kPi, kPi), r = std::exp(rng.uniform(-9.0, 3.0));
    const double y = r * std::sin(a), x = r * std::cos(a);
    worst = std::max(worst, std::abs(fastAtan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LE(worst, 9e-16);
  EXPECT_EQ(fastAtan2(0.0, -1.0), kPi);
  EXPECT_EQ(fastAtan2(-0.0, -1.0), -kPi);
  EXPECT_EQ(fastAtan2(0.0, 2.0), 0.0);
  EXPECT_EQ(fastAtan2(3.0, 0.0), 0.5 * kPi);
  EXPECT_EQ(fastAtan2(-3.0, -0.0), -0.5 * kPi);
  EXPECT_NEAR(fastAtan2(1.0, 1.0), 0.25 * kPi, 2e-16);
  EXPECT_NEAR(fastAtan2(-1.0, -1.0), -0.75 * kPi, 5e-16);
}

TEST(FastTrig, LawCurvatureWithLibmIsTheControlLawsBitForBit) {
  const ControlLawGains g;
  Random rng(13);
  for (int i = 0; i < 10000; ++i) {
    const Egocentric e{rng.uniform(0.01, 3.0), rng.uniform(-kPi, kPi), rng.uniform(-kPi, kPi)};
    EXPECT_EQ(lawCurvature<LibmTrig>(e, std::sin(e.delta), g), curvature(e, g));
  }
}

TEST(FastTrig, RolloutFollowsTheLibmRolloutWithinANanometre) {
  const ControlLawGains g;
  const RolloutLimits lim{0.02, 2.0, 5.0, 0.0125};
  Random rng(14);
  int reached = 0;
  for (int i = 0; i < 2000; ++i) {
    const Pose2 from{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-kPi, kPi)};
    const Pose2 to{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-kPi, kPi)};
    std::vector<Pose2> a, b;
    const RolloutResult ra = rollout<LibmTrig>(from, to, g, lim, [&](const Pose2& q) {
      a.push_back(q);
      return true;
    });
    const RolloutResult rb = rollout<FastTrig>(from, to, g, lim, [&](const Pose2& q) {
      b.push_back(q);
      return true;
    });
    ASSERT_EQ(a.size(), b.size()) << "rollout " << i;
    ASSERT_EQ(ra.reached, rb.reached);
    reached += ra.reached ? 1 : 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
      ASSERT_NEAR(a[k].x, b[k].x, 1e-9) << "rollout " << i << " pose " << k;
      ASSERT_NEAR(a[k].y, b[k].y, 1e-9);
      ASSERT_NEAR(std::abs(wrapAngle(a[k].theta - b[k].theta)), 0.0, 1e-9);
    }
    EXPECT_NEAR(ra.length, rb.length, 1e-12);
  }
  EXPECT_GT(reached, 200);  // the comparison covers rollouts that arrive, not only ones cut at the length limit
}

TEST(PlanningObstaclesNearby, AgreesWithEveryCircleWithinReach) {
  Random rng(15);
  for (int scene = 0; scene < 200; ++scene) {
    std::vector<Circle> circles;
    for (int i = 0; i < 6; ++i) circles.push_back({Vec2(rng.uniform(-3, 3), rng.uniform(-3, 3)), rng.uniform(0.1, 0.6)});
    const Vec2 start(rng.uniform(-3, 3), rng.uniform(-3, 3));
    PlanningObstacles all, near;
    all.build(start, circles, 0.25, rng.uniform(0.0, 1.0));  // some scenes relax the circles near the start
    const Vec2 centre(rng.uniform(-3, 3), rng.uniform(-3, 3));
    const double reach = rng.uniform(0.0, 2.0);
    all.nearby(centre, reach, near);
    EXPECT_LE(near.size(), all.size());
    int blocked = 0;
    for (int k = 0; k < 500; ++k) {
      const double a = rng.uniform(-kPi, kPi), d = reach * std::sqrt(rng.uniform());
      const Vec2 p = centre + d * Vec2(std::cos(a), std::sin(a));
      ASSERT_EQ(near.blocked(p), all.blocked(p)) << "scene " << scene << " point " << k;
      blocked += all.blocked(p) ? 1 : 0;
    }
    if (reach > 1.0 && blocked == 0) EXPECT_LT(near.size(), all.size());
  }
}

namespace {

/// A bare NhRrtStar on an open 4 × 4 m box (every state valid: OMPL's checker path).
struct OpenBox {
  std::shared_ptr<ob::SE2StateSpace> space = std::make_shared<ob::SE2StateSpace>();
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;
  OpenBox(const Pose2& start, const Pose2& goal) {
    ob::RealVectorBounds bounds(2);
    bounds.setLow(-2.0);
    bounds.setHigh(2.0);
    space->setBounds(bounds);
    si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([](const ob::State*) { return true; });
    si->setup();
    pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<ob::SE2StateSpace> s(space), g(space);
    s->setXY(start.x, start.y);
    s->setYaw(start.theta);
    g->setXY(goal.x, goal.y);
    g->setYaw(goal.theta);
    pdef->addStartState(s);
    pdef->setGoalState(g);
  }
};

}  // namespace

TEST(NhRrtStarReset, ClearEmptiesEveryResultAndASecondSolveRepeatsTheFirst) {
  const Pose2 start{-1.5, 0.0, 0.0}, goal{1.5, 0.5, kPi};  // facing away: the direct rollout is not in the goal band
  OpenBox box(start, goal);
  NhRrtStar planner(box.si);
  NhRrtStar::Settings s;
  s.goal = goal;
  s.goal_heading_tolerance = 0.3;
  s.max_iterations = 300;
  s.seed = 5;
  planner.setSettings(s);
  planner.setProblemDefinition(box.pdef);
  planner.setup();
  ASSERT_EQ(planner.solve(ob::plannerNonTerminatingCondition()), ob::PlannerStatus::EXACT_SOLUTION);
  const std::vector<Pose2> first = planner.densePath();
  const double cost = planner.bestCost();
  const int iterations = planner.iterations();
  EXPECT_GT(cost, 0.0);
  EXPECT_GT(planner.treeSize(), 1u);
  planner.clear();
  EXPECT_EQ(planner.iterations(), 0);
  EXPECT_EQ(planner.treeSize(), 0u);
  EXPECT_EQ(planner.bestCost(), 0.0);
  EXPECT_LT(planner.firstSolutionSeconds(), 0.0);
  EXPECT_TRUE(planner.densePath().empty());
  box.pdef->clearSolutionPaths();
  planner.setProblemDefinition(box.pdef);
  ASSERT_EQ(planner.solve(ob::plannerNonTerminatingCondition()), ob::PlannerStatus::EXACT_SOLUTION);
  EXPECT_EQ(planner.iterations(), iterations);
  EXPECT_EQ(planner.bestCost(), cost);
  ASSERT_EQ(planner.densePath().size(), first.size());
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(planner.densePath()[i].x, first[i].x);
    EXPECT_EQ(planner.densePath()[i].y, first[i].y);
  }
}

namespace {

/// `n` wall problems (circles across the way ahead of q_r, with random gaps: most plans need the tree), each
/// planned with the default parameters (a) and with `changed` (b), 600 iterations, the same seed.
struct WallPlans {
  std::vector<Circle> wall;
  PlanResult a, b;
};

std::vector<WallPlans> planWalls(int n, std::uint64_t seed, const Params& changed) {
  NhRrtStarPlanner a{PlannerSetup::from(Params{})}, b(PlannerSetup::from(changed));
  Random rng(seed);
  std::vector<WallPlans> out(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    WallPlans& w = out[static_cast<std::size_t>(k)];
    for (double y = -1.2; y <= 1.2; y += 0.4)
      if (rng.uniform() > 0.3) w.wall.push_back({Vec2(rng.uniform(0.5, 0.9), y), rng.uniform(0.12, 0.2)});
    const Pose2 pose{0.0, rng.uniform(-0.3, 0.3), rng.uniform(-0.4, 0.4)};
    const PlanRequest req{pose, unicycleRate(pose, {1.0, 0.0}), w.wall};
    PlanBudget budget;
    budget.iterations = 600;
    budget.seed = seed * 1000 + static_cast<std::uint64_t>(k);
    w.a = a.plan(req, budget);
    w.b = b.plan(req, budget);
  }
  return out;
}

}  // namespace

TEST(NhRrtStarFastTrig, FindsTheSamePlansAsLibmOnCrowdedScenes) {
  Params fast;
  fast.planner.fast_trig = Switch::On;
  int sampled = 0, found = 0, same_length = 0;
  for (const WallPlans& w : planWalls(60, 16, fast)) {
    const PlanResult &ra = w.a, &rb = w.b;
    ASSERT_EQ(ra.status, rb.status);
    EXPECT_EQ(ra.iterations, rb.iterations);
    sampled += ra.iterations > 0 ? 1 : 0;
    if (!ra.found()) continue;
    ++found;
    // An ulp can still tip a tie or a check at a boundary somewhere in 600 iterations: then the tree differs
    // from there on, and the path is another of about the same length.
    const double rel = std::abs(rb.path.length() - ra.path.length()) / ra.path.length();
    same_length += rel <= 1e-9 ? 1 : 0;
    EXPECT_LE(rel, 0.05);
  }
  EXPECT_GT(sampled, 10);
  EXPECT_GT(found, 10);
  EXPECT_GE(same_length, found * 9 / 10);
}

TEST(NhRrtStarGoalConnectRadius, BeyondTheSearchBoxItChangesNoPlan) {
  Params far;
  far.planner.goal_connect_radius = 100.0;  // farther than any node can be from q_g
  int sampled = 0;
  for (const WallPlans& w : planWalls(30, 17, far)) {
    const PlanResult &ra = w.a, &rb = w.b;
    ASSERT_EQ(ra.status, rb.status);
    EXPECT_EQ(ra.iterations, rb.iterations);
    ASSERT_EQ(ra.path.size(), rb.path.size());
    for (std::size_t i = 0; i < ra.path.size(); ++i) EXPECT_EQ(ra.path[i].x, rb.path[i].x);
    sampled += ra.iterations > 0 ? 1 : 0;
  }
  EXPECT_GT(sampled, 5);
}

TEST(NhRrtStarGoalConnectRadius, ASmallRadiusStillFindsTheWaysThroughTheWall) {
  Params near;
  near.planner.goal_connect_radius = 0.3;  // well inside the wall's distance to q_g: only the tree's last reach
  int found_every = 0, found_near = 0, different = 0;
  for (const WallPlans& w : planWalls(30, 18, near)) {
    const PlanResult &ra = w.a, &rb = w.b;
    found_every += ra.found() ? 1 : 0;
    found_near += rb.found() ? 1 : 0;
    if (rb.found()) {
      for (const Pose2& q : rb.path.poses())
        for (const Circle& c : w.wall) ASSERT_GE((q.position() - c.center).norm(), c.radius);
    }
    different += ra.found() && rb.found() && ra.path.length() != rb.path.length() ? 1 : 0;
  }
  EXPECT_GT(found_every, 10);
  EXPECT_GE(found_near, found_every - 2);
  EXPECT_GT(different, 0);  // the radius does change which connections are tried
}

namespace {

/// The poses a rollout visits, and its result.
struct Visited {
  RolloutResult result;
  std::vector<Pose2> poses;
};

Visited rollWith(const Pose2& from, const Pose2& to, const RolloutLimits& lim) {
  Visited v;
  v.result = rollout<LibmTrig>(from, to, ControlLawGains{}, lim, [&](const Pose2& q) {
    v.poses.push_back(q);
    return true;
  });
  return v;
}

}  // namespace

// planner.law_step at most rollout_step is the law at every step: the same poses, bit for bit.
TEST(RolloutLawStep, AtMostOneStepIsTheEveryStepRollout) {
  Random rng(31);
  for (int i = 0; i < 500; ++i) {
    const Pose2 from{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-kPi, kPi)};
    const Pose2 to{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-kPi, kPi)};
    RolloutLimits lim{0.02, 2.0, 8.0, 0.0125};
    const Visited every = rollWith(from, to, lim);
    for (const double law : {0.01, 0.02}) {
      lim.law_step = law;
      const Visited held = rollWith(from, to, lim);
      ASSERT_EQ(held.poses.size(), every.poses.size()) << "rollout " << i;
      for (std::size_t k = 0; k < every.poses.size(); ++k) {
        ASSERT_EQ(held.poses[k].x, every.poses[k].x);
        ASSERT_EQ(held.poses[k].theta, every.poses[k].theta);
      }
    }
  }
}

// With a law step of three rollout steps the curvature is held over each law step far from the target (the heading
// turns by the same angle on its three pieces), every piece is visited and at most rollout_step long, and the
// rollouts still arrive: about as often as the law at every step, within the reach of the target.
TEST(RolloutLawStep, HoldsTheCurvatureVisitsEveryStepAndStillArrives) {
  Random rng(32);
  int reached_every = 0, reached_held = 0, groups = 0;
  for (int i = 0; i < 1000; ++i) {
    const Pose2 from{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-kPi, kPi)};
    const Pose2 to{rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-kPi, kPi)};
    RolloutLimits lim{0.02, 6.0, 8.0, 0.0125};
    reached_every += rollWith(from, to, lim).result.reached ? 1 : 0;
    lim.law_step = 0.06;
    const Visited held = rollWith(from, to, lim);
    reached_held += held.result.reached ? 1 : 0;
    if (held.result.reached) EXPECT_LT((held.result.end.position() - to.position()).norm(), lim.reach_position);
    Pose2 prev = from;
    for (const Pose2& q : held.poses) {
      ASSERT_LE((q.position() - prev.position()).norm(), lim.step + 1e-12) << "rollout " << i;
      prev = q;
    }
    // The first law step, where the target is far: three pieces of 2 cm turning alike.
    if ((from.position() - to.position()).norm() > 0.7 && held.poses.size() >= 3) {
      const double t1 = wrapAngle(held.poses[0].theta - from.theta);
      const double t2 = wrapAngle(held.poses[1].theta - held.poses[0].theta);
      const double t3 = wrapAngle(held.poses[2].theta - held.poses[1].theta);
      EXPECT_NEAR(t2, t1, 1e-12);
      EXPECT_NEAR(t3, t1, 1e-12);
      EXPECT_NEAR((held.poses[0].position() - from.position()).norm(), 0.02, 1e-3);
      ++groups;
    }
  }
  EXPECT_GT(groups, 500);
  EXPECT_GT(reached_every, 600);  // 762 of these 1000 pairs arrive within 6 m
  EXPECT_GE(reached_held, reached_every - 10);
}

// The NH-RRT* with the law held for 6 cm plans through the walls as with the law at every step: about as many
// plans found, every pose of every path outside the walls, and paths of about the same length (the trees differ
// from the first held rollout on, so a plan may find another way: the median length ratio is what must hold).
TEST(NhRrtStarLawStep, PlansThroughTheWallsAsTheLawAtEveryStep) {
  Params held;
  held.planner.law_step = 0.06;
  int found_every = 0, found_held = 0;
  std::vector<double> ratio;
  for (const WallPlans& w : planWalls(40, 19, held)) {
    const PlanResult &ra = w.a, &rb = w.b;
    found_every += ra.found() ? 1 : 0;
    found_held += rb.found() ? 1 : 0;
    if (!rb.found()) continue;
    for (const Pose2& q : rb.path.poses())
      for (const Circle& c : w.wall) ASSERT_GE((q.position() - c.center).norm(), c.radius);
    if (ra.found()) ratio.push_back(rb.path.length() / ra.path.length());
  }
  EXPECT_GT(found_every, 15);
  EXPECT_GE(found_held, found_every - 2);
  ASSERT_GT(ratio.size(), 15u);
  std::sort(ratio.begin(), ratio.end());
  const double median = ratio[ratio.size() / 2];
  EXPECT_GT(median, 0.97);
  EXPECT_LT(median, 1.03);
  const auto within = std::count_if(ratio.begin(), ratio.end(), [](double q) { return std::abs(q - 1.0) <= 0.05; });
  EXPECT_GE(3 * within, 2 * static_cast<std::ptrdiff_t>(ratio.size()));
}
