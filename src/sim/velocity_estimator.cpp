#include "conav/sim/velocity_estimator.hpp"

#include <cmath>

namespace conav::sim {

VelocityEstimator::VelocityEstimator(double tau_s, double max_gap_s) : tau_s_(tau_s), max_gap_s_(max_gap_s) {}

void VelocityEstimator::reset() { estimate_ = VelocityEstimate{}; }

const VelocityEstimate& VelocityEstimator::update(double t_s, const core::Pose2& pose) {
  if (estimate_.samples > 0) {
    const double dt = t_s - last_t_;
    if (!(dt > 1e-6)) return estimate_;  // duplicate or out-of-order stamp
    if (dt > max_gap_s_) {
      reset();
    } else {
      const double dtheta = core::wrapAngle(pose.theta - last_.theta);
      const double mid = last_.theta + 0.5 * dtheta;
      const double v = ((pose.x - last_.x) * std::cos(mid) + (pose.y - last_.y) * std::sin(mid)) / dt;
      const double w = dtheta / dt;
      if (estimate_.samples == 1) {
        estimate_.twist = {v, w};
      } else {
        const double a = dt / (tau_s_ + dt);
        estimate_.twist.v += a * (v - estimate_.twist.v);
        estimate_.twist.w += a * (w - estimate_.twist.w);
      }
    }
  }
  ++estimate_.samples;
  last_ = pose;
  last_t_ = t_s;
  estimate_.rate = core::unicycleRate(pose, estimate_.twist);
  return estimate_;
}

}  // namespace conav::sim
