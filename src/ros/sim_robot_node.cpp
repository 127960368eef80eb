// conav_ros_sim_robot: the simulated lab robot of the loopback tests. It
// integrates the geometry_msgs/Twist it receives as a unicycle (eq. 8, 1 kHz)
// and publishes its pose as geometry_msgs/PoseStamped at a motion-capture rate,
// with latency (the header stamp is the measurement time) and Gaussian noise.
//
// Fault injection by signal: SIGUSR1 toggles the pose stream off and on,
// SIGUSR2 makes the next published pose carry a NaN. On SIGINT/SIGTERM it
// writes OUT/robot_twists.csv (every Twist received: steady-clock time, v, ω),
// OUT/robot_events.csv (pause/resume/NaN times, steady clock) and
// OUT/robot_report.json (true minimum clearance, collision, final pose), then exits.
#include <CLI/CLI.hpp>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nlohmann/json.hpp>
#include <ros/ros.h>

#include <cmath>
#include <deque>
#include <fstream>
#include <limits>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "conav/core/obstacles.hpp"
#include "conav/ros/sim_node.hpp"

namespace fs = std::filesystem;
using conav::ros::steadyNow;

namespace {

struct RobotOptions {
  std::string pose_topic = "robot/pose", cmd_topic = "cmd_vel", frame = "world";
  double mocap_rate = 120.0, latency = 0.005, noise_pos = 0.0005, noise_yaw = 0.002, physics_rate = 1000.0;
  std::uint64_t seed = 1;
};

void addRobotOptions(CLI::App& app, RobotOptions& o) {
  app.add_option("--pose-topic", o.pose_topic)->capture_default_str();
  app.add_option("--cmd-topic", o.cmd_topic)->capture_default_str();
  app.add_option("--frame", o.frame, "header.frame_id of the poses")->capture_default_str();
  app.add_option("--mocap-rate", o.mocap_rate, "pose publish rate (Hz)")->capture_default_str();
  app.add_option("--latency", o.latency, "motion-capture latency (s): a pose is published this long after it is measured")
      ->capture_default_str();
  app.add_option("--noise-pos", o.noise_pos, "position noise, standard deviation (m)")->capture_default_str();
  app.add_option("--noise-yaw", o.noise_yaw, "heading noise, standard deviation (rad)")->capture_default_str();
  app.add_option("--physics-rate", o.physics_rate, "integration rate (Hz)")->capture_default_str();
  app.add_option("--seed", o.seed, "noise seed")->capture_default_str();
}

/// The Twists received (steady-clock time, v, ω), and the latest one, which drives the robot.
class CommandInbox {
 public:
  CommandInbox() { twists_.reserve(1 << 18); }
  void receive(double t, double v, double w) {
    std::lock_guard<std::mutex> lock(mutex_);
    command_ = {v, w};
    twists_.push_back({t, v, w});
  }
  conav::core::Twist latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return command_;
  }
  std::size_t count() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return twists_.size();
  }
  void write(const fs::path& file) const {
    std::lock_guard<std::mutex> lock(mutex_);
    conav::ros::writeCsv(file, "t,v,w", [&](std::ostream& f) {
      for (const auto& r : twists_) f << r.t << ',' << r.v << ',' << r.w << '\n';
    });
  }

 private:
  struct Record {
    double t, v, w;
  };
  mutable std::mutex mutex_;
  conav::core::Twist command_;
  std::vector<Record> twists_;
};

/// The robot, its motion-capture pipeline (measured poses wait `latency` before they are published) and
/// what the loopback tests read afterwards.
class SimRobot final : public conav::ros::SimNodeBody {
 public:
  void addOptions(CLI::App& app) override { addRobotOptions(app, o_); }

  void start(::ros::NodeHandle& nh, const conav::core::Params& params, const conav::io::Scenario& scenario) override {
    params_ = &params;
    scenario_ = &scenario;
    rng_.seed(o_.seed);
    pose_ = scenario.start;
    pub_ = nh.advertise<geometry_msgs::PoseStamped>(o_.pose_topic, 10);
    cmd_sub_ = nh.subscribe<geometry_msgs::Twist>(
        o_.cmd_topic, 10,
        [this](const geometry_msgs::Twist::ConstPtr& msg) {
          inbox_.receive(steadyNow(), msg->linear.x, msg->angular.z);
        },
        ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
    next_sample_ = steadyNow();
  }

  double period() const override { return 1.0 / o_.physics_rate; }

  /// One physics tick: integrate, track the clearance, take the faults asked for, sample and publish.
  void tick(const conav::ros::FaultRequests& faults) override {
    const conav::core::Twist u = inbox_.latest();
    pose_ = conav::core::unicycleStep(pose_, u, 1.0 / o_.physics_rate);  // eq. 8
    for (const auto& c : scenario_->obstacles)
      min_clearance_ =
          std::min(min_clearance_, conav::core::distanceToEdge(pose_.position(), c) - params_->robot.radius);
    if (faults.toggle_pause) {
      paused_ = !paused_;
      if (paused_) events_.push_back({last_publish_, "pose_pause_after_last_publish"});
      else pause_noted_ = false;  // the next publish is the resume
    }
    if (faults.inject_nan) nan_pending_ = true;
    const double t = steadyNow();
    if (prev_tick_ > 0.0) max_tick_ = std::max(max_tick_, t - prev_tick_);
    prev_tick_ = t;
    sample(t);
    publishDue(t);
  }

  void writeFiles(const fs::path& out) override {
    inbox_.write(out / "robot_twists.csv");
    conav::ros::writeCsv(out / "robot_events.csv", "t,event", [&](std::ostream& f) {
      for (const auto& e : events_) f << e.t << ',' << e.what << '\n';
    });
    nlohmann::json j;
    j["min_clearance"] = min_clearance_;
    j["collided"] = min_clearance_ < 0.0;
    j["final_pose"] = {pose_.x, pose_.y, pose_.theta};
    j["final_goal_distance"] = (pose_.position() - scenario_->goal.position()).norm();
    j["poses_published"] = published_;
    j["max_publish_gap_s"] = max_publish_gap_;  // outside the injected pauses
    j["max_tick_s"] = max_tick_;
    j["twists_received"] = inbox_.count();
    std::ofstream(out / "robot_report.json") << j.dump(2) << '\n';
  }

 private:
  struct Measured {
    double due;
    ::ros::Time stamp;
    conav::core::Pose2 pose;
  };
  struct Event {
    double t;
    std::string what;
  };

  /// A noisy measurement at the motion-capture rate, published `latency` later.
  void sample(double t) {
    if (t < next_sample_) return;
    const double mocap_period = 1.0 / o_.mocap_rate;
    next_sample_ += mocap_period;
    if (next_sample_ < t) next_sample_ = t + mocap_period;
    conav::core::Pose2 m = pose_;
    m.x += o_.noise_pos * gauss_(rng_);
    m.y += o_.noise_pos * gauss_(rng_);
    m.theta = conav::core::wrapAngle(m.theta + o_.noise_yaw * gauss_(rng_));
    pipeline_.push_back({t + o_.latency, ::ros::Time::now(), m});
  }

  void publishDue(double t) {
    while (!pipeline_.empty() && pipeline_.front().due <= t) {
      const Measured s = pipeline_.front();
      pipeline_.pop_front();
      if (paused_) continue;  // the stream is down: measured poses are lost
      geometry_msgs::PoseStamped msg;
      msg.header.stamp = s.stamp;
      msg.header.frame_id = o_.frame;
      msg.pose.position.x = s.pose.x;
      msg.pose.position.y = s.pose.y;
      msg.pose.orientation.z = std::sin(0.5 * s.pose.theta);
      msg.pose.orientation.w = std::cos(0.5 * s.pose.theta);
      const bool nan = nan_pending_;
      if (nan) {
        msg.pose.position.x = std::numeric_limits<double>::quiet_NaN();
        nan_pending_ = false;
      }
      pub_.publish(msg);
      ++published_;
      const double tp = steadyNow();
      if (published_ > 1 && pause_noted_) max_publish_gap_ = std::max(max_publish_gap_, tp - last_publish_);
      last_publish_ = tp;
      if (nan) events_.push_back({last_publish_, "nan_pose_published"});
      if (!pause_noted_) {
        events_.push_back({last_publish_, "pose_resume_first_publish"});
        pause_noted_ = true;
      }
    }
  }

  RobotOptions o_;
  const conav::core::Params* params_ = nullptr;
  const conav::io::Scenario* scenario_ = nullptr;
  CommandInbox inbox_;
  ::ros::Publisher pub_;
  ::ros::Subscriber cmd_sub_;
  std::deque<Measured> pipeline_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  std::vector<Event> events_;
  conav::core::Pose2 pose_;
  double min_clearance_ = std::numeric_limits<double>::infinity();
  double next_sample_ = 0.0;
  bool paused_ = false, nan_pending_ = false, pause_noted_ = true;
  double last_publish_ = 0.0, max_publish_gap_ = 0.0, max_tick_ = 0.0, prev_tick_ = 0.0;
  std::uint64_t published_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  SimRobot robot;
  return conav::ros::runSimNode(
      argc, argv,
      {"conav_sim_robot", "conav_ros_sim_robot",
       "conav_ros_sim_robot: a unicycle robot behind a simulated motion-capture stream",
       "parameter file (robot radius)", "scenario (start pose, obstacles)",
       "directory for robot_twists.csv, robot_events.csv, robot_report.json"},
      robot);
}
