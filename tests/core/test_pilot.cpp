#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "conav/core/kinematic_plant.hpp"
#include "conav/core/pilot.hpp"

using namespace conav::core;

TEST(VirtualPilot, TurnsTowardTheGoal) {
  VirtualPilot pilot(PilotParams{});
  pilot.reset({0.0, 5.0, 0.0});  // goal to the left of a robot facing +x
  const Twist u = pilot.intent({0, 0, 0}, 0.001);
  EXPECT_DOUBLE_EQ(u.v, 1.0);
  EXPECT_GT(u.w, 0.0);
  EXPECT_LE(u.w, 3.0);  // max_turn_rate
}

TEST(VirtualPilot, ReachesGoalsAndStopsAtStopDistance) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(-3, 3), ang(-kPi, kPi);
  const PilotParams params;
  for (int trial = 0; trial < 100; ++trial) {
    const Pose2 goal{pos(rng), pos(rng), 0.0};
    Pose2 start{pos(rng), pos(rng), ang(rng)};
    if ((goal.position() - start.position()).norm() < 1.0) continue;
    ReasonableHumanOperator op(params);
    op.reset(start, goal);
    KinematicPlant plant(0.09, {});
    plant.reset(start);
    int steps = 0;
    while (!op.finished() && steps < 30000) {
      const OperatorOutput out = op.act({0, 0.001, plant.state().pose, plant.state().velocity, {}});
      plant.step(out.command, 0.001);
      ++steps;
    }
    ASSERT_TRUE(op.finished()) << "trial " << trial;
    const double d = (plant.state().pose.position() - goal.position()).norm();
    EXPECT_LE(d, 0.25);
    EXPECT_GT(d, 0.25 - 0.002);  // stops as soon as it is within 0.25 (one step at 1 m/s)
  }
}

TEST(ReasonableHuman, Eq9AddsTheForce) {
  ReasonableHumanOperator op(PilotParams{});
  op.reset({0, 0, 0}, {5, 0, 0});
  const OperatorOutput out = op.act({0, 0.001, {0, 0, 0}, {}, {-0.4, 0.7}});
  EXPECT_DOUBLE_EQ(out.user.v, 1.0);
  EXPECT_NEAR(out.user.w, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(out.command.v, 1.0 - 0.4);
  EXPECT_NEAR(out.command.w, 0.7, 1e-12);
}
