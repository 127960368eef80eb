// Poses, the unicycle model (eq. 1) and egocentric polar coordinates (Fig. 2,
// eq. 3) of "Reactive and Safe Co-Navigation with Haptic Guidance" (IROS 2023).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace conav::core {

using Vec2 = Eigen::Vector2d;

inline constexpr double kPi = 3.14159265358979323846;

/// wrapAngle's general case: std::remainder, then −π → π. Also for NaN, ±inf.
double wrapAngleRemainder(double angle);

/// Wraps an angle to (-pi, pi]. Inline, without a remainder for |a| < 3π (the
/// rollouts' and the plants' inputs): there remainder(a, 2π) is a − 2π·n with
/// n ∈ {−1, 0, 1}, and that subtraction is exact (Sterbenz), so both ways give
/// the same double for every input; tests/core/test_geometry.cpp checks it.
inline double wrapAngle(double angle) {
  constexpr double two_pi = 2.0 * kPi;
  if (angle > -kPi && angle <= kPi) return angle;
  if (angle > kPi && angle < 3.0 * kPi) return angle - two_pi;
  if (angle < -kPi && angle > -3.0 * kPi) {
    const double r = angle + two_pi;
    return r == 0.0 ? -0.0 : r;  // remainder's zero takes the sign of the angle: −2π → −0
  }
  return wrapAngleRemainder(angle);  // −π (→ π), |a| ≥ 3π, NaN, ±inf
}

/// Planar pose q = [x, y, theta]: position of the centre of the wheels' axis
/// and heading in the world frame.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Vec2 position() const { return {x, y}; }
  Vec2 heading() const;      ///< h = [cos theta, sin theta]
  Vec2 leftNormal() const;   ///< n = [-sin theta, cos theta]
  bool isFinite() const;
};

/// Unicycle command q̇_u = [v, ω] (linear m/s, angular rad/s).
struct Twist {
  double v = 0.0;
  double w = 0.0;
  bool isFinite() const;
};

/// World-frame pose rate q̇ = [ẋ, ẏ, θ̇].
struct PoseRate {
  double xdot = 0.0;
  double ydot = 0.0;
  double thetadot = 0.0;
  bool isFinite() const;
};

/// Eq. 1: q̇ = [cos θ, 0; sin θ, 0; 0, 1] · [v, ω].
PoseRate unicycleRate(const Pose2& pose, const Twist& command);

/// Eq. 8: one explicit Euler step of eq. 1, q(t+Δt) = q(t) + q̇ Δt (heading wrapped).
Pose2 unicycleStep(const Pose2& pose, const Twist& command, double dt);

/// Egocentric polar coordinates of a target pose T seen from the robot (Fig. 2):
/// los = atan2(yT − y, xT − x), r = |pT − p|, φ = wrap(θT − los), δ = wrap(θ − los).
struct Egocentric {
  double r = 0.0;
  double phi = 0.0;
  double delta = 0.0;
};

Egocentric egocentric(const Pose2& robot, const Pose2& target);

/// Eq. 3: ṙ = −v cos δ, φ̇ = (v/r) sin δ, δ̇ = (v/r) sin δ + ω (target fixed).
Egocentric egocentricRate(const Egocentric& coords, const Twist& command);

/// A circular obstacle (or any disc) in the plane.
struct Circle {
  Vec2 center = Vec2::Zero();
  double radius = 0.0;
};

/// A read-only view of contiguous elements (C++17 has no std::span).
template <class T>
struct Span {
  const T* data = nullptr;
  std::size_t size = 0;
  Span() = default;
  Span(const T* d, std::size_t n) : data(d), size(n) {}
  Span(const std::vector<T>& v) : data(v.data()), size(v.size()) {}  // NOLINT: implicit by design
  const T* begin() const { return data; }
  const T* end() const { return data + size; }
  const T& operator[](std::size_t i) const { return data[i]; }
  bool empty() const { return size == 0; }
};

/// Signed distance from a point to a circle's edge (negative inside).
double distanceToEdge(const Vec2& point, const Circle& circle);

}  // namespace conav::core
