// A second publisher on a topic conav-ros trusts to one node: it publishes a
// PoseStamped at 100 Hz for --seconds, then exits, and writes the steady-clock
// times of its first and last message to --out (JSON). The loopback test starts
// it mid-episode on the pose topic (docs/ros.md, "Who may drive the robot").
#include <CLI/CLI.hpp>
#include <geometry_msgs/PoseStamped.h>
#include <nlohmann/json.hpp>
#include <ros/ros.h>

#include <fstream>
#include <string>

#include "conav/rt/timing.hpp"

int main(int argc, char** argv) {
  ::ros::init(argc, argv, "conav_intruder");
  CLI::App app{"conav_ros_intruder: publishes PoseStamped at 100 Hz on a topic for a while"};
  std::string topic = "robot/pose", out;
  double seconds = 0.5, x = 0.0, y = 0.0;
  app.add_option("--topic", topic)->capture_default_str();
  app.add_option("--seconds", seconds)->capture_default_str();
  app.add_option("--x", x)->capture_default_str();
  app.add_option("--y", y)->capture_default_str();
  app.add_option("--out", out, "JSON file: first_publish_s, last_publish_s, messages (steady clock)")->required();
  CLI11_PARSE(app, argc, argv);
  ::ros::NodeHandle nh;
  ::ros::Publisher pub = nh.advertise<geometry_msgs::PoseStamped>(topic, 10);
  // Wait for conav-ros to connect, so that the first message is the first one it can see.
  const ::ros::WallTime give_up = ::ros::WallTime::now() + ::ros::WallDuration(5.0);
  while (::ros::ok() && pub.getNumSubscribers() == 0 && ::ros::WallTime::now() < give_up) ::ros::WallDuration(0.005).sleep();
  ::ros::Rate rate(100.0);
  double first = -1.0, last = -1.0;
  std::size_t messages = 0;
  const ::ros::WallTime end = ::ros::WallTime::now() + ::ros::WallDuration(seconds);
  while (::ros::ok() && ::ros::WallTime::now() < end) {
    geometry_msgs::PoseStamped p;
    p.header.stamp = ::ros::Time::now();
    p.header.frame_id = "world";
    p.pose.position.x = x;
    p.pose.position.y = y;
    p.pose.orientation.w = 1.0;
    pub.publish(p);
    last = conav::rt::seconds(conav::rt::Clock::now().time_since_epoch());
    if (first < 0.0) first = last;
    ++messages;
    rate.sleep();
  }
  nlohmann::json j;
  j["first_publish_s"] = first;
  j["last_publish_s"] = last;
  j["messages"] = messages;
  j["subscribers"] = pub.getNumSubscribers();
  std::ofstream(out) << j.dump(2) << "\n";
  return 0;
}
