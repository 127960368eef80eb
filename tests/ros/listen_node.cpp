// Listens to what conav-ros shows the lab for --seconds (or until SIGINT) and
// writes what it saw as JSON: the MarkerArray's namespaces and frame, the TF
// frames, and the simulated pose's message count and rate. The loopback test
// checks the documented namespaces against it.
#include <CLI/CLI.hpp>
#include <geometry_msgs/PoseStamped.h>
#include <nlohmann/json.hpp>
#include <ros/ros.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <fstream>
#include <map>
#include <set>
#include <string>

#include "../support/listen_record.hpp"

int main(int argc, char** argv) {
  ::ros::init(argc, argv, "conav_listen");
  CLI::App app{"conav_ros_listen: records what conav-ros publishes for RViz and the lab"};
  std::string out, markers_topic = "conav/markers", pose_topic = "conav/sim_pose";
  double seconds = 10.0;
  app.add_option("--out", out)->required();
  app.add_option("--markers-topic", markers_topic)->capture_default_str();
  app.add_option("--pose-topic", pose_topic)->capture_default_str();
  app.add_option("--seconds", seconds)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  ::ros::NodeHandle nh;
  conav::test::ListenRecord r;
  auto m_sub = nh.subscribe<visualization_msgs::MarkerArray>(markers_topic, 10, [&](const auto& msg) {
    ++r.marker_messages;
    for (const auto& m : msg->markers) {
      r.namespaces.insert(m.ns);
      r.marker_frames.insert(m.header.frame_id);
    }
  });
  auto tf_sub = nh.subscribe<tf2_msgs::TFMessage>("/tf", 10, [&](const auto& msg) {
    ++r.tf_messages;
    for (const auto& t : msg->transforms) r.tf_pairs.insert(t.header.frame_id + " -> " + t.child_frame_id);
  });
  auto p_sub = nh.subscribe<geometry_msgs::PoseStamped>(pose_topic, 100, [&](const auto& /*msg*/) {
    const double now = ::ros::WallTime::now().toSec();
    r.addPose(now);
  });
  const ::ros::WallTime end = ::ros::WallTime::now() + ::ros::WallDuration(seconds);
  while (::ros::ok() && ::ros::WallTime::now() < end) ::ros::spinOnce(), ::ros::WallDuration(0.002).sleep();
  r.write(out);
  return 0;
}
