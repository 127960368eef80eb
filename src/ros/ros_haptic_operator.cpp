#include "conav/ros/ros_haptic_operator.hpp"

#include <geometry_msgs/WrenchStamped.h>
#include <omni_msgs/OmniFeedback.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "conav/core/log.hpp"

namespace conav::ros {

ForceMessage parseForceMessage(const std::string& name) {
  if (name == "omni") return ForceMessage::OmniFeedback;
  if (name == "wrench") return ForceMessage::WrenchStamped;
  throw std::invalid_argument("force message '" + name + "' is not one of omni, wrench");
}

std::optional<rt::Vec3> parseVec3(const std::string& text) {
  std::stringstream in(text);
  std::string item;
  std::vector<double> v;
  while (std::getline(in, item, ',')) v.push_back(std::stod(item));
  if (v.size() != 3) return std::nullopt;
  return rt::Vec3{v[0], v[1], v[2]};
}

RosHapticOperator::RosHapticOperator(::ros::NodeHandle& nh, const RosHapticOptions& options)
    : options_(options),
      mapping_(options.mapping),
      stream_name_("stylus '" + options.stylus_topic + "'"),
      gate_(options.publisher, options.intruder_hold_s) {
  if (options_.force_message == ForceMessage::OmniFeedback)
    force_pub_ = nh.advertise<omni_msgs::OmniFeedback>(options_.force_topic, 10);
  else
    force_pub_ = nh.advertise<geometry_msgs::WrenchStamped>(options_.force_topic, 10);
  // Queue of 10: every message reaches onStylus (see RosPlant); the loop takes the newest.
  stylus_sub_ = nh.subscribe(options_.stylus_topic, 10, &RosHapticOperator::onStylus, this,
                             ::ros::TransportHints().tcpNoDelay());
}

void RosHapticOperator::onStylus(const ::ros::MessageEvent<const geometry_msgs::PoseStamped>& event) {
  const geometry_msgs::PoseStamped::ConstPtr& msg = event.getMessage();
  Sample& s = samples_.back();
  s.receipt = rt::Clock::now();
  const auto& p = msg->pose.position;
  s.position = rt::Vec3(p.x, p.y, p.z);
  ++cb_messages_;
  if (gate_.admit(event.getPublisherName(), s.receipt, last_detail_, sizeof last_detail_) !=
      rt::PublisherGate::Verdict::Admit) {
    s.valid = false;
    ++cb_invalid_;
  } else {
    s.valid = s.position.allFinite();
    if (!s.valid) {
      ++cb_invalid_;
      std::snprintf(last_detail_, sizeof last_detail_, "non-finite value: position [%g, %g, %g]", p.x, p.y, p.z);
    }
  }
  std::snprintf(s.frame, sizeof s.frame, "%s", msg->header.frame_id.c_str());
  rt::stampSample(s, cb_sequence_, cb_messages_, cb_invalid_, last_detail_);
  samples_.publish();
}

const rt::StreamHealth& RosHapticOperator::poll() {
  const Sample* s = rt::takeNewSample(samples_, seen_sequence_, health_);
  if (s != nullptr && s->valid) {
    position_ = s->position;
    if (options_.capture_center && !center_captured_) {
      mapping_.center = position_;
      center_captured_ = true;
      log::info("conav-ros", log::format("stylus centre captured at [%.4f, %.4f, %.4f] m", position_.x(),
                                         position_.y(), position_.z()));
    }
    if (frame_.empty() && s->frame[0] != '\0') frame_ = s->frame;  // once: no allocation afterwards
  }
  return health_;
}

void RosHapticOperator::reset(const core::Pose2& /*start*/, const core::Pose2& /*goal*/) {}

void RosHapticOperator::publishForce(const rt::Vec3& F) {
  if (options_.force_message == ForceMessage::OmniFeedback) {
    omni_msgs::OmniFeedback msg;
    msg.force.x = F.x();
    msg.force.y = F.y();
    msg.force.z = F.z();
    msg.position.x = position_.x();
    msg.position.y = position_.y();
    msg.position.z = position_.z();
    force_pub_.publish(msg);
  } else {
    geometry_msgs::WrenchStamped msg;
    msg.header.stamp = ::ros::Time::now();
    msg.header.frame_id = options_.wrench_frame.empty() ? frame_ : options_.wrench_frame;
    msg.wrench.force.x = F.x();
    msg.wrench.force.y = F.y();
    msg.wrench.force.z = F.z();
    force_pub_.publish(msg);
  }
  forces_sent_.fetch_add(1, std::memory_order_relaxed);
}

core::OperatorOutput RosHapticOperator::act(const core::OperatorInput& in) {
  publishForce(mapping_.deviceForce(in.force));
  core::OperatorOutput out;
  if (health_.received && (!options_.capture_center || center_captured_)) {
    const core::Twist c = mapping_.command(position_);
    out.command = {std::clamp(c.v, -options_.v_max, options_.v_max), std::clamp(c.w, -options_.w_max, options_.w_max)};
  }
  out.user = out.command;
  return out;
}

void RosHapticOperator::halt() { publishForce(rt::Vec3::Zero()); }

}  // namespace conav::ros
