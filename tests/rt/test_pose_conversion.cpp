#include "conav/rt/pose_conversion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

using namespace conav::rt;
using conav::core::kPi;
using conav::core::Pose2;

namespace {
RigidBodyPose aboutZ(double x, double y, double yaw) {
  return {x, y, 0.05, 0.0, 0.0, std::sin(yaw / 2), std::cos(yaw / 2)};
}
}  // namespace

TEST(PoseConversion, YawOfARotationAboutZ) {
  for (double yaw : {0.0, 0.3, -1.2, 2.9, -2.9}) {
    const RigidBodyPose b = aboutZ(0, 0, yaw);
    EXPECT_NEAR(yawOf(b.qx, b.qy, b.qz, b.qw), yaw, 1e-12) << yaw;
  }
  EXPECT_NEAR(std::abs(yawOf(0, 0, 1, 0)), kPi, 1e-12);
}

TEST(PoseConversion, AQuaternionThatIsNotUnitIsNormalisedFirst) {
  const RigidBodyPose b = aboutZ(0, 0, 0.7);
  EXPECT_NEAR(yawOf(3 * b.qx, 3 * b.qy, 3 * b.qz, 3 * b.qw), 0.7, 1e-12);
}

TEST(PoseConversion, TiltDoesNotChangeTheHeading) {
  // yaw 0.5 then a small roll (a robot on a slightly uneven floor)
  const double cy = std::cos(0.25), sy = std::sin(0.25), cr = std::cos(0.02), sr = std::sin(0.02);
  const RigidBodyPose b{0, 0, 0, cy * sr, sy * sr, sy * cr, cy * cr};
  EXPECT_NEAR(yawOf(b.qx, b.qy, b.qz, b.qw), 0.5, 1e-3);
}

TEST(PoseConversion, PlanarPoseAppliesTheCalibration) {
  Pose2 p;
  ASSERT_TRUE(planarPose(aboutZ(1.0, 2.0, 0.0), {kPi / 2, 0.05}, p));
  EXPECT_NEAR(p.theta, kPi / 2, 1e-12);
  EXPECT_NEAR(p.x, 1.0, 1e-12);   // 5 cm along the (rotated) heading: +y
  EXPECT_NEAR(p.y, 2.05, 1e-12);
}

TEST(PoseConversion, NonFiniteValuesAndZeroQuaternionsAreRejectedWithAReason) {
  Pose2 p{7, 8, 0.1};
  char why[160] = {};
  RigidBodyPose b = aboutZ(1, 2, 0);
  b.px = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(planarPose(b, {}, p, why, sizeof why));
  EXPECT_NE(std::string(why).find("non-finite"), std::string::npos) << why;
  EXPECT_NE(std::string(why).find("nan"), std::string::npos) << why;
  EXPECT_EQ(p.x, 7.0);  // untouched
  b = aboutZ(1, 2, 0);
  b.qw = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(planarPose(b, {}, p, why, sizeof why));
  const RigidBodyPose lost{1, 2, 0, 0, 0, 0, 0};
  EXPECT_FALSE(planarPose(lost, {}, p, why, sizeof why));
  EXPECT_NE(std::string(why).find("zero quaternion"), std::string::npos) << why;
  EXPECT_FALSE(planarPose(lost, {}, p));  // no reason buffer: fine
}

// Found by fuzz_ros_conversions: a non-finite calibration (e.g. `--yaw-offset nan`) or a position so large
// that the axle offset overflows it gave a non-finite q_r; both are rejected with a reason.
TEST(PoseConversion, NoFinitePoseIsRejected) {
  Pose2 p{7, 8, 0.1};
  char why[160] = {};
  EXPECT_FALSE(planarPose(aboutZ(1, 2, 0), {std::numeric_limits<double>::quiet_NaN(), 0.0}, p, why, sizeof why));
  EXPECT_NE(std::string(why).find("no finite pose"), std::string::npos) << why;
  EXPECT_EQ(p.x, 7.0);  // untouched
  EXPECT_FALSE(planarPose(aboutZ(1.7e308, 0, 0), {0.0, 1.7e308}, p, why, sizeof why));
  EXPECT_TRUE(planarPose(aboutZ(1, 2, 0), {0.1, 0.05}, p, why, sizeof why));
}
