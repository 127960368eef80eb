#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "conav/core/geometry.hpp"

using namespace conav::core;

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(wrapAngle(0.0), 0.0);
  EXPECT_NEAR(wrapAngle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrapAngle(-kPi), kPi, 1e-12);  // (-pi, pi]
  EXPECT_NEAR(wrapAngle(2.0 * kPi + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(wrapAngle(-2.0 * kPi - 0.25), -0.25, 1e-12);
  EXPECT_TRUE(std::isnan(wrapAngle(std::nan(""))));
}

namespace {
// Bit for bit: +0 and −0 differ.
bool sameDouble(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
}  // namespace

TEST(WrapAngle, FastPathGivesTheRemaindersDoubleExactly) {
  // wrapAngle skips std::remainder for |a| < 3π; the result must be the same
  // double as remainder's (then −π → π), or trees and logs would change.
  const auto reference = [](double a) {
    double r = std::remainder(a, 2.0 * kPi);
    if (r <= -kPi) r += 2.0 * kPi;
    return r;
  };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-3.2 * kPi, 3.2 * kPi);
  for (int i = 0; i < 200000; ++i) {
    const double a = wide(rng);
    ASSERT_TRUE(sameDouble(wrapAngle(a), reference(a))) << std::hexfloat << a;
  }
  // The edges of each branch, and a few ulps either side.
  for (const double edge : {kPi, -kPi, 3.0 * kPi, -3.0 * kPi, 2.0 * kPi, -2.0 * kPi, 0.0}) {
    double a = edge;
    for (int k = 0; k < 8; ++k) a = std::nextafter(a, -1e9);
    for (int k = 0; k < 16; ++k, a = std::nextafter(a, 1e9)) {
      ASSERT_TRUE(sameDouble(wrapAngle(a), reference(a))) << std::hexfloat << a;
      }
  }
  EXPECT_EQ(wrapAngle(-kPi), kPi);
  EXPECT_TRUE(std::signbit(wrapAngle(-2.0 * kPi)));  // −0, as remainder gives it
  EXPECT_FALSE(std::signbit(wrapAngle(2.0 * kPi)));
  EXPECT_TRUE(sameDouble(wrapAngle(-0.0), -0.0));
}

TEST(Unicycle, Eq1RateByHand) {
  // θ = 60°, v = 2, ω = 0.5: ẋ = 2 cos 60° = 1, ẏ = 2 sin 60° = √3.
  const PoseRate r = unicycleRate({1.0, 2.0, kPi / 3.0}, {2.0, 0.5});
  EXPECT_NEAR(r.xdot, 1.0, 1e-12);
  EXPECT_NEAR(r.ydot, std::sqrt(3.0), 1e-12);
  EXPECT_DOUBLE_EQ(r.thetadot, 0.5);
}

TEST(Unicycle, Eq8EulerStepByHand) {
  const Pose2 q = unicycleStep({0.0, 0.0, 0.0}, {1.0, 2.0}, 0.1);
  EXPECT_NEAR(q.x, 0.1, 1e-12);
  EXPECT_NEAR(q.y, 0.0, 1e-12);
  EXPECT_NEAR(q.theta, 0.2, 1e-12);
}

TEST(Egocentric, CoordinatesByHand) {
  // Robot at origin facing +y; target at (1, 1) facing +x. los = 45°.
  const Egocentric c = egocentric({0.0, 0.0, kPi / 2}, {1.0, 1.0, 0.0});
  EXPECT_NEAR(c.r, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(c.phi, -kPi / 4, 1e-12);   // θT − los
  EXPECT_NEAR(c.delta, kPi / 4, 1e-12);  // θ − los
}

// Eq. 3 against central finite differences of eq. 1 over seeded random states.
TEST(Egocentric, Eq3MatchesFiniteDifferencesOfEq1) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> pos(-3.0, 3.0), ang(-kPi, kPi), vel(-1.5, 1.5);
  const double h = 1e-6;
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const Pose2 robot{pos(rng), pos(rng), ang(rng)};
    const Pose2 target{pos(rng), pos(rng), ang(rng)};
    const Twist u{vel(rng), vel(rng)};
    const Egocentric c = egocentric(robot, target);
    if (c.r < 0.2) continue;
    const Egocentric plus = egocentric(unicycleStep(robot, u, h), target);
    const Egocentric minus = egocentric(unicycleStep(robot, u, -h), target);
    const Egocentric rate = egocentricRate(c, u);
    EXPECT_NEAR((plus.r - minus.r) / (2 * h), rate.r, 1e-5);
    EXPECT_NEAR(wrapAngle(plus.phi - minus.phi) / (2 * h), rate.phi, 1e-5);
    EXPECT_NEAR(wrapAngle(plus.delta - minus.delta) / (2 * h), rate.delta, 1e-5);
    ++checked;
  }
  EXPECT_GT(checked, 1500);
}

TEST(Circle, SignedDistanceToEdge) {
  const Circle c{Vec2(1.0, 0.0), 0.5};
  EXPECT_NEAR(distanceToEdge(Vec2(3.0, 0.0), c), 1.5, 1e-12);
  EXPECT_NEAR(distanceToEdge(Vec2(1.0, 0.25), c), -0.25, 1e-12);
}
