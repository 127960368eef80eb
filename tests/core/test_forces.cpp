#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "conav/core/forces.hpp"

using namespace conav::core;

namespace {
GuidanceParams paperGuidance() {
  GuidanceParams g;
  g.k = 3.0;
  g.lambda_a = 0.4;
  g.c_min = 0.05;
  g.c_max = 0.3;
  g.c_act = 1.0;
  return g;
}
}  // namespace

TEST(CollisionForce, Eq6AtBreakpoints) {
  // λ_o = λ_a: e^0 − 1 = 0 (continuous activation).
  EXPECT_NEAR(collisionForceMagnitude(0.4, 0.4), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(collisionForceMagnitude(0.4 + 1e-9, 0.4), 0.0);
  EXPECT_NEAR(collisionForceMagnitude(0.4 - 1e-9, 0.4), 1e-9, 1e-12);
  // λ_o = 0.1: e^{0.3} − 1 = 0.3498588075760032.
  EXPECT_NEAR(collisionForceMagnitude(0.1, 0.4), 0.3498588075760032, 1e-12);
  // At the edge: the shared bound e^{λ_a} − 1 = 0.4918246976412703.
  EXPECT_NEAR(collisionForceMagnitude(0.0, 0.4), 0.4918246976412703, 1e-12);
  EXPECT_NEAR(collisionForceMagnitude(-0.5, 0.4), 0.4918246976412703, 1e-12);  // clamped inside
  EXPECT_DOUBLE_EQ(collisionForceMagnitude(INFINITY, 0.4), 0.0);
}

TEST(ObstacleForce, Eq7AtBreakpoints) {
  const GuidanceParams g = paperGuidance();
  const double alpha = 0.4 / 0.25;
  EXPECT_DOUBLE_EQ(obstacleForceMagnitude(0.0, g), 0.0);       // inside the dead band
  EXPECT_DOUBLE_EQ(obstacleForceMagnitude(0.049, g), 0.0);
  EXPECT_NEAR(obstacleForceMagnitude(0.05, g), 0.0, 1e-15);    // C_min: e^0 − 1
  EXPECT_NEAR(obstacleForceMagnitude(0.05 + 1e-9, g), alpha * 1e-9, 1e-12);  // continuous at C_min
  EXPECT_NEAR(obstacleForceMagnitude(0.2, g), std::exp(alpha * 0.15) - 1.0, 1e-12);
  // C_max: e^{α(C_max − C_min)} − 1 = e^{λ_a} − 1, the same bound as f_c.
  EXPECT_NEAR(obstacleForceMagnitude(0.3, g), 0.4918246976412703, 1e-12);
  EXPECT_NEAR(obstacleForceMagnitude(0.3 + 1e-9, g), 0.4918246976412703, 1e-12);  // continuous at C_max
  EXPECT_NEAR(obstacleForceMagnitude(0.3 - 1e-9, g), 0.4918246976412703, 1e-8);
  EXPECT_NEAR(obstacleForceMagnitude(0.7, g), 0.4918246976412703, 1e-12);  // held up to C_act
  EXPECT_NEAR(obstacleForceMagnitude(1.0, g), 0.4918246976412703, 1e-12);  // C_act included
  EXPECT_DOUBLE_EQ(obstacleForceMagnitude(1.0 + 1e-9, g), 0.0);            // irrelevant path beyond
  EXPECT_DOUBLE_EQ(obstacleForceMagnitude(INFINITY, g), 0.0);
}

TEST(Forces, MonotoneAndBoundedBetweenBreakpoints) {
  const GuidanceParams g = paperGuidance();
  const double bound = std::exp(0.4) - 1.0;
  double prev_c = INFINITY, prev_o = -1.0;
  for (int i = 0; i <= 1000; ++i) {
    const double l = 0.4 * i / 1000.0;
    const double fc = collisionForceMagnitude(l, g.lambda_a);
    EXPECT_LE(fc, bound + 1e-15);
    EXPECT_LE(fc, prev_c);  // decreases with distance
    prev_c = fc;
    const double lp = g.c_min + (g.c_max - g.c_min) * i / 1000.0;
    const double fo = obstacleForceMagnitude(lp, g);
    EXPECT_LE(fo, bound + 1e-12);
    EXPECT_GE(fo, prev_o);  // increases with distance from the path
    prev_o = fo;
  }
}

TEST(Forces, DirectionsFollowTheUnitVectors) {
  const GuidanceParams g = paperGuidance();
  const Vec2 uc(0.6, 0.8);
  const Vec2 fc = collisionForce(uc, 0.1, 0.4);
  EXPECT_NEAR(fc.x(), 0.6 * 0.3498588075760032, 1e-12);
  EXPECT_NEAR(fc.y(), 0.8 * 0.3498588075760032, 1e-12);
  const Vec2 fo = obstacleForce(Vec2(0, -1), 0.5, g);
  EXPECT_NEAR(fo.y(), -0.4918246976412703, 1e-12);
}

TEST(WorldToCommand, ForwardIsVLeftIsOmega) {
  // Heading +y (θ = 90°): a world force along +y pushes forward, along −x pushes left.
  ForceCommand f = worldToCommand(Vec2(0.0, 2.0), kPi / 2, 1.0);
  EXPECT_NEAR(f.v, 2.0, 1e-12);
  EXPECT_NEAR(f.w, 0.0, 1e-12);
  f = worldToCommand(Vec2(-1.0, 0.0), kPi / 2, 1.0);
  EXPECT_NEAR(f.v, 0.0, 1e-12);
  EXPECT_NEAR(f.w, 1.0, 1e-12);
  f = worldToCommand(Vec2(-1.0, 0.0), kPi / 2, 0.5);  // angular gain
  EXPECT_NEAR(f.w, 0.5, 1e-12);
  // A rotation: the norm is preserved with unit angular gain.
  f = worldToCommand(Vec2(0.3, -0.4), 1.234, 1.0);
  EXPECT_NEAR(f.norm(), 0.5, 1e-12);
}

// Lemma 1 (eq. 11): over thousands of seeded random configurations, |f| ≤ 2k(e^{λ_a} − 1).
TEST(Lemma1, TotalForceBoundedOverRandomConfigurations) {
  std::mt19937_64 rng(2023);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int both_active = 0;
  double worst_ratio = 0.0;
  for (int i = 0; i < 20000; ++i) {
    GuidanceParams g;
    g.k = 0.5 + 5.0 * u(rng);
    g.lambda_a = 0.05 + 1.0 * u(rng);
    g.c_min = 0.3 * u(rng);
    g.c_max = g.c_min + 0.01 + 0.5 * u(rng);
    g.c_act = g.c_max + u(rng);
    const double lambda_o = -0.1 + 1.5 * u(rng);
    const double lambda_p = 2.0 * u(rng);
    const double a = 2 * kPi * u(rng), b = 2 * kPi * u(rng);
    const Vec2 F = g.k * (collisionForce(Vec2(std::cos(a), std::sin(a)), lambda_o, g.lambda_a) +
                          obstacleForce(Vec2(std::cos(b), std::sin(b)), lambda_p, g));
    const ForceCommand f = worldToCommand(F, 2 * kPi * u(rng), 1.0);
    const double bound = 2.0 * g.k * (std::exp(g.lambda_a) - 1.0);
    EXPECT_LE(f.norm(), bound * (1 + 1e-12));
    if (lambda_o <= g.lambda_a && lambda_p >= g.c_min && lambda_p <= g.c_act) ++both_active;
    worst_ratio = std::max(worst_ratio, f.norm() / bound);
  }
  EXPECT_GT(both_active, 2000);  // the case the lemma is about was exercised
  EXPECT_GT(worst_ratio, 0.9);   // and the bound is nearly attained (parallel forces)
}
