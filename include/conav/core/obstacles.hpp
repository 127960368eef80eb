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

/// The nearest point of the convex hull of two discs `a` and `b`, seen from a
/// point: eq. 6's λ_o (signed distance to the hull's edge) and u_c (the unit
/// vector from that point to the query point: the hull's outward normal), and
/// which part of the hull's edge it lies on.
struct HullPoint {
  enum Part { ArcA, ArcB, Bridge };
  double distance = 0.0;
  Vec2 away = Vec2::Zero();
  Part part = ArcA;
};

/// The hull of two discs is the union of the discs centred on the segment
/// a → b whose radius runs linearly from r_a to r_b, so the distance is
/// min over u ∈ [0, L] of |p − c(u)| − r(u), convex in u, with the
/// closed-form minimiser u* = x + s·y/√(1 − s²) (x, y the point's axial and
/// lateral offsets from c_a, s = (r_b − r_a)/L, L = |c_b − c_a|) clamped to
/// [0, L]: u* = 0 is a's arc, L is b's arc, between them the tangent segment
/// (the bridge). A disc that holds the other is the hull. Inside the hull the
/// distance is negative (not the exact depth) and u_c points from the axis to
/// the point, out of the gap between the discs.
HullPoint hullNearest(const Vec2& point, const Circle& a, const Circle& b);

/// Edge-to-edge gap between two discs (negative when they overlap).
inline double edgeGap(const Circle& a, const Circle& b) { return (a.center - b.center).norm() - a.radius - b.radius; }

/// Assumption 1: an obstacle is active when its edge is within d of the robot centre.
bool isActive(const Vec2& robot, const Circle& obstacle, double detection_radius);

/// Writes the active obstacles into `out` (cleared first; no allocation while
/// its capacity suffices) and returns how many there are.
std::size_t selectActive(const Vec2& robot, Span<Circle> obstacles, double detection_radius,
                         std::vector<Circle>& out);

/// True when the point lies inside any circle grown by `inflation`.
bool insideAny(const Vec2& point, Span<Circle> obstacles, double inflation);

}  // namespace conav::core
