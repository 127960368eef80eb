#include "conav/sim/velocity_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace conav::sim;
using conav::core::Pose2;
using conav::core::Twist;

namespace {
// Drives an exact unicycle and feeds its pose at `rate` Hz, with optional noise.
VelocityEstimate drive(VelocityEstimator& e, Twist u, double seconds, double rate, double noise_pos = 0.0,
                       double noise_yaw = 0.0, std::uint64_t seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Pose2 q{0.2, -0.1, 0.4};
  const double dt = 1.0 / rate;
  VelocityEstimate out;
  for (int i = 0; i * dt < seconds; ++i) {
    const int sub = 10;
    for (int k = 0; k < sub; ++k) q = conav::core::unicycleStep(q, u, dt / sub);
    Pose2 m = q;
    m.x += noise_pos * g(rng);
    m.y += noise_pos * g(rng);
    m.theta = conav::core::wrapAngle(m.theta + noise_yaw * g(rng));
    out = e.update((i + 1) * dt, m);
  }
  return out;
}
}  // namespace

TEST(VelocityEstimator, ZeroUntilTwoSamples) {
  VelocityEstimator e;
  const auto& first = e.update(1.0, {1, 2, 0});
  EXPECT_EQ(first.samples, 1);
  EXPECT_EQ(first.twist.v, 0.0);
  EXPECT_EQ(first.rate.xdot, 0.0);
}

TEST(VelocityEstimator, RecoversAStraightLineAndAnArc) {
  for (const Twist u : {Twist{0.8, 0.0}, Twist{0.5, 1.5}, Twist{-0.3, -2.0}}) {
    VelocityEstimator e(0.05, 0.1);
    const VelocityEstimate est = drive(e, u, 1.0, 120.0);
    EXPECT_NEAR(est.twist.v, u.v, 2e-3 + 0.01 * std::abs(u.v));
    EXPECT_NEAR(est.twist.w, u.w, 1e-6);
    EXPECT_NEAR(std::hypot(est.rate.xdot, est.rate.ydot), std::abs(u.v), 0.01);
  }
}

TEST(VelocityEstimator, FilteringTamesMotionCaptureNoise) {
  // 0.5 mm / 0.002 rad at 120 Hz: a raw difference has ~0.085 m/s of noise.
  double err_filtered = 0, err_raw = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    VelocityEstimator f(0.05, 0.1), raw(0.0, 0.1);
    err_filtered += std::abs(drive(f, {0.6, 0.5}, 0.8, 120.0, 5e-4, 2e-3, seed).twist.v - 0.6);
    err_raw += std::abs(drive(raw, {0.6, 0.5}, 0.8, 120.0, 5e-4, 2e-3, seed).twist.v - 0.6);
  }
  EXPECT_LT(err_filtered / 20, 0.04);
  EXPECT_LT(err_filtered, 0.6 * err_raw);
}

TEST(VelocityEstimator, SidewaysDisplacementIsNotForwardSpeed) {
  VelocityEstimator e(0.0, 0.1);
  e.update(0.00, {0, 0, 0});
  const auto& est = e.update(0.01, {0, 0.01, 0});  // 1 cm to the left in 10 ms: noise for a unicycle
  EXPECT_NEAR(est.twist.v, 0.0, 1e-12);
}

TEST(VelocityEstimator, AGapRestartsAndDuplicateStampsAreIgnored) {
  VelocityEstimator e(0.0, 0.1);
  e.update(0.00, {0, 0, 0});
  EXPECT_NEAR(e.update(0.01, {0.01, 0, 0}).twist.v, 1.0, 1e-9);
  EXPECT_NEAR(e.update(0.01, {0.05, 0, 0}).twist.v, 1.0, 1e-9);  // same stamp: ignored
  const auto& after_gap = e.update(0.5, {0.3, 0, 0});
  EXPECT_EQ(after_gap.samples, 1);
  EXPECT_EQ(after_gap.twist.v, 0.0);
  EXPECT_NEAR(e.update(0.51, {0.305, 0, 0}).twist.v, 0.5, 1e-9);
}

TEST(VelocityEstimator, HeadingWrapsAcrossPi) {
  VelocityEstimator e(0.0, 0.1);
  e.update(0.0, {0, 0, 3.1});
  EXPECT_NEAR(e.update(0.01, {0, 0, -3.1}).twist.w, (2 * conav::core::kPi - 6.2) / 0.01, 1e-6);
}
