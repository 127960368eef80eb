#include "conav/rt/haptic_mapping.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

using namespace conav::rt;
using conav::core::ForceCommand;
using conav::core::Twist;

TEST(HapticMapping, CentreIsStillForwardIsVLeftIsOmega) {
  HapticMapping m;  // Touch defaults: forward = +y, left = −x
  m.center = Vec3(0.01, -0.02, 0.03);
  const Twist c0 = m.command(m.center);
  EXPECT_EQ(c0.v, 0.0);
  EXPECT_EQ(c0.w, 0.0);
  const Twist fwd = m.command(m.center + Vec3(0, m.forward_travel, 0));
  EXPECT_DOUBLE_EQ(fwd.v, m.v_at_limit);
  EXPECT_EQ(fwd.w, 0.0);
  const Twist back = m.command(m.center + Vec3(0, -0.5 * m.forward_travel, 0));
  EXPECT_LT(back.v, 0.0);
  const Twist left = m.command(m.center + Vec3(-m.left_travel, 0, 0));  // user's left = −x
  EXPECT_DOUBLE_EQ(left.w, m.w_at_limit);
  EXPECT_GT(m.command(m.center + Vec3(0.01, 0, 0)).w * -1.0, 0.0);  // right: turn clockwise
  const Twist up = m.command(m.center + Vec3(0, 0, 0.05));          // z is unused
  EXPECT_EQ(up.v, 0.0);
  EXPECT_EQ(up.w, 0.0);
}

TEST(HapticMapping, DeadBandAndSaturation) {
  HapticMapping m;
  EXPECT_EQ(m.command(Vec3(0, 0.9 * m.deadband, 0)).v, 0.0);
  EXPECT_GT(m.command(Vec3(0, 1.1 * m.deadband, 0)).v, 0.0);
  EXPECT_DOUBLE_EQ(m.command(Vec3(0, 3 * m.forward_travel, 0)).v, m.v_at_limit);
  // continuous at the dead band edge, linear after it
  const double half = m.deadband + 0.5 * (m.forward_travel - m.deadband);
  EXPECT_NEAR(m.command(Vec3(0, half, 0)).v, 0.5 * m.v_at_limit, 1e-12);
}

TEST(HapticMapping, PositionInvertsCommandInsideTheTravel) {
  HapticMapping m;
  m.center = Vec3(0.0, 0.01, -0.02);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> v(-m.v_at_limit, m.v_at_limit), w(-m.w_at_limit, m.w_at_limit);
  for (int i = 0; i < 1000; ++i) {
    const Twist c{v(rng), w(rng)};
    const Twist back = m.command(m.position(c));
    ASSERT_NEAR(back.v, c.v, 1e-9);
    ASSERT_NEAR(back.w, c.w, 1e-9);
  }
  const Vec3 sat = m.position({10 * m.v_at_limit, 0});
  EXPECT_NEAR((sat - m.center).norm(), m.forward_travel, 1e-12);
}

TEST(HapticMapping, ForceAlongTheSameAxesScaledAndClamped) {
  HapticMapping m;
  const Vec3 Fv = m.deviceForce({0.5, 0.0});
  EXPECT_NEAR(Fv.y(), 0.5 * m.force_scale / m.v_at_limit, 1e-12);  // pushes the stylus forward
  EXPECT_EQ(Fv.x(), 0.0);
  const Vec3 Fw = m.deviceForce({0.0, 2.0});
  EXPECT_NEAR(Fw.x(), -2.0 * m.force_scale / m.w_at_limit, 1e-12);  // pushes it to the user's left
  const ForceCommand back = m.commandForce(m.deviceForce({0.3, -1.0}));
  EXPECT_NEAR(back.v, 0.3, 1e-12);
  EXPECT_NEAR(back.w, -1.0, 1e-12);
  EXPECT_NEAR(m.deviceForce({100.0, 100.0}).norm(), m.force_max, 1e-12);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(m.deviceForce({nan, 1.0}).norm(), 0.0);
  // a pushed hand that yields moves the command the way f points (Prop. 2's premise)
  const Vec3 p = m.position({1.0, 0.0}) + m.deviceForce({0.4, 0.0}) * 0.001;
  EXPECT_GT(m.command(p).v, 1.0);
}

// Found by fuzz_ros_conversions: a force so large that its scaled components overflowed gave a NaN device
// force; it is clamped to force_max along its direction like any other.
TEST(HapticMapping, AHugeForceIsClampedNotNaN) {
  HapticMapping m;
  const Vec3 F = m.deviceForce({1e308, -1e308});
  ASSERT_TRUE(F.allFinite());
  EXPECT_NEAR(F.norm(), m.force_max, 1e-9);
  const Vec3 small = m.deviceForce({1e-3, -1e-3});
  EXPECT_NEAR(F.normalized().dot(small.normalized()), 1.0, 1e-9);  // the same direction
  EXPECT_NEAR(m.deviceForce({1e200, 0.0}).norm(), m.force_max, 1e-9);  // components finite, the norm's square not
}

TEST(HapticMapping, AxesParseAndPrint) {
  EXPECT_EQ(parseAxis("+y").index, 1);
  EXPECT_EQ(parseAxis("-x").sign, -1.0);
  EXPECT_EQ(parseAxis("z").index, 2);
  EXPECT_EQ(toString(parseAxis("-x")), "-x");
  EXPECT_THROW(parseAxis("w"), std::invalid_argument);
  EXPECT_THROW(parseAxis(""), std::invalid_argument);
}

TEST(HapticMapping, ProblemsAreNamed) {
  EXPECT_TRUE(HapticMapping{}.problems().empty());
  HapticMapping m;
  m.left = m.forward;
  m.deadband = 0.1;
  m.force_scale = 0.0;
  const auto p = m.problems();
  EXPECT_EQ(p.size(), 4u);  // same axis, both travels ≤ dead band, force scale
}
