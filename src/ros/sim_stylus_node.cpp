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

#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "conav/core/pilot.hpp"
#include "conav/ros/ros_haptic_operator.hpp"
#include "conav/ros/sim_node.hpp"
#include "conav/rt/haptic_mapping.hpp"

namespace fs = std::filesystem;
using conav::ros::steadyNow;
using conav::rt::Vec3;

namespace {

struct StylusOptions {
  std::string stylus_topic = "phantom/pose", force_topic = "phantom/force_feedback", pose_topic = "robot/pose",
              force_msg = "omni", frame = "stylus";
  std::string center = "0,0,0", forward_axis = "+y", left_axis = "-x";
  double rate = 1000.0, hand_tau = 0.0;
  conav::rt::HapticMapping map;
};

void addStylusOptions(CLI::App& app, StylusOptions& o) {
  app.add_option("--stylus-topic", o.stylus_topic)->capture_default_str();
  app.add_option("--force-topic", o.force_topic)->capture_default_str();
  app.add_option("--force-msg", o.force_msg, "omni | wrench")->check(CLI::IsMember({"omni", "wrench"}))->capture_default_str();
  app.add_option("--pose-topic", o.pose_topic, "robot pose the pilot watches")->capture_default_str();
  app.add_option("--frame", o.frame)->capture_default_str();
  app.add_option("--rate", o.rate, "stylus publish rate (Hz)")->capture_default_str();
  app.add_option("--hand-tau", o.hand_tau, "first-order lag of the hand (s; 0: eq. 9 exactly)")->capture_default_str();
  app.add_option("--stylus-center", o.center)->capture_default_str();
  app.add_option("--stylus-forward", o.forward_axis)->capture_default_str();
  app.add_option("--stylus-left", o.left_axis)->capture_default_str();
  app.add_option("--forward-travel", o.map.forward_travel)->capture_default_str();
  app.add_option("--left-travel", o.map.left_travel)->capture_default_str();
  app.add_option("--v-at-limit", o.map.v_at_limit)->capture_default_str();
  app.add_option("--w-at-limit", o.map.w_at_limit)->capture_default_str();
  app.add_option("--deadband", o.map.deadband)->capture_default_str();
  app.add_option("--force-scale", o.map.force_scale)->capture_default_str();
}

/// The stylus mapping's centre and axes from their options; throws std::invalid_argument on a bad one.
void parseMapping(StylusOptions& o) {
  const auto center = conav::ros::parseVec3(o.center);
  if (!center) throw std::invalid_argument("'" + o.center + "' is not X,Y,Z");
  o.map.center = *center;
  o.map.forward = conav::rt::parseAxis(o.forward_axis);
  o.map.left = conav::rt::parseAxis(o.left_axis);
}

/// What the spinner thread hands the loop: the newest force and robot pose, and every force received.
class Inbox {
 public:
  Inbox() { forces_.reserve(1 << 18); }

  void onForce(const Vec3& F) {
    const double t = steadyNow();
    std::lock_guard<std::mutex> lock(mutex_);
    force_ = F.allFinite() ? F : Vec3::Zero();
    forces_.push_back({t, F.norm()});
  }
  void onRobot(const conav::core::Pose2& p) {
    std::lock_guard<std::mutex> lock(mutex_);
    robot_ = p;
    ++robot_poses_;
  }
  /// The newest force, robot pose and the number of robot poses seen so far.
  void read(Vec3& F, conav::core::Pose2& p, std::uint64_t& n) const {
    std::lock_guard<std::mutex> lock(mutex_);
    F = force_;
    p = robot_;
    n = robot_poses_;
  }
  void write(const fs::path& file) const {
    std::lock_guard<std::mutex> lock(mutex_);
    conav::ros::writeCsv(file, "t,force", [&](std::ostream& f) {
      for (const auto& r : forces_) f << r.t << ',' << r.magnitude << '\n';
    });
  }

 private:
  struct ForceRecord {
    double t, magnitude;
  };
  mutable std::mutex mutex_;  // guards the four below
  Vec3 force_ = Vec3::Zero();
  conav::core::Pose2 robot_;
  std::uint64_t robot_poses_ = 0;
  std::vector<ForceRecord> forces_;
};

::ros::Subscriber subscribeForce(::ros::NodeHandle& nh, const StylusOptions& o, Inbox& inbox) {
  if (o.force_msg == "omni")
    return nh.subscribe<omni_msgs::OmniFeedback>(
        o.force_topic, 10,
        [&inbox](const omni_msgs::OmniFeedback::ConstPtr& m) { inbox.onForce({m->force.x, m->force.y, m->force.z}); },
        ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
  return nh.subscribe<geometry_msgs::WrenchStamped>(
      o.force_topic, 10,
      [&inbox](const geometry_msgs::WrenchStamped::ConstPtr& m) {
        inbox.onForce({m->wrench.force.x, m->wrench.force.y, m->wrench.force.z});
      },
      ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
}

::ros::Subscriber subscribeRobot(::ros::NodeHandle& nh, const StylusOptions& o, Inbox& inbox) {
  return nh.subscribe<geometry_msgs::PoseStamped>(
      o.pose_topic, 1,
      [&inbox](const geometry_msgs::PoseStamped::ConstPtr& m) {
        const auto& q = m->pose.orientation;
        conav::core::Pose2 p{m->pose.position.x, m->pose.position.y,
                             std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))};
        if (!p.isFinite()) return;  // the pilot looks away from a glitch
        inbox.onRobot(p);
      },
      ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
}

/// The pilot's hand on the stylus and the stylus stream with its injected faults.
class Hand final : public conav::ros::SimNodeBody {
 public:
  void addOptions(CLI::App& app) override { addStylusOptions(app, o_); }
  void check() override { parseMapping(o_); }

  void start(::ros::NodeHandle& nh, const conav::core::Params& params, const conav::io::Scenario& scenario) override {
    pub_ = nh.advertise<geometry_msgs::PoseStamped>(o_.stylus_topic, 10);
    force_sub_ = subscribeForce(nh, o_, inbox_);
    pose_sub_ = subscribeRobot(nh, o_, inbox_);
    pilot_ = std::make_unique<conav::core::VirtualPilot>(params.pilot);
    pilot_->reset(scenario.goal);
    tip_ = o_.map.center;
  }

  double period() const override { return 1.0 / o_.rate; }

  void tick(const conav::ros::FaultRequests& faults) override {
    Vec3 F;
    conav::core::Pose2 p;
    std::uint64_t n;
    inbox_.read(F, p, n);
    const double t = steadyNow();
    if (n != seen_) {
      intent_ = pilot_->intent(p, seen_ == 0 ? 0.0 : t - last_seen_t_);
      seen_ = n;
      last_seen_t_ = t;
    }
    conav::core::Twist command;  // eq. 9: q̇_tot = q̇_u + f; nothing once the pilot has stopped
    if (seen_ > 0 && !pilot_->arrived()) {
      const conav::core::ForceCommand f = o_.map.commandForce(F);
      command = {intent_.v + f.v, intent_.w + f.w};
    }
    const double dt = 1.0 / o_.rate;
    const Vec3 target = o_.map.position(command);
    tip_ += (target - tip_) * (o_.hand_tau > 0.0 ? dt / (o_.hand_tau + dt) : 1.0);
    if (faults.toggle_pause) {
      paused_ = !paused_;
      if (paused_) events_.emplace_back(last_publish_, "stylus_pause_after_last_publish");
      else resume_pending_ = true;
    }
    if (faults.inject_nan) nan_pending_ = true;
    if (!paused_) publish();
  }

  void writeFiles(const fs::path& out) override {
    inbox_.write(out / "stylus_forces.csv");
    conav::ros::writeCsv(out / "stylus_events.csv", "t,event", [&](std::ostream& f) {
      for (const auto& e : events_) f << e.first << ',' << e.second << '\n';
    });
  }

 private:
  void publish() {
    geometry_msgs::PoseStamped msg;
    msg.header.stamp = ::ros::Time::now();
    msg.header.frame_id = o_.frame;
    msg.pose.position.x = tip_.x();
    msg.pose.position.y = tip_.y();
    msg.pose.position.z = tip_.z();
    msg.pose.orientation.w = 1.0;
    if (nan_pending_) msg.pose.position.y = std::numeric_limits<double>::quiet_NaN();
    pub_.publish(msg);
    last_publish_ = steadyNow();
    if (nan_pending_) events_.emplace_back(last_publish_, "nan_stylus_published");
    if (resume_pending_) events_.emplace_back(last_publish_, "stylus_resume_first_publish");
    nan_pending_ = resume_pending_ = false;
  }

  StylusOptions o_;
  Inbox inbox_;
  ::ros::Publisher pub_;
  ::ros::Subscriber force_sub_, pose_sub_;
  std::unique_ptr<conav::core::VirtualPilot> pilot_;
  conav::core::Twist intent_;  // q̇_u, updated on each robot pose seen
  std::uint64_t seen_ = 0;
  double last_seen_t_ = 0.0;
  Vec3 tip_ = Vec3::Zero();
  std::vector<std::pair<double, std::string>> events_;
  bool paused_ = false, nan_pending_ = false, resume_pending_ = false;
  double last_publish_ = 0.0;
};

}  // namespace

int main(int argc, char** argv) {
  Hand hand;
  return conav::ros::runSimNode(argc, argv,
                                {"conav_sim_stylus", "conav_ros_sim_stylus",
                                 "conav_ros_sim_stylus: the virtual pilot's hand on a simulated Geomagic Touch",
                                 "parameter file (pilot)", "scenario (goal)",
                                 "directory for stylus_forces.csv, stylus_events.csv"},
                                hand);
}
