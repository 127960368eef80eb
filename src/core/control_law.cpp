#include "conav/core/control_law.hpp"

#include <cmath>

#include "conav/core/steering.hpp"

namespace conav::core {

double steeringHeading(double phi, const ControlLawGains& g) { return std::atan(-g.k_phi * phi); }

double curvature(const Egocentric& c, const ControlLawGains& g) { return curvature(c, std::sin(c.delta), g); }

double curvature(const Egocentric& c, double sin_delta, const ControlLawGains& g) {
  return lawCurvature<LibmTrig>(c, sin_delta, g);
}

Twist controlLaw(const Pose2& robot, const Pose2& target, double v_max, const ControlLawGains& g) {
  const Egocentric c = egocentric(robot, target);
  if (c.r < 1e-12) return {0.0, 0.0};
  const double kappa = curvature(c, g);
  const double v = v_max / (1.0 + g.beta * std::pow(std::abs(kappa), g.lambda));
  return {v, kappa * v};
}

double poseDistance(const Pose2& from, const Pose2& to, const ControlLawGains& g) {
  const Egocentric c = egocentric(from, to);
  return std::sqrt(c.r * c.r + g.k_phi * g.k_phi * c.phi * c.phi) +
         g.k_delta * std::abs(c.delta - steeringHeading(c.phi, g));
}

}  // namespace conav::core
