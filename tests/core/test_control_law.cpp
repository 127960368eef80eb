#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "conav/core/control_law.hpp"
#include "conav/core/steering.hpp"

using namespace conav::core;

TEST(PoseDistance, Eq5ByHand) {
  const ControlLawGains g;  // kφ = 6, kδ = 3
  // Target 2 m straight ahead, same heading: r = 2, φ = 0, δ = 0, δ* = 0 → 2.
  EXPECT_NEAR(poseDistance({0, 0, 0}, {2, 0, 0}, g), 2.0, 1e-12);
  // Target at (1, 0) facing +y: r = 1, φ = π/2, δ = 0, δ* = atan(−3π).
  const double phi = kPi / 2;
  const double expected = std::sqrt(1.0 + 36.0 * phi * phi) + 3.0 * std::abs(0.0 - std::atan(-6.0 * phi));
  EXPECT_NEAR(poseDistance({0, 0, 0}, {1, 0, kPi / 2}, g), expected, 1e-12);
}

TEST(PoseDistance, Eq5IsAsymmetric) {
  const ControlLawGains g;
  const Pose2 a{0, 0, 0}, b{1, 0, kPi / 2};
  // b seen from a: φ = π/2, δ = 0 (above). a seen from b: los = π, φ = wrap(0 − π) = π, δ = wrap(π/2 − π) = −π/2.
  const double phi_ba = kPi, delta_ba = -kPi / 2;
  const double from_b = std::sqrt(1.0 + 36.0 * phi_ba * phi_ba) + 3.0 * std::abs(delta_ba - std::atan(-6.0 * phi_ba));
  EXPECT_NEAR(poseDistance(b, a, g), from_b, 1e-12);
  EXPECT_GT(std::abs(poseDistance(a, b, g) - poseDistance(b, a, g)), 1.0);
}

TEST(ControlLaw, CurvatureByHand) {
  const ControlLawGains g;
  // δ = 0.3, φ = 0, r = 2: κ = −(1/2)[3·0.3 + (1 + 6)·sin 0.3].
  const double expected = -0.5 * (0.9 + 7.0 * std::sin(0.3));
  EXPECT_NEAR(curvature({2.0, 0.0, 0.3}, g), expected, 1e-12);
  // v = v_max / (1 + 0.4 κ²).
  const Pose2 robot{0, 0, 0.3}, target{2, 0, 0};
  const Twist u = controlLaw(robot, target, 1.5, g);
  EXPECT_NEAR(u.v, 1.5 / (1 + 0.4 * expected * expected), 1e-12);
  EXPECT_NEAR(u.w, expected * u.v, 1e-12);
}

// The control law drives the unicycle to a target pose from seeded random
// starts: position within 2 cm, heading within 0.05 rad.
TEST(ControlLaw, ConvergesToTargetPose) {
  const ControlLawGains g;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> radius(1.0, 3.0), ang(-kPi, kPi);
  const double dt = 1e-3;
  for (int trial = 0; trial < 300; ++trial) {
    const double bearing = ang(rng), rr = radius(rng);
    Pose2 q{rr * std::cos(bearing), rr * std::sin(bearing), ang(rng)};
    const Pose2 target{0.0, 0.0, ang(rng)};
    bool reached = false;
    for (int k = 0; k < 60000; ++k) {
      const Egocentric c = egocentric(q, target);
      if (c.r < 0.02) {
        reached = true;
        break;
      }
      q = unicycleStep(q, controlLaw(q, target, 1.0, g), dt);
    }
    ASSERT_TRUE(reached) << "trial " << trial;
    EXPECT_LT(std::abs(wrapAngle(q.theta - target.theta)), 0.05) << "trial " << trial;
  }
}

TEST(Steering, RolloutReachesTargetAndRespectsCurvature) {
  const ControlLawGains g;
  RolloutLimits lim;
  lim.max_length = 10.0;
  lim.max_curvature = 5.0;
  Pose2 prev{0, 0, 0};
  double max_turn = 0.0;
  const RolloutResult r = rollout(prev, {2.0, 1.0, 0.5}, g, lim, [&](const Pose2& q) {
    const double ds = (q.position() - prev.position()).norm();
    if (ds > 1e-9) max_turn = std::max(max_turn, std::abs(wrapAngle(q.theta - prev.theta)) / ds);
    prev = q;
    return true;
  });
  EXPECT_TRUE(r.reached);
  EXPECT_LE(max_turn, 5.0 + 1e-6);
  EXPECT_LT((r.end.position() - Vec2(2.0, 1.0)).norm(), lim.reach_position);
  EXPECT_GT(r.length, std::sqrt(5.0));  // no shorter than the straight line
}

TEST(Steering, BlockedRolloutStops) {
  RolloutLimits lim;
  int visits = 0;
  const RolloutResult r = rollout({0, 0, 0}, {2, 0, 0}, ControlLawGains{}, lim, [&](const Pose2& q) {
    ++visits;
    return q.x < 0.5;
  });
  EXPECT_TRUE(r.blocked);
  EXPECT_FALSE(r.reached);
  EXPECT_LT(r.end.x, 0.5);
  EXPECT_GT(visits, 10);
}
