#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "conav/core/obstacles.hpp"

using namespace conav::core;

namespace {

// min over t in [0, 1] of |p - c(t)| - r(t), by dense sampling: the definition hullNearest solves in closed form.
double hullDistanceBySampling(const Vec2& p, const Circle& a, const Circle& b) {
  double best = 1e300;
  for (int i = 0; i <= 20000; ++i) {
    const double t = i / 20000.0;
    const Vec2 c = a.center + t * (b.center - a.center);
    best = std::min(best, (p - c).norm() - (a.radius + t * (b.radius - a.radius)));
  }
  return best;
}

}  // namespace

TEST(HullNearest, BridgeOfEqualDiscsIsTheTangentLine) {
  // Two discs of radius 0.3 with a 0.2 gap: above the gap the hull's edge is the line y = 0.3.
  const Circle a{Vec2(-0.4, 0.0), 0.3}, b{Vec2(0.4, 0.0), 0.3};
  const HullPoint h = hullNearest(Vec2(0.05, 0.7), a, b);
  EXPECT_EQ(h.part, HullPoint::Bridge);
  EXPECT_NEAR(h.distance, 0.4, 1e-12);
  EXPECT_NEAR(h.away.x(), 0.0, 1e-12);
  EXPECT_NEAR(h.away.y(), 1.0, 1e-12);
  // Beyond either disc the hull is that disc.
  const HullPoint left = hullNearest(Vec2(-1.2, 0.1), a, b);
  EXPECT_EQ(left.part, HullPoint::ArcA);
  EXPECT_NEAR(left.distance, std::hypot(0.8, 0.1) - 0.3, 1e-12);
  EXPECT_EQ(hullNearest(Vec2(1.2, 0.1), a, b).part, HullPoint::ArcB);
}

TEST(HullNearest, MatchesTheDefinitionOutsideTheHull) {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int bridges = 0;
  for (int i = 0; i < 400; ++i) {
    const Circle a{Vec2(u(rng), u(rng)), 0.1 + 0.5 * (u(rng) + 1)};
    const Circle b{a.center + Vec2(1.5 + u(rng), u(rng)), 0.1 + 0.5 * (u(rng) + 1)};
    const Vec2 p(3 * u(rng), 3 * u(rng));
    const HullPoint h = hullNearest(p, a, b);
    const double reference = hullDistanceBySampling(p, a, b);
    if (reference < 0.0) continue;  // inside: only the sign is promised
    EXPECT_NEAR(h.distance, reference, 1e-6) << i;
    EXPECT_NEAR(h.away.norm(), 1.0, 1e-12);
    // The unit vector is the distance's gradient: a small step along it adds the step.
    EXPECT_NEAR(hullDistanceBySampling(p + 1e-3 * h.away, a, b) - reference, 1e-3, 2e-5) << i;
    bridges += h.part == HullPoint::Bridge;
  }
  EXPECT_GT(bridges, 50);
}

TEST(HullNearest, InsideTheGapIsNegativeAndPointsOut) {
  const Circle a{Vec2(-0.4, 0.0), 0.3}, b{Vec2(0.4, 0.0), 0.3};
  const HullPoint h = hullNearest(Vec2(0.0, 0.1), a, b);  // between the discs, outside both
  EXPECT_LT(h.distance, 0.0);
  EXPECT_GT(distanceToEdge(Vec2(0.0, 0.1), a), 0.0);
  EXPECT_NEAR(h.away.y(), 1.0, 1e-12);  // out of the gap on its own side
}

TEST(HullNearest, ADiscHoldingTheOtherIsTheHull) {
  const Circle big{Vec2(0, 0), 1.0}, small{Vec2(0.3, 0), 0.2};
  const HullPoint h = hullNearest(Vec2(0, 2), big, small);
  EXPECT_EQ(h.part, HullPoint::ArcA);
  EXPECT_NEAR(h.distance, 1.0, 1e-12);
  EXPECT_EQ(hullNearest(Vec2(0, 2), small, big).part, HullPoint::ArcB);
}

TEST(EdgeGap, BetweenEdges) {
  EXPECT_NEAR(edgeGap({Vec2(0, 0), 0.3}, {Vec2(1, 0), 0.5}), 0.2, 1e-12);
  EXPECT_LT(edgeGap({Vec2(0, 0), 0.3}, {Vec2(0.5, 0), 0.5}), 0.0);
}
