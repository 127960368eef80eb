// conav_ros2_sim_robot: the simulated lab robot (rt::LoopbackRobot) on ROS 2's wire, the DDS counterpart of
// conav_ros_sim_robot with the same records: it integrates the geometry_msgs/msg/Twist it receives as a
// unicycle (eq. 8, 1 kHz) and publishes its pose as geometry_msgs/msg/PoseStamped at a motion-capture rate
// (sensor-data QoS), with latency (the stamp is the measurement time) and Gaussian noise. SIGUSR1 toggles
// the pose stream, SIGUSR2 sends one NaN pose.
// On SIGINT/SIGTERM: OUT/robot_twists.csv, OUT/robot_events.csv, OUT/robot_report.json.
#include <CLI/CLI.hpp>

#include <cmath>
#include <memory>
#include <string>

#include "conav/dds/dds_sim_node.hpp"
#include "conav/rt/loopback_lab.hpp"

namespace fs = std::filesystem;

namespace {

std::int64_t toNanoseconds(const builtin_interfaces_msg_dds__Time_& t) {
  return static_cast<std::int64_t>(t.sec) * 1000000000 + static_cast<std::int64_t>(t.nanosec);
}

class SimRobot final : public conav::dds::SimNodeBody {
 public:
  void addOptions(CLI::App& app) override { conav::rt::addLoopbackRobotOptions(app, options_); }
  void check() override {
    conav::dds::ddsTopicName("--pose-topic", options_.pose_topic);
    conav::dds::ddsTopicName("--cmd-topic", options_.cmd_topic);
  }

  void start(conav::dds::Participant& p, const conav::core::Params& params, const conav::io::Scenario& scenario) override {
    robot_ = std::make_unique<conav::rt::LoopbackRobot>(options_, params, scenario, conav::core::steadyClock());
    pub_ = conav::dds::Writer(p, &geometry_msgs_msg_dds__PoseStamped__desc, options_.pose_topic, conav::dds::QosProfile::SensorData);
    sub_ = std::make_unique<conav::dds::Reader>(
        p, &geometry_msgs_msg_dds__Twist__desc, options_.cmd_topic, conav::dds::QosProfile::Default,
        [this](const void* m, const std::string&) {
          const auto* t = static_cast<const geometry_msgs_msg_dds__Twist_*>(m);
          robot_->receive({t->linear.x, t->angular.z});
        });
  }

  double period() const override { return 1.0 / options_.physics_rate; }

  void tick(const conav::rt::FaultRequests& faults) override {
    robot_->tick(faults, toNanoseconds(conav::dds::timeNow()), [this](const conav::rt::LoopbackRobot::Measurement& m) {
      geometry_msgs_msg_dds__PoseStamped_ msg{};
      msg.header.stamp.sec = static_cast<std::int32_t>(m.stamp_ns / 1000000000);
      msg.header.stamp.nanosec = static_cast<std::uint32_t>(m.stamp_ns % 1000000000);
      msg.header.frame_id = const_cast<char*>(options_.frame.c_str());
      msg.pose.position = {m.pose.x, m.pose.y, 0.0};
      msg.pose.orientation = {0.0, 0.0, std::sin(0.5 * m.pose.theta), std::cos(0.5 * m.pose.theta)};
      pub_.write(&msg);
    });
  }

  void stop() override { sub_.reset(); }

  void writeFiles(const fs::path& out) override { robot_->writeFiles(out); }

 private:
  conav::rt::LoopbackRobotOptions options_;
  std::unique_ptr<conav::rt::LoopbackRobot> robot_;
  conav::dds::Writer pub_;
  std::unique_ptr<conav::dds::Reader> sub_;
};

}  // namespace

int main(int argc, char** argv) {
  SimRobot robot;
  return conav::dds::runSimNode(argc, argv, "/conav_sim_robot",
                                "conav_ros2_sim_robot: a unicycle robot behind a simulated motion-capture stream",
                                robot);
}
