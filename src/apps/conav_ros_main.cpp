// conav-ros: the guidance of `conav run`, unchanged, on the wall clock over
// ROS 1, with any plant and any operator: the real Jetbot (--plant ros:
// geometry_msgs/Twist out, its pose from motion capture as PoseStamped) or a
// simulated one (mujoco, kinematic), and a Geomagic Touch in a person's hand
// (--operator ros-haptic: stylus PoseStamped in, omni_msgs/OmniFeedback or
// WrenchStamped out) or the virtual pilot (pilot, stylus). The obstacles come
// from the scenario file (and optionally a topic). Writes the same
// DIR/log.csv, DIR/summary.json and DIR/scenario.yaml as `conav run`, plus
// DIR/ros_stats.json (force-loop rate and jitter, pose → command latency,
// watchdog events, sim time against wall time). docs/ros.md documents the lab
// set-up and the hardware-in-the-loop modes.
//
// Exit codes: 0 an episode ran (whatever its outcome), 2 bad input, 3 the
// streams never became healthy (--wait-timeout), 1 anything else.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "choice_option.hpp"
#include "hardware_run.hpp"
#include "conav/config/params_yaml.hpp"
#include "conav/version.hpp"
#include "conav/core/nh_rrt_star.hpp"
#include "conav/rt/realtime_runner.hpp"
#include "conav/ros/ros_haptic_operator.hpp"
#include "conav/sim/script_operator.hpp"
#include "conav/io/command_table.hpp"
#include "conav/ros/ros_obstacles.hpp"
#include "conav/ros/ros_plant.hpp"
#include "conav/ros/ros_visualizer.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/io/logs.hpp"
#include "conav/io/scenario.hpp"

namespace fs = std::filesystem;
using conav::rt::Clock;

namespace {

using conav::app::kExitBadInput;
using conav::app::kExitNoData;

// SIGINT and SIGTERM stop the run (rt::stopOnSignals: the handlers are installed as the program starts).
std::atomic<bool>& g_stop = conav::rt::stopOnSignals();

/// Everything the command line sets.
struct Cli : conav::app::LoopCli {
  bool arrival_times = false;
  conav::ros::RosPlantOptions plant_opts;
  conav::ros::RosHapticOptions haptic_opts;
  std::string force_msg = "omni", obstacles_topic;
  conav::app::MappingCli mapping;
  std::string obstacles_publisher;
  std::string script;  ///< --script: the command script of --operator script (empty: the built-in drive)
  conav::ros::RosVisualizerOptions vis;
  Cli() { vis.sim_pose_topic = "conav/sim_pose"; }
};

/// The files, the episode and the force loop.
void addRunOptions(CLI::App& app, Cli& c) {
  app.set_version_flag("--version", "conav-ros " CONAV_VERSION);
  conav::app::addLoopOptions(app, c,
                             "what is driven: ros (the real Jetbot: Twist out, motion capture in), or a simulated robot "
                             "in real time (hardware in the loop): mujoco (the Jetbot's physics), kinematic (eq. 8)",
                             "who steers: ros-haptic (a Geomagic Touch on ROS: a person), pilot (eq. 9's virtual "
                             "pilot), stylus (the virtual pilot's hand on the MuJoCo stylus), script (the "
                             "calibration drive: a command script, docs/physics.md)");
  app.add_option("--script", c.script, "with --operator script: a t,v,w CSV; default: the built-in calibration drive");
}

/// The ROS 1 message types --help names.
const conav::app::WireNames kWire{"geometry_msgs/PoseStamped", "geometry_msgs/Twist", "geometry_msgs/WrenchStamped",
                                  "omni_msgs/OmniFeedback", "visualization_msgs/MarkerArray", "RViz"};

/// Whose messages count, what the lab's tooling sees (sim pose, RViz markers, TF) and the obstacle topic.
void addLabOptions(CLI::App& app, Cli& c) {
  app.add_option("--pose-publisher", c.plant_opts.publisher,
                 "the only node whose poses drive the robot (e.g. /vrpn_client_node); default: the first one seen. "
                 "Another publisher on the topic stops the robot until it is gone");
  app.add_option("--stylus-publisher", c.haptic_opts.publisher,
                 "the only node whose stylus poses steer (e.g. /omni_state); default: the first one seen");
  app.add_option("--obstacles-publisher", c.obstacles_publisher,
                 "the only node whose obstacle sets are used; default: the first one seen");
  conav::app::addVisualizerOptions(app, c.vis, kWire);
  app.add_option("--obstacles-topic", c.obstacles_topic,
                 "extra obstacles (geometry_msgs/PolygonStamped: x, y centre, z radius; each message replaces the "
                 "last); off by default");
  app.add_flag("--quiet", c.quiet, "no progress lines (watchdog trips are still reported)");
}

/// What the options and files make of the run.
struct Setup {
  conav::core::Params params;
  conav::io::Scenario scenario;
  conav::rt::RealtimeRunnerOptions run_opts;
  conav::sim::EpisodeSpec spec;  ///< the simulated plant and operator, as conav run builds them
  bool real_plant = false, real_operator = false;
};

/// The config, the scenario and the stylus mapping; throws on bad input.
void loadInputs(Cli& c, Setup& s) {
  conav::rt::HapticMapping& map = c.haptic_opts.mapping;
  if (!std::isfinite(c.plant_opts.calibration.yaw_offset) || !std::isfinite(c.plant_opts.calibration.axle_offset))
    throw std::invalid_argument("--yaw-offset and --axle-offset must be finite numbers");
  s.params = conav::config::loadParams(c.config);
  s.scenario = conav::io::loadScenario(c.scenario_file, s.params);
  conav::app::parseMapping(c.mapping, map, c.haptic_opts.capture_center);
  c.haptic_opts.force_message = conav::ros::parseForceMessage(c.force_msg);
}

/// The loop's, the streams' and the simulated parts' options from the command line and the config.
void deriveOptions(Cli& c, Setup& s) {
  const conav::core::Params& params = s.params;
  conav::rt::RealtimeRunnerOptions& run_opts = s.run_opts;
  run_opts = conav::app::runnerOptions(c, params);
  c.plant_opts.header_stamps = !c.arrival_times;
  c.plant_opts.velocity_gap_s = c.max_age;
  c.plant_opts.intruder_hold_s = c.max_age;
  c.haptic_opts.intruder_hold_s = c.max_age;
  s.real_plant = c.plant_name == "ros";
  s.real_operator = c.op_name == "ros-haptic";
  if (s.real_plant && params.latency.any())
    std::fprintf(stderr, "conav-ros: warning: %s sets latency.* models, which add simulated delays on top of the "
                 "robot's real ones (docs/latency.md); set them to 0 for a hardware run\n", c.config.c_str());
  run_opts.catch_up = !s.real_plant;  // a simulated plant keeps its sim time on the wall clock
  run_opts.view_rate_hz = c.vis.markers_topic.empty() && c.vis.robot_frame.empty() ? 0.0 : c.vis.rate_hz;
  if (s.real_plant) c.vis.sim_pose_topic.clear();  // the real robot's pose is the motion capture's
  s.spec.params = params;
  s.spec.scenario = s.scenario;
  s.spec.plant = s.real_plant ? conav::io::PlantKind::Kinematic : conav::io::parsePlant(c.plant_name);
  s.spec.op = s.real_operator ? conav::io::OperatorKind::Pilot : conav::io::parseOperator(c.op_name);
  s.spec.seed = static_cast<std::uint64_t>(c.seed);
  if (!c.script.empty() && c.op_name != "script")
    throw std::invalid_argument("--script " + c.script + " plays only with --operator script");
  s.spec.script = c.script;
  if (!c.script.empty()) conav::sim::loadScript(c.script, params.robot);  // a bad script fails before the run
  c.plant_opts.robot_radius = params.robot.radius;
  c.plant_opts.v_max = params.robot.v_max;
  c.plant_opts.w_max = params.robot.w_max;
  c.plant_opts.a_max = params.robot.a_max;
  c.haptic_opts.v_max = params.robot.v_max;
  c.haptic_opts.w_max = params.robot.w_max;
}

/// Waits for the ROS master (NodeHandle would block on it without a word); false when it never came.
bool waitForMaster(double wait_timeout) {
  const auto wait0 = Clock::now();
  for (bool noted = false; !::ros::master::check();) {
    if (!noted) std::fprintf(stderr, "conav-ros: waiting for the ROS master at %s\n", ::ros::master::getURI().c_str());
    noted = true;
    const double waited = std::chrono::duration<double>(Clock::now() - wait0).count();
    if (g_stop.load() || (wait_timeout > 0.0 && waited > wait_timeout)) {
      std::fprintf(stderr, "conav-ros: no ROS master at %s\n", ::ros::master::getURI().c_str());
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return true;
}

using Ends = conav::app::HardwareEnds;

/// The plant and the operator: on ROS (watched by the watchdog) or simulated in real time.
std::unique_ptr<Ends> makeEnds(const Cli& c, const Setup& s, ::ros::NodeHandle& pose_nh, ::ros::NodeHandle& stylus_nh,
                               conav::rt::ObstacleBoard& board) {
  std::function<std::unique_ptr<conav::rt::MocapPlant>()> plant;
  std::function<std::unique_ptr<conav::rt::HapticDevice>()> op;
  if (s.real_plant) plant = [&] { return std::make_unique<conav::ros::RosPlant>(pose_nh, c.plant_opts, board); };
  if (s.real_operator) op = [&] { return std::make_unique<conav::ros::RosHapticOperator>(stylus_nh, c.haptic_opts); };
  return std::make_unique<Ends>(s.spec, plant, op);
}

/// The progress line at the start: the loop rate, what drives the robot and who steers.
void printStart(const Cli& c, const Setup& s) {
  const conav::ros::RosPlantOptions& p = c.plant_opts;
  const conav::ros::RosHapticOptions& h = c.haptic_opts;
  const std::string robot = s.real_plant ? "pose '" + p.pose_topic + "' -> Twist '" + p.cmd_topic + "' (" +
                                               std::to_string(static_cast<int>(p.cmd_rate_hz)) + " Hz)"
                                         : "simulated " + c.plant_name + " robot" +
                                               (c.vis.sim_pose_topic.empty() ? "" : ", its pose on '" + c.vis.sim_pose_topic + "'");
  const std::string hand = s.real_operator ? "stylus '" + h.stylus_topic + "' -> " +
                                                 (c.force_msg == "omni" ? "OmniFeedback" : "WrenchStamped") + " '" +
                                                 h.force_topic + "'"
                                           : "the virtual " + c.op_name;
  std::fprintf(stderr, "conav-ros: %.0f Hz force loop; %s; %s; watchdog %.0f ms; scenario %s\n", s.run_opts.rate_hz,
               robot.c_str(), hand.c_str(), c.max_age * 1e3, s.scenario.source.c_str());
}

/// ros_stats.json: the force loop's timing, the link's latency, the watchdog's events and the streams' counts.
nlohmann::json rosStats(const Cli& c, const Setup& s, const conav::sim::EpisodeSummary& sum,
                        const conav::rt::LoopStats& st, const Ends& ends, const conav::ros::RosVisualizer& visualizer,
                        const conav::ros::RosObstacleSubscriber* obstacles_sub) {
  nlohmann::json j;
  j["force_loop"] = conav::app::forceLoopJson(st, s.run_opts.rate_hz);
  j["plant"] = c.plant_name;
  j["operator"] = c.op_name;
  // A simulated plant advances one dt per tick: its sim time against the episode's wall time shows
  // whether it kept up with the wall clock (the missed ticks are run back to back).
  j["sim_time_s"] =
      s.real_plant ? nlohmann::json() : nlohmann::json(static_cast<double>(sum.steps) / s.run_opts.rate_hz);
  j["wall_time_s"] = sum.duration_s;
  j["sim_pose_published"] = visualizer.posesPublished();
  j["markers_published"] = visualizer.markersPublished();
  j["watchdog"] = conav::app::watchdogJson(st, c.max_age, ends.input_names);
  ends.addStreams(j, c.plant_opts.pose_topic, c.haptic_opts.stylus_topic);
  if (obstacles_sub != nullptr) j["obstacles_refused"] = obstacles_sub->refused();
  j["plans_completed"] = st.plans;
  j["log_dropped"] = st.log_dropped;
  j["started"] = st.started;
  j["start_steady_s"] = st.start_steady_s;  // CLOCK_MONOTONIC at t = 0, to line events up with other processes
  return j;
}

/// The result on stdout: the episode's outcome, then the force loop's and the robot link's figures.
void printResult(const Cli& c, const Setup& s, const conav::sim::EpisodeSummary& sum, const conav::rt::LoopStats& st,
                 const Ends& ends, const conav::ros::RosVisualizer& visualizer) {
  std::printf("%s: %s after %.2f s (%lld ticks, %d plans, %d failed), min obstacle distance %.3f m, final goal "
              "distance %.3f m, max |f| %.3f; wrote %s/{log.csv,summary.json,scenario.yaml,ros_stats.json}\n",
              sum.scenario.c_str(), conav::sim::toString(sum.outcome), sum.duration_s,
              static_cast<long long>(sum.steps), sum.plans, sum.plan_failures, sum.min_obstacle_distance,
              sum.final_goal_distance, sum.max_force, c.out.c_str());
  char link[160];  // the robot link: pose -> Twist over ROS, or the simulated plant's clock
  if (ends.real_plant)
    std::snprintf(link, sizeof link, "pose -> command latency p50 %.3f ms p99 %.3f ms",
                  ends.real_plant->latency().receipt_to_command.percentile(50) * 1e3,
                  ends.real_plant->latency().receipt_to_command.percentile(99) * 1e3);
  else
    std::snprintf(link, sizeof link, "simulated %s: %.3f s of sim time in %.3f s of wall time, pose published %llu times",
                  c.plant_name.c_str(), static_cast<double>(sum.steps) / s.run_opts.rate_hz, sum.duration_s,
                  static_cast<unsigned long long>(visualizer.posesPublished()));
  std::printf("force loop: %.1f Hz (nominal %.0f), period p50 %.3f ms p99 %.3f ms max %.3f ms, jitter p99 %.3f ms, "
              "%llu overruns, %s; %s; watchdog trips %llu\n",
              st.rate_hz, s.run_opts.rate_hz, st.period.percentile(50) * 1e3, st.period.percentile(99) * 1e3,
              st.period.max() * 1e3, st.jitter.percentile(99) * 1e3, static_cast<unsigned long long>(st.overruns),
              st.scheduler.c_str(), link, static_cast<unsigned long long>(st.watchdog_trips));
  std::fflush(stdout);
}

/// One episode on the wall clock and its files; the exit code. Throws on a failure of the loop or an output.
int runEpisode(const Cli& c, const Setup& s, Ends& ends, ::ros::NodeHandle& nh, conav::rt::ObstacleBoard& board,
               conav::core::LocalPlanner& planner, const conav::ros::RosObstacleSubscriber* obstacles_sub) {
  conav::io::CsvLogWriter log(fs::path(c.out) / "log.csv", conav::io::logExtras(s.params));
  conav::io::CommandLogWriter commands(fs::path(c.out) / "commands.csv");  // as sent, for `conav replay`
  conav::io::writeFileAtomic(fs::path(c.out) / "scenario.yaml", conav::io::dumpScenario(s.scenario));
  conav::rt::RealtimeRunner runner(s.params, ends.plant(), ends.op(), planner, s.scenario, board, ends.inputs,
                                   s.run_opts);
  conav::ros::RosVisualizer visualizer(nh, c.vis, s.params, runner);
  runner.addObserver(&log);
  runner.addObserver(&commands);
  runner.addObserver(&visualizer);
  if (!c.quiet) printStart(c, s);
  const conav::sim::EpisodeSummary sum = runner.run(g_stop);
  ends.halt();
  const conav::rt::LoopStats& st = runner.stats();
  conav::io::writeFileAtomic(fs::path(c.out) / "summary.json", conav::io::summaryJson(sum));
  const nlohmann::json stats = rosStats(c, s, sum, st, ends, visualizer, obstacles_sub);
  conav::io::writeFileAtomic(fs::path(c.out) / "ros_stats.json", stats.dump(2) + "\n");
  printResult(c, s, sum, st, ends, visualizer);
  return st.started ? 0 : kExitNoData;
}

/// The ROS side of the run: node handles, a callback queue and a spinner per stream, the plant and the
/// operator, the obstacle topic; then the episode. The exit code.
int runOnRos(const Cli& c, const Setup& s) {
  // Each stream has its own callback queue and spinner thread: a late
  // callback of one stream never delays the other (nor the obstacles).
  ::ros::NodeHandle nh;
  ::ros::CallbackQueue pose_queue, stylus_queue;
  ::ros::NodeHandle pose_nh, stylus_nh;
  pose_nh.setCallbackQueue(&pose_queue);
  stylus_nh.setCallbackQueue(&stylus_queue);
  conav::rt::ObstacleBoard board(s.scenario.obstacles);
  std::unique_ptr<Ends> ends;
  try {
    ends = makeEnds(c, s, pose_nh, stylus_nh, board);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav-ros: %s\n", e.what());
    return kExitBadInput;
  }
  std::unique_ptr<conav::ros::RosObstacleSubscriber> obstacles_sub;
  if (!c.obstacles_topic.empty())
    obstacles_sub =
        std::make_unique<conav::ros::RosObstacleSubscriber>(nh, c.obstacles_topic, board, c.obstacles_publisher);
  conav::core::NhRrtStarPlanner planner(conav::core::PlannerSetup::from(s.params));
  ::ros::AsyncSpinner pose_spinner(1, &pose_queue), stylus_spinner(1, &stylus_queue), spinner(1);
  pose_spinner.start();
  stylus_spinner.start();
  spinner.start();
  if (c.rt_priority > 1) conav::rt::setNormalPriority();

  int rc = 0;
  try {
    rc = runEpisode(c, s, *ends, nh, board, planner, obstacles_sub.get());
  } catch (const conav::io::OutputError& e) {
    ends->halt();
    std::fprintf(stderr, "conav-ros: %s\n", e.what());
    rc = kExitBadInput;
  } catch (const std::exception& e) {
    ends->halt();
    std::fprintf(stderr, "conav-ros: %s\n", e.what());
    rc = 1;
  }
  spinner.stop();
  stylus_spinner.stop();
  pose_spinner.stop();
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  // ros::init takes the ROS arguments (name:=value remappings, __name:=, __ns:=) out of argv.
  ::ros::init(argc, argv, "conav_ros", ::ros::init_options::NoSigintHandler);

  CLI::App app{"conav-ros: haptic-guided co-navigation on the real robot over ROS 1 (Jetbot + motion capture + "
               "Geomagic Touch). Topics also take ROS remappings (cmd_vel:=/jetbot/cmd_vel).\nExample: conav-ros "
               "--config configs/paper.yaml --scenario configs/scenarios/showcase_gap.yaml --out out/lab1"};
  Cli c;
  addRunOptions(app, c);
  conav::app::addRobotStreamOptions(app, c.plant_opts, c.arrival_times, kWire);
  conav::app::addStylusStreamOptions(app, c.haptic_opts, c.force_msg, c.mapping, kWire);
  addLabOptions(app, c);
  if (const int rc = conav::app::parseHardwareCli(app, argc, argv); rc >= 0) return rc;
  Setup s;
  return conav::app::runHardwareMain(
      "conav-ros", c.out, c.rt_priority,
      [&] {
        loadInputs(c, s);
        deriveOptions(c, s);  // throws for a bad --script
      },
      [&] { return waitForMaster(c.wait_timeout); },
      [&] {
        // roscpp's own I/O threads start with the first NodeHandle and the spinner runs at N − 1 with them;
        // the planner and the log writer stay at normal priority.
        const int rc = runOnRos(c, s);
        ::ros::shutdown();
        return rc;
      });
}
