#include "conav/core/obstacles.hpp"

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
