// A planned path P: poses along drivable rollouts, with cumulative arc length,
// and the projection of the robot onto it (λ_p and u_o of eq. 7).
#pragma once

#include <vector>

#include "conav/core/geometry.hpp"

namespace conav::core {

class Path {
 public:
  Path() = default;
  explicit Path(std::vector<Pose2> poses);

  /// Replaces the contents; reuses capacity, so it allocates only when growing.
  void assign(Span<Pose2> poses);
  void push_back(const Pose2& pose);
  void clear();
  void reserve(std::size_t n);

  bool empty() const { return poses_.empty(); }
  std::size_t size() const { return poses_.size(); }
  const std::vector<Pose2>& poses() const { return poses_; }
  const Pose2& operator[](std::size_t i) const { return poses_[i]; }
  const Pose2& back() const { return poses_.back(); }
  double arcLength(std::size_t i) const { return arc_[i]; }  ///< metres from the start to pose i
  double length() const { return arc_.empty() ? 0.0 : arc_.back(); }

 private:
  std::vector<Pose2> poses_;
  std::vector<double> arc_;
};

/// Closest point of the path polyline to a point.
struct PathProjection {
  bool valid = false;            ///< false for an empty path
  double distance = 0.0;         ///< λ_p
  Vec2 point = Vec2::Zero();     ///< nearest point on the path
  Vec2 toward = Vec2::Zero();    ///< u_o: unit vector from the robot toward that point (0 on the path)
  std::size_t segment = 0;       ///< nearest segment [segment, segment + 1]
  double arc = 0.0;              ///< arc length at the nearest point
};

PathProjection projectOntoPath(const Path& path, const Vec2& point);

/// Length of the path still ahead of a projection (Algorithm 2's length(P)).
double remainingLength(const Path& path, const PathProjection& projection);

}  // namespace conav::core
