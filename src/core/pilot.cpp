#include "conav/core/pilot.hpp"

#include <algorithm>
#include <cmath>

namespace conav::core {

VirtualPilot::VirtualPilot(const PilotParams& params) : params_(params) {}

void VirtualPilot::reset(const Pose2& goal) {
  goal_ = goal;
  has_last_ = false;
  arrived_ = false;
  last_error_ = 0.0;
}

Twist VirtualPilot::intent(const Pose2& pose, double dt) {
  const Vec2 to_goal = goal_.position() - pose.position();
  if (arrived_ || to_goal.norm() <= params_.stop_distance) {
    arrived_ = true;
    return {0.0, 0.0};
  }
  const double error = wrapAngle(std::atan2(to_goal.y(), to_goal.x()) - pose.theta);
  const double rate = has_last_ && dt > 0.0 ? wrapAngle(error - last_error_) / dt : 0.0;
  last_error_ = error;
  has_last_ = true;
  const double w = std::clamp(params_.kp * error + params_.kd * rate, -params_.max_turn_rate, params_.max_turn_rate);
  return {params_.speed, w};
}

void ReasonableHumanOperator::reset(const Pose2& /*start*/, const Pose2& goal) { pilot_.reset(goal); }

OperatorOutput ReasonableHumanOperator::act(const OperatorInput& in) {
  OperatorOutput out;
  out.user = pilot_.intent(in.pose, in.dt);
  if (pilot_.arrived()) return out;  // stopped at the goal: no command at all
  out.command = {out.user.v + in.force.v, out.user.w + in.force.w};  // eq. 9
  return out;
}

}  // namespace conav::core
