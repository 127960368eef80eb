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

#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <random>
#include <string>
#include <vector>

#include "conav/config/params_yaml.hpp"
#include "conav/core/obstacles.hpp"
#include "conav/rt/timing.hpp"
#include "conav/io/scenario.hpp"

namespace fs = std::filesystem;
using conav::rt::Clock;

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_toggle_pause{0};
std::atomic<int> g_inject_nan{0};

extern "C" void onSignal(int sig) {
  if (sig == SIGUSR1) g_toggle_pause.fetch_add(1);
  else if (sig == SIGUSR2) g_inject_nan.fetch_add(1);
  else g_stop.store(true);
}

double now_s() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

struct TwistRecord {
  double t, v, w;
};
struct Event {
  double t;
  std::string what;
};

}  // namespace

int main(int argc, char** argv) {
  ::ros::init(argc, argv, "conav_sim_robot", ::ros::init_options::NoSigintHandler);
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGUSR1, SIGUSR2}) sigaction(s, &sa, nullptr);

  int rt_priority = 0;
  CLI::App app{"conav_ros_sim_robot: a unicycle robot behind a simulated motion-capture stream"};
  std::string config, scenario_file, out, pose_topic = "robot/pose", cmd_topic = "cmd_vel", frame = "world";
  double mocap_rate = 120.0, latency = 0.005, noise_pos = 0.0005, noise_yaw = 0.002, physics_rate = 1000.0;
  std::uint64_t seed = 1;
  app.add_option("--config", config, "parameter file (robot radius)")->required();
  app.add_option("--scenario", scenario_file, "scenario (start pose, obstacles)")->required();
  app.add_option("--out", out, "directory for robot_twists.csv, robot_events.csv, robot_report.json")->required();
  app.add_option("--pose-topic", pose_topic)->capture_default_str();
  app.add_option("--cmd-topic", cmd_topic)->capture_default_str();
  app.add_option("--frame", frame, "header.frame_id of the poses")->capture_default_str();
  app.add_option("--mocap-rate", mocap_rate, "pose publish rate (Hz)")->capture_default_str();
  app.add_option("--latency", latency, "motion-capture latency (s): a pose is published this long after it is measured")
      ->capture_default_str();
  app.add_option("--noise-pos", noise_pos, "position noise, standard deviation (m)")->capture_default_str();
  app.add_option("--noise-yaw", noise_yaw, "heading noise, standard deviation (rad)")->capture_default_str();
  app.add_option("--physics-rate", physics_rate, "integration rate (Hz)")->capture_default_str();
  app.add_option("--seed", seed, "noise seed")->capture_default_str();
  app.add_option("--rt-priority", rt_priority, "SCHED_FIFO priority of every thread of this node (0: normal)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  // Before the first NodeHandle: roscpp's threads inherit it.
  if (rt_priority > 0) {
    const std::string why = conav::rt::setRealtimePriority(rt_priority);
    if (!why.empty()) std::fprintf(stderr, "%s: no SCHED_FIFO (%s)\n", argv[0], why.c_str());
  }

  conav::core::Params params;
  conav::io::Scenario scenario;
  try {
    params = conav::config::loadParams(config);
    scenario = conav::io::loadScenario(scenario_file, params);
    fs::create_directories(out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav_ros_sim_robot: %s\n", e.what());
    return 2;
  }

  std::mutex mutex;
  conav::core::Twist command;  // guarded by mutex
  std::vector<TwistRecord> twists;
  twists.reserve(1 << 18);
  ::ros::NodeHandle nh;
  ::ros::Publisher pose_pub = nh.advertise<geometry_msgs::PoseStamped>(pose_topic, 10);
  ::ros::Subscriber cmd_sub = nh.subscribe<geometry_msgs::Twist>(
      cmd_topic, 10,
      [&](const geometry_msgs::Twist::ConstPtr& msg) {
        const double t = now_s();
        std::lock_guard<std::mutex> lock(mutex);
        command = {msg->linear.x, msg->angular.z};
        twists.push_back({t, msg->linear.x, msg->angular.z});
      },
      ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
  ::ros::AsyncSpinner spinner(1);
  spinner.start();

  struct Measured {
    double due;
    ::ros::Time stamp;
    conav::core::Pose2 pose;
  };
  std::deque<Measured> pipeline;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::vector<Event> events;

  conav::core::Pose2 pose = scenario.start;
  double min_clearance = std::numeric_limits<double>::infinity();
  const double dt = 1.0 / physics_rate;
  const double mocap_period = 1.0 / mocap_rate;
  const auto tick = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
  double next_sample = now_s();
  int pause_handled = 0, nan_handled = 0;
  bool paused = false, nan_pending = false, pause_noted = true;
  double last_publish = 0.0, max_publish_gap = 0.0, max_tick = 0.0, prev_tick = 0.0;
  std::uint64_t published = 0;
  auto deadline = Clock::now();

  while (!g_stop.load()) {
    deadline += tick;
    conav::rt::sleepUntil(deadline);
    conav::core::Twist u;
    {
      std::lock_guard<std::mutex> lock(mutex);
      u = command;
    }
    pose = conav::core::unicycleStep(pose, u, dt);  // eq. 8
    for (const auto& c : scenario.obstacles)
      min_clearance = std::min(min_clearance, conav::core::distanceToEdge(pose.position(), c) - params.robot.radius);

    const int toggles = g_toggle_pause.load();
    if (toggles != pause_handled) {
      pause_handled = toggles;
      paused = !paused;
      if (paused) events.push_back({last_publish, "pose_pause_after_last_publish"});
      else pause_noted = false;  // the next publish is the resume
    }
    const int nans = g_inject_nan.load();
    if (nans != nan_handled) {
      nan_handled = nans;
      nan_pending = true;
    }

    const double t = now_s();
    if (prev_tick > 0.0) max_tick = std::max(max_tick, t - prev_tick);
    prev_tick = t;
    if (t >= next_sample) {
      next_sample += mocap_period;
      if (next_sample < t) next_sample = t + mocap_period;
      conav::core::Pose2 m = pose;
      m.x += noise_pos * gauss(rng);
      m.y += noise_pos * gauss(rng);
      m.theta = conav::core::wrapAngle(m.theta + noise_yaw * gauss(rng));
      pipeline.push_back({t + latency, ::ros::Time::now(), m});
    }
    while (!pipeline.empty() && pipeline.front().due <= t) {
      const Measured s = pipeline.front();
      pipeline.pop_front();
      if (paused) continue;  // the stream is down: measured poses are lost
      geometry_msgs::PoseStamped msg;
      msg.header.stamp = s.stamp;
      msg.header.frame_id = frame;
      msg.pose.position.x = s.pose.x;
      msg.pose.position.y = s.pose.y;
      msg.pose.orientation.z = std::sin(0.5 * s.pose.theta);
      msg.pose.orientation.w = std::cos(0.5 * s.pose.theta);
      const bool nan = nan_pending;
      if (nan) {
        msg.pose.position.x = std::numeric_limits<double>::quiet_NaN();
        nan_pending = false;
      }
      pose_pub.publish(msg);
      ++published;
      const double tp = now_s();
      if (published > 1 && pause_noted) max_publish_gap = std::max(max_publish_gap, tp - last_publish);
      last_publish = tp;
      if (nan) events.push_back({last_publish, "nan_pose_published"});
      if (!pause_noted) {
        events.push_back({last_publish, "pose_resume_first_publish"});
        pause_noted = true;
      }
    }
  }
  spinner.stop();

  {
    std::lock_guard<std::mutex> lock(mutex);
    std::ofstream f(fs::path(out) / "robot_twists.csv");
    f << "t,v,w\n";
    f.precision(17);
    for (const auto& r : twists) f << r.t << ',' << r.v << ',' << r.w << '\n';
  }
  {
    std::ofstream f(fs::path(out) / "robot_events.csv");
    f << "t,event\n";
    f.precision(17);
    for (const auto& e : events) f << e.t << ',' << e.what << '\n';
  }
  nlohmann::json j;
  j["min_clearance"] = min_clearance;
  j["collided"] = min_clearance < 0.0;
  j["final_pose"] = {pose.x, pose.y, pose.theta};
  j["final_goal_distance"] = (pose.position() - scenario.goal.position()).norm();
  j["poses_published"] = published;
  j["max_publish_gap_s"] = max_publish_gap;  // outside the injected pauses
  j["max_tick_s"] = max_tick;
  j["twists_received"] = twists.size();
  std::ofstream(fs::path(out) / "robot_report.json") << j.dump(2) << '\n';
  ::ros::shutdown();
  return 0;
}
