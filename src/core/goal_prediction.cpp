#include "conav/core/goal_prediction.hpp"

#include <algorithm>

#include "conav/core/obstacles.hpp"

namespace conav::core {

Pose2 predictGoal(const Pose2& q, const PoseRate& qd, double t_ahead) {
  return {q.x + qd.xdot * t_ahead, q.y + qd.ydot * t_ahead, wrapAngle(q.theta + qd.thetadot * t_ahead)};
}

GoalPrediction extendGoal(const Pose2& pose, const PoseRate& velocity, double t_ahead, Span<Circle> obstacles,
                          double inflation, double step, double max_t_ahead) {
  GoalPrediction g;
  g.t_ahead = t_ahead;
  g.predicted = predictGoal(pose, velocity, t_ahead);
  g.goal = g.predicted;
  while (insideAny(g.goal.position(), obstacles, inflation)) {
    if (g.t_ahead + step > max_t_ahead + 1e-12 || step <= 0.0) {
      g.free = false;
      break;
    }
    ++g.extensions;
    g.t_ahead = t_ahead + g.extensions * step;  // no accumulated rounding
    g.goal = predictGoal(pose, velocity, g.t_ahead);
  }
  return g;
}

SearchArea searchArea(const Pose2& r, const Pose2& g, double eps, double psi) {
  SearchArea a;
  a.xmin = std::min(r.x, g.x) - eps;
  a.xmax = std::max(r.x, g.x) + eps;
  a.ymin = std::min(r.y, g.y) - eps;
  a.ymax = std::max(r.y, g.y) + eps;
  a.theta_min = r.theta - psi;
  a.theta_max = r.theta + psi;
  return a;
}

SearchArea coverObstacles(const SearchArea& area, Span<Circle> obstacles, double inflation, double room) {
  SearchArea out = area;
  for (const Circle& c : obstacles) {
    const double grown = c.radius + inflation;
    const double dx = std::max({area.xmin - c.center.x(), 0.0, c.center.x() - area.xmax});
    const double dy = std::max({area.ymin - c.center.y(), 0.0, c.center.y() - area.ymax});
    if (dx * dx + dy * dy >= grown * grown) continue;  // the grown disc does not meet the box
    const double reach = grown + room;
    out.xmin = std::min(out.xmin, c.center.x() - reach);
    out.xmax = std::max(out.xmax, c.center.x() + reach);
    out.ymin = std::min(out.ymin, c.center.y() - reach);
    out.ymax = std::max(out.ymax, c.center.y() + reach);
  }
  return out;
}

}  // namespace conav::core
