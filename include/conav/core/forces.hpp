// The collision force f_c (eq. 6), the obstacle force f_o (eq. 7), the total
// force (eq. 2) and the world-to-command mapping (ours: the paper leaves it open).
#pragma once

#include "conav/core/geometry.hpp"
#include "conav/core/params.hpp"

namespace conav::core {

/// A force in command space, f = [f_v, f_ω].
struct ForceCommand {
  double v = 0.0;
  double w = 0.0;
  double norm() const;
};

/// Eq. 6 magnitude: e^{λ_a − λ_o} − 1 for λ_o ≤ λ_a, else 0. λ_o below 0
/// (inside the obstacle) is treated as 0, which keeps the bound e^{λ_a} − 1.
double collisionForceMagnitude(double lambda_o, double lambda_a);

/// Eq. 7 magnitude with α = λ_a/(C_max − C_min): e^{α(λ_p − C_min)} − 1 on
/// [C_min, C_max], held at its C_max value on (C_max, C_act], 0 otherwise.
double obstacleForceMagnitude(double lambda_p, const GuidanceParams& params);

/// f_c = u_c · eq. 6 (world frame).
Vec2 collisionForce(const Vec2& u_c, double lambda_o, double lambda_a);

/// f_o = u_o · eq. 7 (world frame), u_o pointing from the robot toward the path.
Vec2 obstacleForce(const Vec2& u_o, double lambda_p, const GuidanceParams& params);

/// World force F → command space: f_v = F·h, f_ω = gain · F·n with h the
/// heading and n its left normal (forward/back ↔ v, left/right ↔ ω).
ForceCommand worldToCommand(const Vec2& force, double theta, double angular_gain);

/// The inverse, for drawing: F = f_v·h + (f_ω / gain)·n (the n part is 0 when the gain is 0).
Vec2 commandToWorld(const ForceCommand& f, double theta, double angular_gain);

}  // namespace conav::core
