// Steering by the control law: every edge of the NH-RRT* (and every stand-in
// path) is a rollout of the Park–Kuipers law, i.e. a path the unicycle drives.
#pragma once

#include <algorithm>
#include <cmath>

#include "conav/core/control_law.hpp"

namespace conav::core {

struct RolloutLimits {
  double step = 0.02;               ///< arc length per integration step (m)
  double max_length = 1.0;          ///< stop after this arc length (m)
  double max_curvature = 5.0;       ///< |κ| saturation (1/m)
  double reach_position = 0.01;     ///< "reached" when r falls below this (m)
};

struct RolloutResult {
  bool reached = false;   ///< got within reach_position of the target
  bool blocked = false;   ///< the visitor rejected a pose (collision)
  double length = 0.0;    ///< arc length driven (m)
  double heading_error = 0.0;  ///< wrap(θ_end − θ_target) when reached
  Pose2 end;              ///< last accepted pose
};

/// One arc of constant curvature κ and length ds (exact integration).
inline Pose2 advanceArc(const Pose2& p, double kappa, double ds) {
  const double dth = kappa * ds;
  double dx, dy;
  if (std::abs(dth) < 1e-9) {
    const double mid = p.theta + 0.5 * dth;
    dx = std::cos(mid) * ds;
    dy = std::sin(mid) * ds;
  } else {
    dx = (std::sin(p.theta + dth) - std::sin(p.theta)) / kappa;
    dy = (std::cos(p.theta) - std::cos(p.theta + dth)) / kappa;
  }
  return {p.x + dx, p.y + dy, wrapAngle(p.theta + dth)};
}

/// Drives the control law's geometric path from `from` toward `to`, calling
/// `visit(pose)` for every pose after `from` (return false to stop: blocked).
/// The last step is shortened so the rollout ends as close to `to` as the
/// curvature allows.
template <class Visit>
RolloutResult rollout(const Pose2& from, const Pose2& to, const ControlLawGains& gains, const RolloutLimits& lim,
                      Visit&& visit) {
  RolloutResult res;
  Pose2 pose = from;
  res.end = from;
  while (res.length < lim.max_length - 1e-12) {
    const Egocentric c = egocentric(pose, to);
    if (c.r < lim.reach_position) {
      res.reached = true;
      break;
    }
    const double kappa = std::clamp(curvature(c, gains), -lim.max_curvature, lim.max_curvature);
    const double ds = std::min({lim.step, lim.max_length - res.length, std::max(c.r, 0.25 * lim.reach_position)});
    pose = advanceArc(pose, kappa, ds);
    if (!visit(static_cast<const Pose2&>(pose))) {
      res.blocked = true;
      return res;
    }
    res.length += ds;
    res.end = pose;
  }
  if (!res.reached && egocentric(pose, to).r < lim.reach_position) res.reached = true;
  res.heading_error = wrapAngle(res.end.theta - to.theta);
  return res;
}

}  // namespace conav::core
