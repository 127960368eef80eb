// conav_ros_sim_stylus: the virtual pilot's hand on a simulated Geomagic Touch,
// speaking the omni_state driver's topics: it publishes the stylus tip pose
// (geometry_msgs/PoseStamped, m) at 1 kHz and listens to the feedback force
// (omni_msgs/OmniFeedback or geometry_msgs/WrenchStamped, N).
//
// The hand is the paper's "reasonable human" (Assumption 3, eq. 9): the pilot
// (core::VirtualPilot, PD on the heading error to the goal, from the robot
// pose it sees on the motion-capture topic) intends q̇_u, the hand yields
// exactly to the force, and the stylus sits where the mapping puts
// q̇_u + f. The pilot updates its intent when it sees a new robot pose (its
// PD derivative is taken over the poses it sees); the force acts every tick.
//
// Fault injection by signal: SIGUSR1 toggles the stylus stream off and on,
// SIGUSR2 makes the next stylus pose carry a NaN. On SIGINT/SIGTERM it writes
// OUT/stylus_forces.csv (every force received: steady-clock time, |F|) and
// OUT/stylus_events.csv, then exits.
#include <CLI/CLI.hpp>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <omni_msgs/OmniFeedback.h>
#include <ros/ros.h>

#include <signal.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "conav/config/params_yaml.hpp"
#include "conav/core/pilot.hpp"
#include "conav/rt/haptic_mapping.hpp"
#include "conav/rt/timing.hpp"
#include "conav/io/scenario.hpp"

namespace fs = std::filesystem;
using conav::rt::Clock;
using conav::rt::Vec3;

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

Vec3 parseVec3(const std::string& text) {
  std::stringstream in(text);
  std::string item;
  std::vector<double> v;
  while (std::getline(in, item, ',')) v.push_back(std::stod(item));
  if (v.size() != 3) throw std::invalid_argument("'" + text + "' is not X,Y,Z");
  return {v[0], v[1], v[2]};
}

struct ForceRecord {
  double t, magnitude;
};

}  // namespace

int main(int argc, char** argv) {
  ::ros::init(argc, argv, "conav_sim_stylus", ::ros::init_options::NoSigintHandler);
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGUSR1, SIGUSR2}) sigaction(s, &sa, nullptr);

  int rt_priority = 0;
  CLI::App app{"conav_ros_sim_stylus: the virtual pilot's hand on a simulated Geomagic Touch"};
  std::string config, scenario_file, out, stylus_topic = "phantom/pose", force_topic = "phantom/force_feedback",
                                          pose_topic = "robot/pose", force_msg = "omni", frame = "stylus";
  std::string center = "0,0,0", forward_axis = "+y", left_axis = "-x";
  double rate = 1000.0, hand_tau = 0.0;
  conav::rt::HapticMapping map;
  app.add_option("--config", config, "parameter file (pilot)")->required();
  app.add_option("--scenario", scenario_file, "scenario (goal)")->required();
  app.add_option("--out", out, "directory for stylus_forces.csv, stylus_events.csv")->required();
  app.add_option("--stylus-topic", stylus_topic)->capture_default_str();
  app.add_option("--force-topic", force_topic)->capture_default_str();
  app.add_option("--force-msg", force_msg, "omni | wrench")->check(CLI::IsMember({"omni", "wrench"}))->capture_default_str();
  app.add_option("--pose-topic", pose_topic, "robot pose the pilot watches")->capture_default_str();
  app.add_option("--frame", frame)->capture_default_str();
  app.add_option("--rate", rate, "stylus publish rate (Hz)")->capture_default_str();
  app.add_option("--hand-tau", hand_tau, "first-order lag of the hand (s; 0: eq. 9 exactly)")->capture_default_str();
  app.add_option("--stylus-center", center)->capture_default_str();
  app.add_option("--stylus-forward", forward_axis)->capture_default_str();
  app.add_option("--stylus-left", left_axis)->capture_default_str();
  app.add_option("--forward-travel", map.forward_travel)->capture_default_str();
  app.add_option("--left-travel", map.left_travel)->capture_default_str();
  app.add_option("--v-at-limit", map.v_at_limit)->capture_default_str();
  app.add_option("--w-at-limit", map.w_at_limit)->capture_default_str();
  app.add_option("--deadband", map.deadband)->capture_default_str();
  app.add_option("--force-scale", map.force_scale)->capture_default_str();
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
    map.center = parseVec3(center);
    map.forward = conav::rt::parseAxis(forward_axis);
    map.left = conav::rt::parseAxis(left_axis);
    fs::create_directories(out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav_ros_sim_stylus: %s\n", e.what());
    return 2;
  }

  std::mutex mutex;  // guards the four below
  Vec3 force = Vec3::Zero();
  conav::core::Pose2 robot;
  std::uint64_t robot_poses = 0;
  std::vector<ForceRecord> forces;
  forces.reserve(1 << 18);
  auto onForce = [&](const Vec3& F) {
    const double t = now_s();
    std::lock_guard<std::mutex> lock(mutex);
    force = F.allFinite() ? F : Vec3::Zero();
    forces.push_back({t, F.norm()});
  };

  ::ros::NodeHandle nh;
  ::ros::Publisher stylus_pub = nh.advertise<geometry_msgs::PoseStamped>(stylus_topic, 10);
  ::ros::Subscriber force_sub;
  if (force_msg == "omni")
    force_sub = nh.subscribe<omni_msgs::OmniFeedback>(
        force_topic, 10, [&](const omni_msgs::OmniFeedback::ConstPtr& m) { onForce({m->force.x, m->force.y, m->force.z}); },
        ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
  else
    force_sub = nh.subscribe<geometry_msgs::WrenchStamped>(
        force_topic, 10,
        [&](const geometry_msgs::WrenchStamped::ConstPtr& m) {
          onForce({m->wrench.force.x, m->wrench.force.y, m->wrench.force.z});
        },
        ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
  ::ros::Subscriber pose_sub = nh.subscribe<geometry_msgs::PoseStamped>(
      pose_topic, 1,
      [&](const geometry_msgs::PoseStamped::ConstPtr& m) {
        const auto& q = m->pose.orientation;
        conav::core::Pose2 p{m->pose.position.x, m->pose.position.y,
                             std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))};
        if (!p.isFinite()) return;  // the pilot looks away from a glitch
        std::lock_guard<std::mutex> lock(mutex);
        robot = p;
        ++robot_poses;
      },
      ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
  ::ros::AsyncSpinner spinner(1);
  spinner.start();

  conav::core::VirtualPilot pilot(params.pilot);
  pilot.reset(scenario.goal);
  conav::core::Twist intent;  // q̇_u, updated on each robot pose seen
  std::uint64_t seen = 0;
  double last_seen_t = 0.0;
  Vec3 tip = map.center;
  const double dt = 1.0 / rate;
  const auto tick = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(dt));
  std::vector<std::pair<double, std::string>> events;
  int pause_handled = 0, nan_handled = 0;
  bool paused = false, nan_pending = false, resume_pending = false;
  double last_publish = 0.0;
  auto deadline = Clock::now();

  while (!g_stop.load()) {
    deadline += tick;
    conav::rt::sleepUntil(deadline);
    Vec3 F;
    conav::core::Pose2 p;
    std::uint64_t n;
    {
      std::lock_guard<std::mutex> lock(mutex);
      F = force;
      p = robot;
      n = robot_poses;
    }
    const double t = now_s();
    if (n != seen) {
      intent = pilot.intent(p, seen == 0 ? 0.0 : t - last_seen_t);
      seen = n;
      last_seen_t = t;
    }
    conav::core::Twist command;  // eq. 9: q̇_tot = q̇_u + f; nothing once the pilot has stopped
    if (seen > 0 && !pilot.arrived()) {
      const conav::core::ForceCommand f = map.commandForce(F);
      command = {intent.v + f.v, intent.w + f.w};
    }
    const Vec3 target = map.position(command);
    tip += (target - tip) * (hand_tau > 0.0 ? dt / (hand_tau + dt) : 1.0);

    const int toggles = g_toggle_pause.load();
    if (toggles != pause_handled) {
      pause_handled = toggles;
      paused = !paused;
      if (paused) events.emplace_back(last_publish, "stylus_pause_after_last_publish");
      else resume_pending = true;
    }
    const int nans = g_inject_nan.load();
    if (nans != nan_handled) {
      nan_handled = nans;
      nan_pending = true;
    }
    if (paused) continue;
    geometry_msgs::PoseStamped msg;
    msg.header.stamp = ::ros::Time::now();
    msg.header.frame_id = frame;
    msg.pose.position.x = tip.x();
    msg.pose.position.y = tip.y();
    msg.pose.position.z = tip.z();
    msg.pose.orientation.w = 1.0;
    if (nan_pending) msg.pose.position.y = std::numeric_limits<double>::quiet_NaN();
    stylus_pub.publish(msg);
    last_publish = now_s();
    if (nan_pending) events.emplace_back(last_publish, "nan_stylus_published");
    if (resume_pending) events.emplace_back(last_publish, "stylus_resume_first_publish");
    nan_pending = resume_pending = false;
  }
  spinner.stop();

  {
    std::lock_guard<std::mutex> lock(mutex);
    std::ofstream f(fs::path(out) / "stylus_forces.csv");
    f << "t,force\n";
    f.precision(17);
    for (const auto& r : forces) f << r.t << ',' << r.magnitude << '\n';
  }
  std::ofstream f(fs::path(out) / "stylus_events.csv");
  f << "t,event\n";
  f.precision(17);
  for (const auto& e : events) f << e.first << ',' << e.second << '\n';
  f.close();
  ::ros::shutdown();
  return 0;
}
