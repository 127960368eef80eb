// Active obstacles (Assumption 1) and the nearest obstacle edge (λ_o, u_c).
#pragma once

#include <vector>

#include "conav/core/geometry.hpp"

namespace conav::core {

/// The nearest obstacle edge seen from a point: λ_o and u_c of eq. 6.
struct NearestObstacle {
  int index = -1;                 ///< index into the obstacle list, −1 if none
  double distance = 0.0;          ///< λ_o: centre-to-edge distance (negative inside), +inf if none
  Vec2 away = Vec2::Zero();       ///< u_c: unit vector from the obstacle's centre to the point
};

NearestObstacle nearestObstacle(const Vec2& point, Span<Circle> obstacles);

/// Assumption 1: an obstacle is active when its edge is within d of the robot centre.
bool isActive(const Vec2& robot, const Circle& obstacle, double detection_radius);

/// Writes the active obstacles into `out` (cleared first; no allocation while
/// its capacity suffices) and returns how many there are.
std::size_t selectActive(const Vec2& robot, Span<Circle> obstacles, double detection_radius,
                         std::vector<Circle>& out);

/// True when the point lies inside any circle grown by `inflation`.
bool insideAny(const Vec2& point, Span<Circle> obstacles, double inflation);

}  // namespace conav::core
