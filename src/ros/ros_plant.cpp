#include "conav/ros/ros_plant.hpp"

#include <geometry_msgs/Twist.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "conav/core/obstacles.hpp"

namespace conav::ros {

RosPlant::RosPlant(::ros::NodeHandle& nh, const RosPlantOptions& options, const rt::ObstacleBoard& obstacles)
    : options_(options),
      obstacles_(obstacles),
      stream_name_("pose '" + options.pose_topic + "'"),
      gate_(options.publisher, options.intruder_hold_s),
      estimator_(options.velocity_tau_s, options.velocity_gap_s) {
  cmd_pub_ = nh.advertise<geometry_msgs::Twist>(options_.cmd_topic, 10);
  // A queue of 10, not 1: every message reaches onPose (a NaN one too, even
  // when the spinner is late); the loop still takes only the newest. No Nagle delay.
  pose_sub_ = nh.subscribe(options_.pose_topic, 10, &RosPlant::onPose, this, ::ros::TransportHints().tcpNoDelay());
  t0_ = rt::Clock::now();
  state_.clearance = std::numeric_limits<double>::infinity();
}

void RosPlant::onPose(const ::ros::MessageEvent<const geometry_msgs::PoseStamped>& event) {
  const rt::Clock::time_point receipt = rt::Clock::now();
  const geometry_msgs::PoseStamped::ConstPtr& msg = event.getMessage();
  const bool stamped = !msg->header.stamp.isZero();
  Sample& s = samples_.back();
  s.receipt = receipt;
  s.stamp_age_s = stamped ? (::ros::Time::now() - msg->header.stamp).toSec() : 0.0;
  const auto& p = msg->pose.position;
  const auto& q = msg->pose.orientation;
  const rt::RigidBodyPose body{p.x, p.y, p.z, q.x, q.y, q.z, q.w};
  ++cb_messages_;
  s.valid = gate_.admit(event.getPublisherName(), receipt, last_detail_, sizeof last_detail_) ==
                rt::PublisherGate::Verdict::Admit &&
            rt::planarPose(body, options_.calibration, s.pose, last_detail_, sizeof last_detail_);
  if (estimator_reset_.exchange(false, std::memory_order_acq_rel)) estimator_.reset();
  if (s.valid) {
    const double t = options_.header_stamps && stamped ? msg->header.stamp.toSec() : rt::seconds(receipt - t0_);
    s.velocity = estimator_.update(t, s.pose);
  } else {
    ++cb_invalid_;  // skipped: the next valid pose differentiates against the last valid one
  }
  rt::stampSample(s, cb_sequence_, cb_messages_, cb_invalid_, last_detail_);  // with the newest invalid message's fault
  samples_.publish();
}

const rt::StreamHealth& RosPlant::poll() {
  const Sample* s = rt::takeNewSample(samples_, seen_sequence_, health_);
  if (s != nullptr && s->valid) {
    state_.pose = s->pose;
    state_.velocity = s->velocity.rate;
    state_.twist = s->velocity.twist;
    pending_latency_ = true;
    pending_receipt_ = s->receipt;
    pending_stamp_age_ = s->stamp_age_s;
  }
  // Contact against the current obstacles (projected, so the pose is all we have).
  double clearance = std::numeric_limits<double>::infinity();
  if (health_.received) {
    for (const core::Circle& c : obstacles_.current())
      clearance = std::min(clearance, core::distanceToEdge(state_.pose.position(), c) - options_.robot_radius);
  }
  state_.clearance = clearance;
  state_.collided = clearance < 0.0;
  state_.t = rt::seconds(rt::Clock::now() - t0_);
  return health_;
}

void RosPlant::reset(const core::Pose2& /*start*/) {
  t0_ = rt::Clock::now();
  steps_since_publish_ = 1 << 30;  // the first step publishes
  estimator_reset_.store(true, std::memory_order_release);
  state_.t = 0.0;
}

void RosPlant::publish(double v, double w) {
  geometry_msgs::Twist msg;
  msg.linear.x = v;
  msg.angular.z = w;
  cmd_pub_.publish(msg);
  commands_sent_.fetch_add(1, std::memory_order_relaxed);
}

void RosPlant::step(const core::Twist& command, double dt) {
  double v = command.v, w = command.w;
  if (!std::isfinite(v) || !std::isfinite(w)) v = w = 0.0;
  v = std::clamp(v, -options_.v_max, options_.v_max);
  w = std::clamp(w, -options_.w_max, options_.w_max);
  const bool zero = v == 0.0 && w == 0.0;
  // Every n-th step at cmd_rate_hz (count-based: no phase jitter); a change to zero at once.
  const double n = std::max(1.0, std::round(1.0 / (dt * options_.cmd_rate_hz)));
  ++steps_since_publish_;
  if ((zero && !last_sent_zero_) || static_cast<double>(steps_since_publish_) >= n) {
    publish(v, w);
    last_sent_zero_ = zero;
    steps_since_publish_ = 0;
    if (pending_latency_) {
      const rt::Clock::time_point sent = rt::Clock::now();
      const double r = rt::seconds(sent - pending_receipt_);
      latency_.receipt_to_command.add(r);
      if (pending_stamp_age_ != 0.0) {
        latency_.stamp_to_command.add(r + pending_stamp_age_);
        latency_.stamp_to_receipt.add(pending_stamp_age_);
      }
      pending_latency_ = false;
    }
  }
}

void RosPlant::halt() { publish(0.0, 0.0); }

}  // namespace conav::ros
