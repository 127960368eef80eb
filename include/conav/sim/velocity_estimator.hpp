// q̇_r from a stream of measured poses (motion capture at ~100–240 Hz): finite
// differences between consecutive samples, projected on the unicycle's body
// axes (a unicycle does not slide sideways, eq. 1, so the lateral component is
// measurement noise), each low-pass filtered with time constant τ. A gap
// longer than `max_gap_s` restarts the estimate from rest. ROS-free, no
// allocation.
#pragma once

#include "conav/core/geometry.hpp"

namespace conav::sim {

struct VelocityEstimate {
  core::Twist twist;       ///< body frame [v, ω]
  core::PoseRate rate;     ///< world frame q̇ = [v cos θ, v sin θ, ω]
  int samples = 0;         ///< samples since the last restart (the estimate is 0 until 2)
};

class VelocityEstimator {
 public:
  /// `tau_s` ≥ 0 (0: no filtering); `max_gap_s` > 0.
  VelocityEstimator(double tau_s = 0.05, double max_gap_s = 0.1);

  void reset();
  /// Feeds a pose measured at `t_s` (seconds, any fixed origin). Samples that
  /// do not advance time are ignored; a gap above max_gap_s restarts.
  const VelocityEstimate& update(double t_s, const core::Pose2& pose);
  const VelocityEstimate& estimate() const { return estimate_; }

 private:
  double tau_s_, max_gap_s_;
  VelocityEstimate estimate_;
  core::Pose2 last_;
  double last_t_ = 0.0;
};

}  // namespace conav::sim
