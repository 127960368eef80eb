// The hardware plant: the real Jetbot behind the Plant seam. step() publishes
// the command as geometry_msgs/Twist (linear.x = v, angular.z = ω) on
// `cmd_topic`; the pose comes from motion capture as geometry_msgs/PoseStamped
// on `pose_topic` (a VRPN/OptiTrack client, Z-up world frame), converted to
// q_r = [x, y, θ], with q̇_r estimated from consecutive poses
// (sim::VelocityEstimator). Contact is derived from the pose against the known
// obstacles (the paper's obstacles were projected on the floor).
//
// Only one publisher may drive it (rt::PublisherGate): a second one on the
// pose topic makes the stream invalid, so the watchdog stops the robot.
//
// Threads: the pose callback runs on a ROS spinner thread and hands each
// sample to the loop through a wait-free triple buffer; poll(), step() and
// state() belong to the force-loop thread; halt() may be called from any thread.
#pragma once

#include <atomic>
#include <string>

#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>

#include "conav/core/plant.hpp"
#include "conav/core/triple_buffer.hpp"
#include "conav/rt/live_input.hpp"
#include "conav/rt/obstacle_board.hpp"
#include "conav/rt/pose_conversion.hpp"
#include "conav/rt/publisher_gate.hpp"
#include "conav/rt/timing.hpp"
#include "conav/sim/velocity_estimator.hpp"

namespace conav::ros {

struct RosPlantOptions {
  std::string pose_topic = "robot/pose";
  std::string cmd_topic = "cmd_vel";
  double cmd_rate_hz = 1000.0;     ///< Twist rate (≤ the loop rate; a change to zero is sent at once)
  rt::BodyCalibration calibration;     ///< rigid body → robot reference point
  double velocity_tau_s = 0.05;    ///< q̇_r low-pass time constant
  double velocity_gap_s = 0.1;     ///< a pose gap longer than this restarts the q̇_r estimate
  bool header_stamps = true;       ///< differentiate over header stamps (else over arrival times)
  double robot_radius = 0.09;      ///< R: footprint for contact and clearance
  double v_max = 1.0;              ///< |v| clamp of every command sent
  double w_max = 10.0;             ///< |ω| clamp
  double a_max = 1.0;              ///< the robot's braking limit (m/s^2), for the guidance's stopping distance
  std::string publisher;           ///< the pose publisher to trust (its node name); empty: the first one seen
  double intruder_hold_s = 0.1;    ///< another publisher keeps the stream invalid this long after its last message
};

/// Latency of the command path inside conav-ros, per pose message.
struct CommandLatency {
  rt::Histogram receipt_to_command{1e-6, 0.2};  ///< pose message arrival → first Twist published after it
  rt::Histogram stamp_to_command{1e-6, 0.5};    ///< pose header stamp → that Twist (adds mocap + transport latency)
  rt::Histogram stamp_to_receipt{1e-6, 0.5};    ///< header stamp → arrival (clocks of both machines must agree)
};

class RosPlant final : public core::Plant, public rt::LiveInput {
 public:
  RosPlant(::ros::NodeHandle& nh, const RosPlantOptions& options, const rt::ObstacleBoard& obstacles);

  // core::Plant
  /// Hardware cannot be placed: restarts the plant clock and the q̇_r estimate.
  void reset(const core::Pose2& start) override;
  /// Publishes `command` (clamped; non-finite → zero) at cmd_rate_hz, a zero command at once.
  void step(const core::Twist& command, double dt) override;
  const core::PlantState& state() const override { return state_; }
  const char* name() const override { return "ros"; }
  double brakingDeceleration() const override { return options_.a_max; }

  // rt::LiveInput
  const char* streamName() const override { return stream_name_.c_str(); }
  const rt::StreamHealth& poll() override;

  /// Publishes a zero Twist now (clean stop).
  void halt();
  const CommandLatency& latency() const { return latency_; }
  std::uint64_t commandsSent() const { return commands_sent_.load(std::memory_order_relaxed); }
  const RosPlantOptions& options() const { return options_; }

 private:
  struct Sample {
    core::Pose2 pose;
    sim::VelocityEstimate velocity;
    bool valid = false;
    rt::Clock::time_point receipt;
    double stamp_age_s = 0.0;     ///< ros::Time::now() − header.stamp at arrival
    std::uint64_t sequence = 0;
    std::uint64_t messages = 0, invalid = 0;
    char detail[160] = {};
  };
  void onPose(const ::ros::MessageEvent<const geometry_msgs::PoseStamped>& event);
  void publish(double v, double w);

  RosPlantOptions options_;
  const rt::ObstacleBoard& obstacles_;
  std::string stream_name_;
  ::ros::Publisher cmd_pub_;
  ::ros::Subscriber pose_sub_;

  // callback side
  rt::PublisherGate gate_;
  core::TripleBuffer<Sample> samples_;
  sim::VelocityEstimator estimator_;
  std::uint64_t cb_sequence_ = 0, cb_messages_ = 0, cb_invalid_ = 0;
  char last_detail_[160] = {};
  std::atomic<bool> estimator_reset_{false};

  // loop side
  core::PlantState state_;
  rt::StreamHealth health_;
  std::uint64_t seen_sequence_ = 0;
  rt::Clock::time_point t0_;
  long steps_since_publish_ = 1 << 30;
  bool last_sent_zero_ = false;
  bool pending_latency_ = false;
  rt::Clock::time_point pending_receipt_;
  double pending_stamp_age_ = 0.0;
  CommandLatency latency_;
  std::atomic<std::uint64_t> commands_sent_{0};
};

}  // namespace conav::ros
