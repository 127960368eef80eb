#include "conav/core/forces.hpp"

#include <cmath>

namespace conav::core {

double ForceCommand::norm() const { return std::hypot(v, w); }

double collisionForceMagnitude(double lambda_o, double lambda_a) {
  if (!(lambda_o <= lambda_a)) return 0.0;  // also 0 for NaN-free +inf (no obstacle)
  const double l = lambda_o < 0.0 ? 0.0 : lambda_o;
  return std::exp(lambda_a - l) - 1.0;
}

double obstacleForceMagnitude(double lambda_p, const GuidanceParams& g) {
  if (!(lambda_p >= g.c_min) || lambda_p > g.c_act) return 0.0;
  const double alpha = g.lambda_a / (g.c_max - g.c_min);
  const double l = lambda_p < g.c_max ? lambda_p : g.c_max;
  return std::exp(alpha * (l - g.c_min)) - 1.0;
}

Vec2 collisionForce(const Vec2& u_c, double lambda_o, double lambda_a) {
  return u_c * collisionForceMagnitude(lambda_o, lambda_a);
}

Vec2 obstacleForce(const Vec2& u_o, double lambda_p, const GuidanceParams& g) {
  return u_o * obstacleForceMagnitude(lambda_p, g);
}

ForceCommand worldToCommand(const Vec2& f, double theta, double angular_gain) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {f.x() * c + f.y() * s, angular_gain * (-f.x() * s + f.y() * c)};
}

Vec2 commandToWorld(const ForceCommand& f, double theta, double angular_gain) {
  const double c = std::cos(theta), s = std::sin(theta);
  const double fn = angular_gain != 0.0 ? f.w / angular_gain : 0.0;
  return {f.v * c - fn * s, f.v * s + fn * c};
}

}  // namespace conav::core
