// The real haptic device behind the Operator seam: a Geomagic Touch through its
// ROS driver (omni_common's omni_state: `<omni_name>/pose`, PoseStamped in
// metres; `<omni_name>/force_feedback`, omni_msgs/OmniFeedback in newtons).
// act() renders the force f of eq. 2 on the stylus (rt::HapticMapping) and returns
// the command the stylus position encodes (forward/back → v, left/right → ω).
// The person's intent q̇_u is not observable apart from the command, so
// `user` = `command`.
//
// Threads: the stylus callback runs on a ROS spinner thread (wait-free triple
// buffer to the loop); poll(), act() and halt() belong to the force-loop
// thread (halt() also once the loop has ended).
#pragma once

#include <atomic>
#include <optional>
#include <string>

#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>

#include "conav/core/operator.hpp"
#include "conav/core/triple_buffer.hpp"
#include "conav/rt/haptic_mapping.hpp"
#include "conav/rt/live_input.hpp"
#include "conav/rt/publisher_gate.hpp"

namespace conav::ros {

enum class ForceMessage { OmniFeedback, WrenchStamped };
/// "omni" | "wrench"; throws std::invalid_argument otherwise.
ForceMessage parseForceMessage(const std::string& name);
/// "X,Y,Z" (a stylus position, m); nothing when the text has not three numbers (std::stod throws on a bad one).
std::optional<rt::Vec3> parseVec3(const std::string& text);

struct RosHapticOptions {
  std::string stylus_topic = "phantom/pose";
  std::string force_topic = "phantom/force_feedback";
  ForceMessage force_message = ForceMessage::OmniFeedback;
  rt::HapticMapping mapping;
  bool capture_center = false;  ///< take the first stylus position as the neutral one
  std::string wrench_frame;     ///< WrenchStamped frame_id (empty: the stylus pose's frame)
  double v_max = 1.0;           ///< |v| clamp of the returned command
  double w_max = 10.0;          ///< |ω| clamp
  std::string publisher;        ///< the stylus publisher to trust (its node name); empty: the first one seen
  double intruder_hold_s = 0.1; ///< another publisher keeps the stream invalid this long after its last message
};

class RosHapticOperator final : public core::Operator, public rt::LiveInput {
 public:
  RosHapticOperator(::ros::NodeHandle& nh, const RosHapticOptions& options);

  // core::Operator
  void reset(const core::Pose2& start, const core::Pose2& goal) override;
  /// Publishes the force for `input.force`; returns the stylus command.
  core::OperatorOutput act(const core::OperatorInput& input) override;
  const char* name() const override { return "ros-haptic"; }

  // rt::LiveInput
  const char* streamName() const override { return stream_name_.c_str(); }
  const rt::StreamHealth& poll() override;

  /// Publishes a zero force now (clean stop); loop thread, or after the loop.
  void halt();
  const rt::HapticMapping& mapping() const { return mapping_; }
  std::uint64_t forcesSent() const { return forces_sent_.load(std::memory_order_relaxed); }

 private:
  struct Sample {
    rt::Vec3 position = rt::Vec3::Zero();
    bool valid = false;
    rt::Clock::time_point receipt;
    std::uint64_t sequence = 0, messages = 0, invalid = 0;
    char frame[64] = {};
    char detail[160] = {};
  };
  void onStylus(const ::ros::MessageEvent<const geometry_msgs::PoseStamped>& event);
  void publishForce(const rt::Vec3& force);

  RosHapticOptions options_;
  rt::HapticMapping mapping_;
  std::string stream_name_;
  ::ros::Publisher force_pub_;
  ::ros::Subscriber stylus_sub_;

  // callback side
  rt::PublisherGate gate_;
  core::TripleBuffer<Sample> samples_;
  std::uint64_t cb_sequence_ = 0, cb_messages_ = 0, cb_invalid_ = 0;
  char last_detail_[160] = {};

  // loop side
  rt::StreamHealth health_;
  std::uint64_t seen_sequence_ = 0;
  rt::Vec3 position_ = rt::Vec3::Zero();
  bool center_captured_ = false;
  std::string frame_;
  std::atomic<std::uint64_t> forces_sent_{0};
};

}  // namespace conav::ros
