#include "conav/sim/operator_models.hpp"

#include <algorithm>
#include <cmath>

namespace conav::sim {

double drawExGaussian(core::Random& rng, double mu, double sigma, double tau) {
  const double z = rng.gaussian();
  const double e = -std::log(1.0 - rng.uniform());  // Exp(1) by inversion; 1 − U lies in (0, 1]
  return mu + sigma * z + tau * e;
}

double drawReactionTime(core::Random& rng, const core::StylusParams& s) {
  if (s.reaction == core::ReactionModel::Fixed) return s.reaction_delay;
  return std::clamp(drawExGaussian(rng, s.reaction_mu, s.reaction_sigma, s.reaction_tau), 0.0, kMaxReactionTime);
}

double signalDependentNoise(core::Random& rng, double u, double k) {
  if (!(k > 0.0)) return u;
  return u + k * std::abs(u) * rng.gaussian();
}

HandImpedance drawImpedance(core::Random& rng, const core::StylusParams& s) {
  if (!(s.hand_stiffness_max > 0.0)) return {s.hand_stiffness, s.hand_damping};
  const double g = rng.uniform();
  return {s.hand_stiffness_min + g * (s.hand_stiffness_max - s.hand_stiffness_min),
          s.hand_damping_min + g * (s.hand_damping_max - s.hand_damping_min)};
}

IntermittentClock::IntermittentClock(double min_interval, double max_interval, double dt)
    : min_(min_interval), max_(max_interval), dt_(dt) {}

bool IntermittentClock::tick(core::Random& rng) {
  if (continuous()) return true;
  if (remaining_ > 0 && --remaining_ > 0) return false;
  // Whole steps: the interval of a re-plan at step k ends at step k + round(I / dt).
  remaining_ = std::max(1L, std::lround(rng.uniform(min_, max_) / dt_));
  return true;
}

AdversaryClock::AdversaryClock(double rate, double duration, double dt)
    : start_probability_(rate > 0.0 ? -std::expm1(-rate * dt) : 0.0), steps_(std::max(1L, std::lround(duration / dt))) {}

bool AdversaryClock::tick(core::Random& rng) {
  if (remaining_ > 0) {
    --remaining_;
    return false;
  }
  if (!(start_probability_ > 0.0) || rng.uniform() >= start_probability_) return false;
  remaining_ = steps_;
  return true;
}

core::Twist headFor(const core::Pose2& pose, const core::Vec2& target, const core::PilotParams& pilot) {
  const double bearing = std::atan2(target.y() - pose.y, target.x() - pose.x);
  const double error = std::remainder(bearing - pose.theta, 2.0 * 3.14159265358979323846);
  return {pilot.speed, std::clamp(pilot.kp * error, -pilot.max_turn_rate, pilot.max_turn_rate)};
}

}  // namespace conav::sim
