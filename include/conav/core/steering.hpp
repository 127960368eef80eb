// Steering by the control law: every edge of the NH-RRT* (and every stand-in
// path) is a rollout of the Park–Kuipers law, i.e. a path the unicycle drives.
#pragma once

#include <algorithm>
#include <cmath>

#include "conav/core/control_law.hpp"
#include "conav/core/fast_trig.hpp"

namespace conav::core {

struct RolloutLimits {
  double step = 0.02;               ///< arc length per integration step (m)
  double max_length = 1.0;          ///< stop after this arc length (m)
  double max_curvature = 5.0;       ///< |κ| saturation (1/m)
  double reach_position = 0.01;     ///< "reached" when r falls below this (m)
  /// Arc length over which the law's curvature is held (m; planner.law_step): the law is evaluated once per
  /// law step and the arc checked every `step` along it. At most `step` (0, the default): once per step.
  double law_step = 0.0;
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

/// advanceArc with the heading's cosine and sine carried from the step before (updated here), so that a
/// step needs no sine or cosine: with Δθ = κ·ds, the chord is ds·(sinc Δθ·h + ((cos Δθ − 1)/Δθ)·n) for the
/// heading h = (c, s) and its normal, and (c, s) turns by the rotation (cos Δθ, sin Δθ). For |Δθ| ≤ 0.1 (every
/// step of a rollout with |κ| ≤ 5 /m and ds ≤ 2 cm) both factors are their Taylor series to x⁸, whose
/// remainder (< 3e-18) is below a double's resolution; larger turns use sin and cos.
CONAV_FAST_INLINE Pose2 advanceArcCarried(const Pose2& p, double& c, double& s, double kappa, double ds) {
  const double dth = kappa * ds;
  double sinc, cm1;  // sin(Δθ)/Δθ and (cos(Δθ) − 1)/Δθ
  if (std::abs(dth) <= 0.1) {
    const double x2 = dth * dth;
    sinc = 1.0 + x2 * (-1.0 / 6 + x2 * (1.0 / 120 + x2 * (-1.0 / 5040 + x2 * (1.0 / 362880))));
    cm1 = dth * (-0.5 + x2 * (1.0 / 24 + x2 * (-1.0 / 720 + x2 * (1.0 / 40320 + x2 * (-1.0 / 3628800)))));
  } else {
    sinc = std::sin(dth) / dth;
    cm1 = (std::cos(dth) - 1.0) / dth;
  }
  const Pose2 next{p.x + ds * (c * sinc + s * cm1), p.y + ds * (s * sinc - c * cm1), wrapAngle(p.theta + dth)};
  const double sn = sinc * dth, cm = cm1 * dth;  // sin Δθ, cos Δθ − 1
  const double c1 = c + (c * cm - s * sn), s1 = s + (s * cm + c * sn);
  c = c1;
  s = s1;
  return next;
}

/// The control law's curvature (control_law.hpp) with the steering heading's atan taken from `Trig`:
/// lawCurvature<LibmTrig> is curvature(coords, sin_delta, gains), the same expression, bit for bit.
template <class Trig>
double lawCurvature(const Egocentric& c, double sin_delta, const ControlLawGains& g) {
  const double kp = g.k_phi * c.phi;
  const double bracket =
      g.k_delta * (c.delta - Trig::atan(-g.k_phi * c.phi)) + (1.0 + g.k_phi / (1.0 + kp * kp)) * sin_delta;
  return -bracket / c.r;
}

/// The longest arc a rollout holds the law's curvature for, per metre of distance to the target (law_step).
inline constexpr double kLawHoldPerRange = 0.1;

/// Drives the control law's geometric path from `from` toward `to`, calling
/// `visit(pose)` for every pose after `from` (return false to stop: blocked).
/// The last step is shortened so the rollout ends as close to `to` as the
/// curvature allows. Per step one atan2 (the line of sight) and one atan (the
/// law's steering heading): sin δ comes from the carried heading,
/// sin δ = (sin θ·dx − cos θ·dy)/r, and the arc from advanceArcCarried. `Trig` computes both inverse
/// tangents (fast_trig.hpp): LibmTrig, the default, or FastTrig (planner.fast_trig).
///
/// With lim.law_step > lim.step the curvature is held for a law step (a zero-order hold, as a controller
/// sampled every law_step of arc would drive), but for at most kLawHoldPerRange·r, since the law's curvature
/// (∝ 1/r) changes fastest near the target: the arc is cut into equal pieces of at most `step`, each visited,
/// and the law is evaluated again after the held arc or where a piece ends within reach of `to`. The law's
/// inverse tangents and divisions (most of a step's time) then come once per held arc instead of once per piece.
template <class Trig = LibmTrig, class Visit>
RolloutResult rollout(const Pose2& from, const Pose2& to, const ControlLawGains& gains, const RolloutLimits& lim,
                      Visit&& visit) {
  RolloutResult res;
  Pose2 pose = from;
  res.end = from;
  double c = std::cos(from.theta), s = std::sin(from.theta);
  auto range = [&](double& dx, double& dy) {
    dx = to.x - pose.x;
    dy = to.y - pose.y;
    return std::sqrt(dx * dx + dy * dy);
  };
  // One arc of curvature κ and length ds, its end visited: false (and blocked) when the visitor rejects it.
  auto piece = [&](double kappa, double ds) {
    pose = advanceArcCarried(pose, c, s, kappa, ds);
    if (!visit(static_cast<const Pose2&>(pose))) {
      res.blocked = true;
      return false;
    }
    res.length += ds;
    res.end = pose;
    return true;
  };
  double dx = 0.0, dy = 0.0;
  while (res.length < lim.max_length - 1e-12) {
    const double r = range(dx, dy);
    if (r < lim.reach_position) {
      res.reached = true;
      break;
    }
    const double los = Trig::atan2(dy, dx);
    const Egocentric e{r, wrapAngle(to.theta - los), wrapAngle(pose.theta - los)};
    const double kappa =
        std::clamp(lawCurvature<Trig>(e, (s * dx - c * dy) / r, gains), -lim.max_curvature, lim.max_curvature);
    if (lim.law_step > lim.step) {
      const double held = std::min({lim.law_step, std::max(lim.step, kLawHoldPerRange * r),
                                    lim.max_length - res.length, std::max(r, 0.25 * lim.reach_position)});
      const int pieces = std::max(1, static_cast<int>(std::ceil(held / lim.step - 1e-9)));
      const double ds = held / pieces;
      const double reach2 = lim.reach_position * lim.reach_position;
      for (int k = 0; k < pieces; ++k) {
        if (!piece(kappa, ds)) return res;
        const double ex = to.x - pose.x, ey = to.y - pose.y;
        if (ex * ex + ey * ey < reach2) break;  // reached: the loop's test ends the rollout here
      }
      continue;
    }
    const double ds = std::min({lim.step, lim.max_length - res.length, std::max(r, 0.25 * lim.reach_position)});
    if (!piece(kappa, ds)) return res;
  }
  if (!res.reached && range(dx, dy) < lim.reach_position) res.reached = true;
  res.heading_error = wrapAngle(res.end.theta - to.theta);
  return res;
}

}  // namespace conav::core
