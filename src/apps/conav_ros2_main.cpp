// conav-ros2: conav-ros on ROS 2's wire, over Eclipse Cyclone DDS without
// rclcpp (docs/ros.md): the same plants (ros: geometry_msgs/msg/Twist out, the
// motion capture's PoseStamped in; mujoco, kinematic in real time), operators
// (ros-haptic: the stylus PoseStamped in, WrenchStamped or OmniFeedback out;
// pilot, stylus), watchdog, publisher trust, markers, TF and run folder
// (log.csv, summary.json, scenario.yaml, ros_stats.json) as conav-ros. Topics
// are ROS 2 names (DDS topics "rt/<name>"), with rclcpp's QoS profiles.
//
// Exit codes: 0 an episode ran (whatever its outcome), 2 bad input, 3 the
// streams never became healthy (--wait-timeout), 1 anything else.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "choice_option.hpp"
#include "hardware_run.hpp"
#include "conav/config/params_yaml.hpp"
#include "conav/core/nh_rrt_star.hpp"
#include "conav/dds/dds_entities.hpp"
#include "conav/dds/dds_haptic_operator.hpp"
#include "conav/dds/dds_plant.hpp"
#include "conav/dds/dds_visualizer.hpp"
#include "conav/io/logs.hpp"
#include "conav/io/scenario.hpp"
#include "conav/rt/realtime_runner.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/version.hpp"

namespace fs = std::filesystem;

namespace {

using conav::app::kExitBadInput;
using conav::app::kExitNoData;

// SIGINT and SIGTERM stop the run (rt::stopOnSignals: the handlers are installed as the program starts).
std::atomic<bool>& g_stop = conav::rt::stopOnSignals();

/// Everything the command line sets.
struct Cli : conav::app::LoopCli {
  std::string node_name = "/conav_ros2";
  long domain_id = 0;
  bool arrival_times = false;
  conav::dds::DdsPlantOptions plant;
  conav::dds::DdsHapticOptions haptic;
  conav::dds::DdsVisualizerOptions vis;
  std::string force_msg = "wrench";
  conav::app::MappingCli mapping;
  std::string pose_qos = "sensor_data", stylus_qos = "sensor_data", cmd_qos = "default", force_qos = "default";
  Cli() { vis.sim_pose_topic = "conav/sim_pose"; }
};

void addRunOptions(CLI::App& app, Cli& c) {
  app.set_version_flag("--version", "conav-ros2 " CONAV_VERSION);
  conav::app::addLoopOptions(app, c, "ros (the real Jetbot over ROS 2), mujoco, kinematic (simulated in real time)",
                             "ros-haptic (a Geomagic Touch over ROS 2), pilot (eq. 9), stylus");
  app.add_option("--domain-id", c.domain_id, "DDS domain (ROS_DOMAIN_ID), 0-232")->capture_default_str();
  app.add_option("--node-name", c.node_name, "the participant's and writers' name, as publishers are reported")
      ->capture_default_str();
  app.add_flag("--quiet", c.quiet, "no progress lines (watchdog trips are still reported)");
}

/// The ROS 2 message types --help names.
const conav::app::WireNames kWire{"geometry_msgs/msg/PoseStamped", "geometry_msgs/msg/Twist",
                                  "geometry_msgs/msg/WrenchStamped", "omni_msgs/msg/OmniFeedback",
                                  "visualization_msgs/msg/MarkerArray", "RViz2"};

/// The robot's and the stylus' streams and their QoS profiles.
void addStreamOptions(CLI::App& app, Cli& c) {
  conav::app::addRobotStreamOptions(app, c.plant, c.arrival_times, kWire);
  app.add_option("--pose-qos", c.pose_qos, "QoS profile of the pose reader: sensor_data, default")->capture_default_str();
  app.add_option("--cmd-qos", c.cmd_qos, "QoS profile of the command writer")->capture_default_str();
  conav::app::addStylusStreamOptions(app, c.haptic, c.force_msg, c.mapping, kWire);
  app.add_option("--stylus-qos", c.stylus_qos, "QoS profile of the stylus reader")->capture_default_str();
  app.add_option("--force-qos", c.force_qos, "QoS profile of the force writer")->capture_default_str();
}

void addLabOptions(CLI::App& app, Cli& c) {
  app.add_option("--pose-publisher", c.plant.publisher,
                 "the only publisher whose poses drive the robot (its writer's entity name, or 'participant <GUID "
                 "prefix>' as conav-ros2 reports it); default: the first one seen");
  app.add_option("--stylus-publisher", c.haptic.publisher, "the only publisher whose stylus poses steer");
  conav::app::addVisualizerOptions(app, c.vis, kWire);
}

struct Setup {
  conav::core::Params params;
  conav::io::Scenario scenario;
  conav::rt::RealtimeRunnerOptions run_opts;
  conav::sim::EpisodeSpec spec;
  bool real_plant = false, real_operator = false;
};

/// Every value ROS 2 or conav would refuse, the config, the scenario and the mapping; throws on bad input.
void loadInputs(Cli& c, Setup& s) {
  conav::dds::checkDomainId(c.domain_id);
  const std::pair<const char*, const std::string*> topics[] = {
      {"--pose-topic", &c.plant.pose_topic}, {"--cmd-topic", &c.plant.cmd_topic},
      {"--stylus-topic", &c.haptic.stylus_topic}, {"--force-topic", &c.haptic.force_topic}};
  for (const auto& [option, name] : topics) conav::dds::ddsTopicName(option, *name);
  for (const auto& [option, name] : {std::pair<const char*, const std::string*>{"--sim-pose-topic", &c.vis.sim_pose_topic},
                                     {"--markers-topic", &c.vis.markers_topic}})
    if (!name->empty()) conav::dds::ddsTopicName(option, *name);
  const std::pair<const char*, std::string*> qos[] = {
      {"--pose-qos", &c.pose_qos}, {"--cmd-qos", &c.cmd_qos}, {"--stylus-qos", &c.stylus_qos}, {"--force-qos", &c.force_qos}};
  conav::dds::QosProfile* targets[] = {&c.plant.pose_qos, &c.plant.cmd_qos, &c.haptic.stylus_qos, &c.haptic.force_qos};
  for (int i = 0; i < 4; ++i) {
    try {
      *targets[i] = conav::dds::parseQosProfile(*qos[i].second);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string(qos[i].first) + ": " + e.what());
    }
  }
  s.params = conav::config::loadParams(c.config);
  s.scenario = conav::io::loadScenario(c.scenario_file, s.params);
  conav::app::parseMapping(c.mapping, c.haptic.mapping, c.haptic.capture_center);
  c.haptic.force_message = c.force_msg == "omni" ? conav::dds::ForceMessage::OmniFeedback : conav::dds::ForceMessage::WrenchStamped;
}

void deriveOptions(Cli& c, Setup& s) {
  const conav::core::Params& params = s.params;
  conav::rt::RealtimeRunnerOptions& o = s.run_opts;
  o = conav::app::runnerOptions(c, params);
  s.real_plant = c.plant_name == "ros";
  s.real_operator = c.op_name == "ros-haptic";
  o.catch_up = !s.real_plant;
  o.view_rate_hz = c.vis.markers_topic.empty() && c.vis.robot_frame.empty() ? 0.0 : c.vis.rate_hz;
  if (s.real_plant) c.vis.sim_pose_topic.clear();  // the real robot's pose is the motion capture's
  c.plant.header_stamps = !c.arrival_times;
  c.plant.velocity_gap_s = c.plant.intruder_hold_s = c.haptic.intruder_hold_s = c.max_age;
  c.plant.robot_radius = params.robot.radius;
  c.plant.v_max = c.haptic.v_max = params.robot.v_max;
  c.plant.w_max = c.haptic.w_max = params.robot.w_max;
  c.plant.a_max = params.robot.a_max;
  s.spec.params = params;
  s.spec.scenario = s.scenario;
  s.spec.plant = s.real_plant ? conav::io::PlantKind::Kinematic : conav::io::parsePlant(c.plant_name);
  s.spec.op = s.real_operator ? conav::io::OperatorKind::Pilot : conav::io::parseOperator(c.op_name);
  s.spec.seed = static_cast<std::uint64_t>(c.seed);
}

/// The plant and the operator: over DDS (watched by the watchdog) or simulated in real time.
conav::app::HardwareEnds makeEnds(const Cli& c, const Setup& s, conav::dds::Participant& dp,
                                  conav::rt::ObstacleBoard& board) {
  std::function<std::unique_ptr<conav::rt::MocapPlant>()> plant;
  std::function<std::unique_ptr<conav::rt::HapticDevice>()> op;
  if (s.real_plant) plant = [&] { return std::make_unique<conav::dds::DdsPlant>(dp, c.plant, board); };
  if (s.real_operator) op = [&] { return std::make_unique<conav::dds::DdsHapticOperator>(dp, c.haptic); };
  return conav::app::HardwareEnds(s.spec, plant, op);
}

/// ros_stats.json, in conav-ros's layout.
nlohmann::json stats(const Cli& c, const Setup& s, const conav::sim::EpisodeSummary& sum,
                     const conav::rt::LoopStats& st, const conav::app::HardwareEnds& ends,
                     const conav::dds::DdsVisualizer& vis) {
  nlohmann::json j;
  j["force_loop"] = conav::app::forceLoopJson(st, s.run_opts.rate_hz);
  j["transport"] = {{"name", "ros2-dds"}, {"domain_id", c.domain_id}, {"node", c.node_name}};
  j["plant"] = c.plant_name;
  j["operator"] = c.op_name;
  j["sim_time_s"] = s.real_plant ? nlohmann::json() : nlohmann::json(static_cast<double>(sum.steps) / s.run_opts.rate_hz);
  j["wall_time_s"] = sum.duration_s;
  j["sim_pose_published"] = vis.posesPublished();
  j["markers_published"] = vis.markersPublished();
  j["watchdog"] = conav::app::watchdogJson(st, c.max_age, ends.input_names);
  ends.addStreams(j, c.plant.pose_topic, c.haptic.stylus_topic);
  j["plans_completed"] = st.plans;
  j["log_dropped"] = st.log_dropped;
  j["started"] = st.started;
  j["start_steady_s"] = st.start_steady_s;
  return j;
}

void printResult(const Cli& c, const conav::sim::EpisodeSummary& sum, const conav::rt::LoopStats& st) {
  std::printf("%s: %s after %.2f s (%lld ticks, %d plans), min obstacle distance %.3f m, final goal distance %.3f m; "
              "wrote %s/{log.csv,summary.json,scenario.yaml,ros_stats.json}\n",
              sum.scenario.c_str(), conav::sim::toString(sum.outcome), sum.duration_s,
              static_cast<long long>(sum.steps), sum.plans, sum.min_obstacle_distance, sum.final_goal_distance,
              c.out.c_str());
  std::printf("force loop: %.1f Hz, period p50 %.3f ms p99 %.3f ms, jitter p99 %.3f ms, %llu overruns, %s; watchdog "
              "trips %llu\n",
              st.rate_hz, st.period.percentile(50) * 1e3, st.period.percentile(99) * 1e3,
              st.jitter.percentile(99) * 1e3, static_cast<unsigned long long>(st.overruns), st.scheduler.c_str(),
              static_cast<unsigned long long>(st.watchdog_trips));
  std::fflush(stdout);
}

/// The participant, the ends and the episode; the exit code.
int runOnDds(const Cli& c, const Setup& s) {
  conav::dds::Participant participant(static_cast<std::uint32_t>(c.domain_id), c.node_name);
  conav::rt::ObstacleBoard board(s.scenario.obstacles);
  conav::app::HardwareEnds ends = makeEnds(c, s, participant, board);
  if (c.rt_priority > 1) conav::rt::setNormalPriority();  // the planner and the log writer: normal priority
  conav::core::NhRrtStarPlanner planner(conav::core::PlannerSetup::from(s.params));
  conav::io::CsvLogWriter log(fs::path(c.out) / "log.csv", conav::io::logExtras(s.params));
  conav::io::writeFileAtomic(fs::path(c.out) / "scenario.yaml", conav::io::dumpScenario(s.scenario));
  conav::rt::RealtimeRunner runner(s.params, ends.plant(), ends.op(), planner, s.scenario, board, ends.inputs, s.run_opts);
  conav::dds::DdsVisualizer vis(participant, c.vis, s.params, runner);
  runner.addObserver(&log);
  runner.addObserver(&vis);
  if (!c.quiet)
    std::fprintf(stderr, "conav-ros2: %.0f Hz force loop on DDS domain %ld; plant %s, operator %s; watchdog %.0f ms\n",
                 s.run_opts.rate_hz, c.domain_id, c.plant_name.c_str(), c.op_name.c_str(), c.max_age * 1e3);
  conav::sim::EpisodeSummary sum;
  try {
    sum = runner.run(g_stop);
  } catch (...) {
    ends.halt();
    throw;
  }
  ends.halt();
  const conav::rt::LoopStats& st = runner.stats();
  conav::io::writeFileAtomic(fs::path(c.out) / "summary.json", conav::io::summaryJson(sum));
  conav::io::writeFileAtomic(fs::path(c.out) / "ros_stats.json", stats(c, s, sum, st, ends, vis).dump(2) + "\n");
  printResult(c, sum, st);
  return st.started ? 0 : kExitNoData;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav-ros2: haptic-guided co-navigation over ROS 2's wire (Cyclone DDS; topics rt/<name>, rclcpp's QoS "
               "profiles).\nExample: conav-ros2 --config configs/paper.yaml --scenario configs/scenarios/"
               "showcase_gap.yaml --out out/lab1 --domain-id 0"};
  Cli c;
  addRunOptions(app, c);
  addStreamOptions(app, c);
  addLabOptions(app, c);
  if (const int rc = conav::app::parseHardwareCli(app, argc, argv); rc >= 0) return rc;
  Setup s;
  return conav::app::runHardwareMain(
      "conav-ros2", c.out, c.rt_priority,
      [&] {
        loadInputs(c, s);
        deriveOptions(c, s);
      },
      [] { return true; }, [&] { return runOnDds(c, s); });
}
