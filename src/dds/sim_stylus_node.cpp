// conav_ros2_sim_stylus: the virtual pilot's hand on a simulated Geomagic Touch (rt::LoopbackHand) on ROS 2's
// wire, the DDS counterpart of conav_ros_sim_stylus with the same records: it publishes the stylus tip
// (geometry_msgs/msg/PoseStamped, m, sensor-data QoS) at 1 kHz and listens to the feedback force
// (geometry_msgs/msg/WrenchStamped or omni_msgs/msg/OmniFeedback, N) and to the robot pose the pilot watches.
// SIGUSR1 toggles the stylus stream, SIGUSR2 sends one NaN. On SIGINT/SIGTERM: OUT/stylus_forces.csv,
// OUT/stylus_events.csv.
#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "conav/dds/dds_sim_node.hpp"
#include "conav/rt/loopback_lab.hpp"
#include "conav/rt/pose_conversion.hpp"

namespace fs = std::filesystem;
using conav::rt::Vec3;

namespace {

class Hand final : public conav::dds::SimNodeBody {
 public:
  void addOptions(CLI::App& app) override {
    cli_.options.force_msg = "wrench";  // conav-ros2's default
    conav::rt::addLoopbackHandOptions(app, cli_);
  }
  void check() override {
    options_ = conav::rt::parseLoopbackHand(cli_);
    for (const auto* t : {&options_.stylus_topic, &options_.force_topic, &options_.pose_topic})
      conav::dds::ddsTopicName("topic", *t);
  }

  void start(conav::dds::Participant& p, const conav::core::Params& params, const conav::io::Scenario& scenario) override {
    using conav::dds::QosProfile;
    hand_ = std::make_unique<conav::rt::LoopbackHand>(options_, params, scenario, conav::core::steadyClock());
    pub_ = conav::dds::Writer(p, &geometry_msgs_msg_dds__PoseStamped__desc, options_.stylus_topic, QosProfile::SensorData);
    const bool omni = options_.force_msg == "omni";
    force_sub_ = std::make_unique<conav::dds::Reader>(
        p, omni ? &omni_msgs_msg_dds__OmniFeedback__desc : &geometry_msgs_msg_dds__WrenchStamped__desc, options_.force_topic,
        QosProfile::Default, [this, omni](const void* m, const std::string&) {
          const geometry_msgs_msg_dds__Vector3_& f =
              omni ? static_cast<const omni_msgs_msg_dds__OmniFeedback_*>(m)->force
                   : static_cast<const geometry_msgs_msg_dds__WrenchStamped_*>(m)->wrench.force;
          hand_->receiveForce({f.x, f.y, f.z});
        });
    pose_sub_ = std::make_unique<conav::dds::Reader>(
        p, &geometry_msgs_msg_dds__PoseStamped__desc, options_.pose_topic, QosProfile::SensorData,
        [this](const void* m, const std::string&) {
          const auto& pose = static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(m)->pose;
          const auto& q = pose.orientation;
          hand_->receiveRobot({pose.position.x, pose.position.y, conav::rt::yawOf(q.x, q.y, q.z, q.w)});
        });
  }

  double period() const override { return 1.0 / options_.rate; }

  void tick(const conav::rt::FaultRequests& faults) override {
    hand_->tick(faults, [this](const Vec3& tip) {
      geometry_msgs_msg_dds__PoseStamped_ msg{};
      msg.header.stamp = conav::dds::timeNow();
      msg.header.frame_id = const_cast<char*>(options_.frame.c_str());
      msg.pose.position = {tip.x(), tip.y(), tip.z()};
      msg.pose.orientation.w = 1.0;
      pub_.write(&msg);
    });
  }

  void stop() override {
    force_sub_.reset();
    pose_sub_.reset();
  }

  void writeFiles(const fs::path& out) override { hand_->writeFiles(out); }

 private:
  conav::rt::LoopbackHandCli cli_;  // conav-ros2's defaults: centre 0,0,0, +y forward, -x left
  conav::rt::LoopbackHandOptions options_;
  std::unique_ptr<conav::rt::LoopbackHand> hand_;
  conav::dds::Writer pub_;
  std::unique_ptr<conav::dds::Reader> force_sub_, pose_sub_;
};

}  // namespace

int main(int argc, char** argv) {
  Hand hand;
  return conav::dds::runSimNode(argc, argv, "/conav_sim_stylus",
                                "conav_ros2_sim_stylus: the virtual pilot's hand on a simulated Geomagic Touch", hand);
}
