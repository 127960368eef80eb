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
  std::set<std::string> namespaces, marker_frames, tf_pairs;
  std::size_t marker_messages = 0, tf_messages = 0, poses = 0;
  double first_pose = -1.0, last_pose = -1.0;
  auto m_sub = nh.subscribe<visualization_msgs::MarkerArray>(markers_topic, 10, [&](const auto& msg) {
    ++marker_messages;
    for (const auto& m : msg->markers) {
      namespaces.insert(m.ns);
      marker_frames.insert(m.header.frame_id);
    }
  });
  auto tf_sub = nh.subscribe<tf2_msgs::TFMessage>("/tf", 10, [&](const auto& msg) {
    ++tf_messages;
    for (const auto& t : msg->transforms) tf_pairs.insert(t.header.frame_id + " -> " + t.child_frame_id);
  });
  auto p_sub = nh.subscribe<geometry_msgs::PoseStamped>(pose_topic, 100, [&](const auto& /*msg*/) {
    const double now = ::ros::WallTime::now().toSec();
    if (first_pose < 0) first_pose = now;
    last_pose = now;
    ++poses;
  });
  const ::ros::WallTime end = ::ros::WallTime::now() + ::ros::WallDuration(seconds);
  while (::ros::ok() && ::ros::WallTime::now() < end) ::ros::spinOnce(), ::ros::WallDuration(0.002).sleep();
  nlohmann::json j;
  j["marker_messages"] = marker_messages;
  j["namespaces"] = namespaces;
  j["marker_frames"] = marker_frames;
  j["tf_messages"] = tf_messages;
  j["tf"] = tf_pairs;
  j["sim_poses"] = poses;
  j["sim_pose_rate_hz"] = poses > 1 && last_pose > first_pose ? static_cast<double>(poses - 1) / (last_pose - first_pose) : 0.0;
  std::ofstream(out) << j.dump(2) << "\n";
  return 0;
}
