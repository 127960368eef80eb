#include <gtest/gtest.h>

#include <cmath>

#include "conav/core/kinematic_plant.hpp"

using namespace conav::core;

TEST(KinematicPlant, Eq8StepsAndVelocity) {
  KinematicPlant plant(0.09, {});
  plant.reset({1.0, 1.0, kPi / 2});
  plant.step({2.0, 0.5}, 0.01);
  const PlantState& s = plant.state();
  EXPECT_NEAR(s.pose.x, 1.0, 1e-12);
  EXPECT_NEAR(s.pose.y, 1.02, 1e-12);
  EXPECT_NEAR(s.pose.theta, kPi / 2 + 0.005, 1e-12);
  EXPECT_NEAR(s.velocity.ydot, 2.0, 1e-12);
  EXPECT_NEAR(s.t, 0.01, 1e-15);
  EXPECT_FALSE(s.collided);
  EXPECT_TRUE(std::isinf(s.clearance));
}

TEST(KinematicPlant, CollisionWhenFootprintTouchesObstacle) {
  KinematicPlant plant(0.09, {{Vec2(1.0, 0.0), 0.5}});
  plant.reset({0.0, 0.0, 0.0});
  EXPECT_NEAR(plant.state().clearance, 0.5 - 0.09, 1e-12);
  int steps = 0;
  while (!plant.state().collided && steps < 10000) {
    plant.step({1.0, 0.0}, 0.001);
    ++steps;
  }
  EXPECT_TRUE(plant.state().collided);
  EXPECT_NEAR(plant.state().pose.x, 0.5 - 0.09, 0.0015);  // first contact at x = 1 − 0.5 − R
}
