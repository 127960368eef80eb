// Goal prediction (eq. 4), its extension out of obstacles (Algorithm 1,
// lines 2–5) and the local search area (lines 6–7).
#pragma once

#include "conav/core/geometry.hpp"

namespace conav::core {

/// Eq. 4: q_g = q̇_r t_ahead + q_r (heading wrapped).
Pose2 predictGoal(const Pose2& pose, const PoseRate& velocity, double t_ahead);

struct GoalPrediction {
  Pose2 goal;             ///< q_g after any extension
  Pose2 predicted;        ///< q_g of eq. 4 at the nominal t_ahead
  double t_ahead = 0.0;   ///< look-ahead actually used
  int extensions = 0;     ///< how many times Δ was added
  bool free = true;       ///< false when q_g is still inside an obstacle at max_t_ahead
};

/// Algorithm 1, lines 2–5: while an obstacle grown by `inflation` contains q_g,
/// t_ahead += step, up to max_t_ahead. A circle "contains" q_g when q_g lies
/// within `inflation` of its edge, since the planner cannot end a path there.
GoalPrediction extendGoal(const Pose2& pose, const PoseRate& velocity, double t_ahead, Span<Circle> obstacles,
                          double inflation, double step, double max_t_ahead);

/// Algorithm 1, lines 6–7: axis-aligned box around q_r and q_g grown by ε, and
/// the heading window [θ_r − ψ, θ_r + ψ] (unwrapped; samples are wrapped).
struct SearchArea {
  double xmin = 0.0, xmax = 0.0;
  double ymin = 0.0, ymax = 0.0;
  double theta_min = 0.0, theta_max = 0.0;
  bool containsPosition(const Vec2& p) const { return p.x() >= xmin && p.x() <= xmax && p.y() >= ymin && p.y() <= ymax; }
};

SearchArea searchArea(const Pose2& robot, const Pose2& goal, double epsilon, double psi);

/// planner.search_area: cover. The box grown to hold every obstacle whose
/// disc grown by `inflation` meets it, grown by `inflation + room` around the
/// disc: a way around each of them, on either side, then lies inside (with
/// room = 2R the robot passes between the grown disc and the box's edge). One
/// pass: obstacles met only by the grown box do not grow it further.
SearchArea coverObstacles(const SearchArea& area, Span<Circle> obstacles, double inflation, double room);

}  // namespace conav::core
