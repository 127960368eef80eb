// The Park–Kuipers pose-to-pose control law (the paper's [21]) and the
// non-holonomic pose distance of eq. 5.
#pragma once

#include "conav/core/geometry.hpp"

namespace conav::core {

/// Gains of the control law. kφ = 6 and kδ = 3 are the paper's (Section III);
/// β and λ shape the curvature-dependent speed v = v_max / (1 + β|κ|^λ) as in
/// Park & Kuipers' public implementations.
struct ControlLawGains {
  double k_phi = 6.0;
  double k_delta = 3.0;
  double beta = 0.4;
  double lambda = 2.0;
};

/// Steering heading δ* = atan(−kφ φ) (Section III, below eq. 5).
double steeringHeading(double phi, const ControlLawGains& gains);

/// Curvature of the control law:
/// κ = −(1/r)·[kδ(δ − atan(−kφ φ)) + (1 + kφ/(1+(kφ φ)²))·sin δ].
double curvature(const Egocentric& coords, const ControlLawGains& gains);
/// The same with sin δ given (a rollout knows it from its carried heading without a sine).
double curvature(const Egocentric& coords, double sin_delta, const ControlLawGains& gains);

/// Full control law: v = v_max / (1 + β|κ|^λ), ω = κ v, from robot to target.
Twist controlLaw(const Pose2& robot, const Pose2& target, double v_max, const ControlLawGains& gains);

/// Eq. 5, measured from `from` (the pose that drives) to `to` (the target):
/// Dist(q → T) = sqrt(r² + kφ² φ²) + kδ |δ − δ*|. Asymmetric.
double poseDistance(const Pose2& from, const Pose2& to, const ControlLawGains& gains);

}  // namespace conav::core
