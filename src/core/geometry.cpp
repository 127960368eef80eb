#include "conav/core/geometry.hpp"

#include <cmath>

namespace conav::core {

double wrapAngleRemainder(double angle) {
  if (!std::isfinite(angle)) return angle;
  double a = std::remainder(angle, 2.0 * kPi);  // in [-pi, pi]
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

Vec2 Pose2::heading() const { return {std::cos(theta), std::sin(theta)}; }
Vec2 Pose2::leftNormal() const { return {-std::sin(theta), std::cos(theta)}; }
bool Pose2::isFinite() const { return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta); }
bool Twist::isFinite() const { return std::isfinite(v) && std::isfinite(w); }
bool PoseRate::isFinite() const {
  return std::isfinite(xdot) && std::isfinite(ydot) && std::isfinite(thetadot);
}

PoseRate unicycleRate(const Pose2& pose, const Twist& command) {
  return {std::cos(pose.theta) * command.v, std::sin(pose.theta) * command.v, command.w};
}

Pose2 unicycleStep(const Pose2& pose, const Twist& command, double dt) {
  const PoseRate rate = unicycleRate(pose, command);
  return {pose.x + rate.xdot * dt, pose.y + rate.ydot * dt, wrapAngle(pose.theta + rate.thetadot * dt)};
}

Egocentric egocentric(const Pose2& robot, const Pose2& target) {
  const double dx = target.x - robot.x;
  const double dy = target.y - robot.y;
  const double los = std::atan2(dy, dx);
  return {std::hypot(dx, dy), wrapAngle(target.theta - los), wrapAngle(robot.theta - los)};
}

Egocentric egocentricRate(const Egocentric& c, const Twist& u) {
  const double s = std::sin(c.delta);
  return {-u.v * std::cos(c.delta), u.v / c.r * s, u.v / c.r * s + u.w};
}

double distanceToEdge(const Vec2& point, const Circle& circle) {
  return (point - circle.center).norm() - circle.radius;
}

}  // namespace conav::core
