#include "conav/core/obstacles.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace conav::core {

NearestObstacle nearestObstacle(const Vec2& point, Span<Circle> obstacles) {
  NearestObstacle best;
  best.distance = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < obstacles.size; ++i) {
    const Vec2 d = point - obstacles[i].center;
    const double centre_distance = d.norm();
    const double edge = centre_distance - obstacles[i].radius;
    if (edge < best.distance) {
      best.index = static_cast<int>(i);
      best.distance = edge;
      // At the exact centre any direction is "away"; pick +x so u_c stays a unit vector.
      best.away = centre_distance > 1e-12 ? Vec2(d / centre_distance) : Vec2(1.0, 0.0);
    }
  }
  return best;
}

HullPoint hullNearest(const Vec2& p, const Circle& a, const Circle& b) {
  const Vec2 axis = b.center - a.center;
  const double len = axis.norm();
  const double dr = b.radius - a.radius;
  HullPoint out;
  if (!(len > std::abs(dr))) {  // one disc holds the other (or they coincide): the larger is the hull
    const bool a_big = a.radius >= b.radius;
    const Circle& big = a_big ? a : b;
    const Vec2 d = p - big.center;
    const double n = d.norm();
    out.distance = n - big.radius;
    out.away = n > 1e-12 ? Vec2(d / n) : Vec2(1.0, 0.0);
    out.part = a_big ? HullPoint::ArcA : HullPoint::ArcB;
    return out;
  }
  const Vec2 e = axis / len;
  const Vec2 q = p - a.center;
  const double along = q.dot(e);
  const double lateral = std::abs(e.x() * q.y() - e.y() * q.x());
  const double s = dr / len;
  const double u_free = along + s * lateral / std::sqrt(1.0 - s * s);
  const double u = std::clamp(u_free, 0.0, len);
  out.part = u_free <= 0.0 ? HullPoint::ArcA : u_free >= len ? HullPoint::ArcB : HullPoint::Bridge;
  const Vec2 c = out.part == HullPoint::ArcA ? a.center : out.part == HullPoint::ArcB ? b.center : Vec2(a.center + u * e);
  const double r = out.part == HullPoint::ArcA ? a.radius : out.part == HullPoint::ArcB ? b.radius : a.radius + s * u;
  const Vec2 d = p - c;
  const double n = d.norm();
  out.distance = n - r;
  out.away = n > 1e-12 ? Vec2(d / n) : Vec2(-e.y(), e.x());
  return out;
}

bool isActive(const Vec2& robot, const Circle& obstacle, double detection_radius) {
  return distanceToEdge(robot, obstacle) <= detection_radius;
}

std::size_t selectActive(const Vec2& robot, Span<Circle> obstacles, double detection_radius,
                         std::vector<Circle>& out) {
  out.clear();
  for (const Circle& c : obstacles)
    if (isActive(robot, c, detection_radius)) out.push_back(c);
  return out.size();
}

bool insideAny(const Vec2& point, Span<Circle> obstacles, double inflation) {
  for (const Circle& c : obstacles)
    if (distanceToEdge(point, c) < inflation) return true;
  return false;
}

}  // namespace conav::core
