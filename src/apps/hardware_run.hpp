// What conav-ros and conav-ros2 share apart from their wire: the plant and the operator of a run (on the wire,
// watched by the watchdog, or simulated in real time) and ros_stats.json's common parts (docs/ros.md).
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "choice_option.hpp"
#include "exit_codes.hpp"
#include "conav/io/logs.hpp"
#include "conav/rt/haptic_device.hpp"
#include "conav/rt/mocap_plant.hpp"
#include "conav/rt/realtime_runner.hpp"
#include "conav/rt/timing.hpp"
#include "conav/sim/episode_setup.hpp"

namespace conav::app {

inline constexpr int kExitNoData = 3;  ///< the streams never became healthy within --wait-timeout

/// The options of the run and its force loop, the same in conav-ros and conav-ros2.
struct LoopCli {
  std::string config, scenario_file, out;
  core::GuidanceMode condition = core::GuidanceMode::Proposed;
  std::int64_t seed = 1;
  double timeout = -1.0, wait_timeout = 0.0, rate = -1.0, max_age = 0.1, planner_budget = -1.0, planner_period = -1.0;
  int rt_priority = 0;
  bool quiet = false;
  std::string plant_name = "ros", op_name = "ros-haptic";
};

/// --config ... --planner-period; `plant_help` and `operator_help` say what the wire's plant and operator are.
inline void addLoopOptions(CLI::App& app, LoopCli& c, const char* plant_help, const char* operator_help) {
  std::vector<std::string> plants{"ros"}, operators{"ros-haptic"};
  for (const auto& n : sim::plantNames()) plants.push_back(n);
  for (const auto& n : sim::operatorNames()) operators.push_back(n);
  app.add_option("--config", c.config, "parameter file (YAML), e.g. configs/paper.yaml")->required();
  app.add_option("--scenario", c.scenario_file, "scenario file (YAML): start, goal, obstacles (mocap frame, m)")
      ->required();
  app.add_option("--out", c.out, "output directory: log.csv, summary.json, scenario.yaml, ros_stats.json")->required();
  app.add_option("--seed", c.seed, "seeds the planner")->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--plant", c.plant_name, plant_help)->check(CLI::IsMember(plants))->capture_default_str();
  app.add_option("--operator", c.op_name, operator_help)->check(CLI::IsMember(operators))->capture_default_str();
  addChoiceOption(&app, "--condition", c.condition, io::parseCondition, io::conditionNames(),
                  "forces fed back: proposed (f_c + f_o), collision-only, none");
  app.add_option("--timeout", c.timeout, "episode time limit (s); default sim.timeout of the config");
  app.add_option("--wait-timeout", c.wait_timeout,
                 "give up (exit 3) when the streams are not healthy this long after start (s); 0 waits")
      ->capture_default_str();
  app.add_option("--rate", c.rate, "force-loop rate (Hz); default 1/sim.dt of the config (1 kHz)");
  app.add_option("--max-age", c.max_age,
                 "watchdog: zero velocity and force when the pose or stylus stream is older than this (s)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--rt-priority", c.rt_priority, "SCHED_FIFO priority of the force loop, 1-99 (0: normal scheduling)")
      ->capture_default_str()
      ->check(CLI::Range(0, 99));
  app.add_option("--planner-budget", c.planner_budget, "wall-clock budget of one replan (s); default planner.time_budget");
  app.add_option("--planner-period", c.planner_period, "at least this long between replans (s); default sim.replan_period");
}

/// The runner's options from the command line and the config (catch_up and view_rate_hz are the caller's).
inline rt::RealtimeRunnerOptions runnerOptions(const LoopCli& c, const core::Params& params) {
  rt::RealtimeRunnerOptions o;
  o.condition = c.condition;
  o.seed = static_cast<std::uint64_t>(c.seed);
  o.rate_hz = c.rate > 0.0 ? c.rate : 1.0 / params.sim.dt;
  o.timeout_s = c.timeout > 0.0 ? c.timeout : params.sim.timeout;
  o.wait_timeout_s = c.wait_timeout;
  o.max_age_s = c.max_age;
  o.planner_budget_s = c.planner_budget > 0.0 ? c.planner_budget : params.planner.time_budget;
  o.planner_period_s = c.planner_period >= 0.0 ? c.planner_period : params.sim.replan_period;
  o.rt_priority = c.rt_priority;
  o.verbose = !c.quiet;
  return o;
}

inline nlohmann::json histogramJson(const rt::Histogram& h) {
  return {{"count", h.count()}, {"p50", h.percentile(50)}, {"p99", h.percentile(99)}, {"max", h.max()}, {"mean", h.mean()}};
}

/// "force_loop": the rate, ticks, overruns, scheduler and the four histograms.
inline nlohmann::json forceLoopJson(const rt::LoopStats& st, double rate_hz_nominal) {
  nlohmann::json j{{"rate_hz_nominal", rate_hz_nominal}, {"rate_hz", st.rate_hz}, {"ticks", st.ticks},
                   {"overruns", st.overruns}, {"scheduler", st.scheduler}};
  j["period_s"] = histogramJson(st.period);
  j["jitter_s"] = histogramJson(st.jitter);
  j["wake_latency_s"] = histogramJson(st.wake_latency);
  j["compute_s"] = histogramJson(st.compute);
  return j;
}

/// "watchdog": the limit, the trips and every transition, its stream named from `stream_names`.
inline nlohmann::json watchdogJson(const rt::LoopStats& st, double limit_s, const std::vector<std::string>& stream_names) {
  nlohmann::json j{{"limit_s", limit_s}, {"trips", st.watchdog_trips}, {"events", nlohmann::json::array()}};
  for (const auto& e : st.events)
    j["events"].push_back({{"t", e.t},
                           {"tripped", e.tripped},
                           {"stream", e.stream >= 0 ? stream_names[static_cast<std::size_t>(e.stream)] : ""},
                           {"fault", rt::toString(e.fault)},
                           {"age_s", std::isfinite(e.age_s) ? nlohmann::json(e.age_s) : nlohmann::json()},
                           {"text", e.text}});
  return j;
}

/// "latency": pose arrival and stamp to the command sent.
inline nlohmann::json latencyJson(const rt::CommandLatency& l) {
  return {{"pose_receipt_to_command_s", histogramJson(l.receipt_to_command)},
          {"pose_stamp_to_command_s", histogramJson(l.stamp_to_command)},
          {"pose_stamp_to_receipt_s", histogramJson(l.stamp_to_receipt)}};
}

/// The plant and the operator: the transport's (made by the factories given) or simulated from `spec`.
struct HardwareEnds {
  std::unique_ptr<rt::MocapPlant> real_plant;
  std::unique_ptr<rt::HapticDevice> real_op;
  std::unique_ptr<core::Plant> sim_plant;
  std::unique_ptr<core::Operator> sim_op;
  std::vector<rt::LiveInput*> inputs;
  std::vector<std::string> input_names;  // "pose", "stylus": the streams' names in ros_stats.json

  /// An empty factory: that end is simulated as `conav run` builds it.
  HardwareEnds(const sim::EpisodeSpec& spec, const std::function<std::unique_ptr<rt::MocapPlant>()>& make_plant,
               const std::function<std::unique_ptr<rt::HapticDevice>()>& make_op) {
    makeEnd(make_plant, real_plant, "pose", [&] { return sim::makePlant(spec); }, sim_plant);
    makeEnd(make_op, real_op, "stylus", [&] { return sim::makeOperator(spec); }, sim_op);
  }
  /// One end: the transport's from `make`, its stream watched as `stream`, or without a factory `simulate()`'s.
  template <class Real, class Simulate, class Simulated>
  void makeEnd(const std::function<std::unique_ptr<Real>()>& make, std::unique_ptr<Real>& real, const char* stream,
               Simulate simulate, std::unique_ptr<Simulated>& simulated) {
    if (!make) {
      simulated = simulate();
      return;
    }
    real = make();
    inputs.push_back(real.get());
    input_names.push_back(stream);
  }
  core::Plant& plant() { return real_plant ? static_cast<core::Plant&>(*real_plant) : *sim_plant; }
  core::Operator& op() { return real_op ? static_cast<core::Operator&>(*real_op) : *sim_op; }

  /// Zero command and zero force, a few times so that they get through (a best-effort reader may drop one).
  void halt() {
    for (int i = 0; i < 5; ++i) {
      if (real_plant) real_plant->halt();
      if (real_op) real_op->halt();
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }

  /// ros_stats.json's "latency", "streams", "commands_sent" and "forces_sent" of the ends on the wire.
  void addStreams(nlohmann::json& j, const std::string& pose_topic, const std::string& stylus_topic) const {
    if (real_plant) {
      j["latency"] = latencyJson(real_plant->latency());
      const rt::StreamHealth& h = real_plant->poll();
      j["streams"]["pose"] = {{"topic", pose_topic}, {"messages", h.messages}, {"invalid", h.invalid_messages}};
      j["commands_sent"] = real_plant->commandsSent();
    }
    if (real_op) {
      const rt::StreamHealth& h = real_op->poll();
      j["streams"]["stylus"] = {{"topic", stylus_topic}, {"messages", h.messages}, {"invalid", h.invalid_messages}};
      j["forces_sent"] = real_op->forcesSent();
    }
  }
};

/// The stylus mapping's options as the command line gives them: the centre (X,Y,Z or 'capture') and the axes
/// as text; the scales go straight into the mapping.
struct MappingCli {
  std::string center = "0,0,0", forward_axis = "+y", left_axis = "-x";
};

/// --stylus-center, --stylus-forward, --stylus-left and the mapping's travels, limits, dead band and force scales.
inline void addMappingOptions(CLI::App& app, MappingCli& m, rt::HapticMapping& map) {
  app.add_option("--stylus-center", m.center, "neutral stylus position X,Y,Z (m), or 'capture' (first pose received)")
      ->capture_default_str();
  app.add_option("--stylus-forward", m.forward_axis, "stylus axis for +v: +x, -x, +y, -y, +z, -z")->capture_default_str();
  app.add_option("--stylus-left", m.left_axis, "stylus axis for +omega (turn left)")->capture_default_str();
  app.add_option("--forward-travel", map.forward_travel, "stylus half travel for |v| = --v-at-limit (m)")
      ->capture_default_str();
  app.add_option("--left-travel", map.left_travel, "stylus half travel for |omega| = --w-at-limit (m)")
      ->capture_default_str();
  app.add_option("--v-at-limit", map.v_at_limit, "v at full forward travel (m/s)")->capture_default_str();
  app.add_option("--w-at-limit", map.w_at_limit, "omega at full left travel (rad/s)")->capture_default_str();
  app.add_option("--deadband", map.deadband, "stylus dead band (m)")->capture_default_str();
  app.add_option("--force-scale", map.force_scale, "N rendered for a force worth a full-travel command")
      ->capture_default_str();
  app.add_option("--force-max", map.force_max, "stylus force clamp (N)")->capture_default_str();
}

/// The names a transport's --help gives its messages: ROS 1's "geometry_msgs/PoseStamped" or ROS 2's
/// "geometry_msgs/msg/PoseStamped", and the viewer of the markers.
struct WireNames {
  std::string pose, twist, wrench, omni, markers, viewer;
};

/// --pose-topic, --cmd-topic, --cmd-rate, --yaw-offset, --axle-offset, --velocity-tau, --arrival-times: the robot's
/// streams, into either transport's plant options (a rt::MocapPlantOptions with the two topics).
template <class PlantOptions>
void addRobotStreamOptions(CLI::App& app, PlantOptions& p, bool& arrival_times, const WireNames& wire) {
  app.add_option("--pose-topic", p.pose_topic, "robot pose from motion capture (" + wire.pose + ", Z-up)")
      ->capture_default_str();
  app.add_option("--cmd-topic", p.cmd_topic, "robot command (" + wire.twist + ")")->capture_default_str();
  app.add_option("--cmd-rate", p.cmd_rate_hz, "Twist publish rate (Hz, at most the loop rate)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--yaw-offset", p.calibration.yaw_offset, "robot heading = rigid-body yaw + this (rad)")
      ->capture_default_str();
  app.add_option("--axle-offset", p.calibration.axle_offset,
                 "wheel-axle centre = rigid-body origin + this along the heading (m)")
      ->capture_default_str();
  app.add_option("--velocity-tau", p.velocity_tau_s, "low-pass time constant of the q_r rate estimate (s)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--arrival-times", arrival_times,
               "differentiate poses over their arrival times instead of their header stamps");
}

/// --stylus-topic, --force-topic, --force-msg, --wrench-frame and the stylus mapping: the haptic device's streams,
/// into either transport's haptic options.
template <class HapticOptions>
void addStylusStreamOptions(CLI::App& app, HapticOptions& h, std::string& force_msg, MappingCli& mapping,
                            const WireNames& wire) {
  app.add_option("--stylus-topic", h.stylus_topic, "stylus tip pose (" + wire.pose + ", m)")->capture_default_str();
  app.add_option("--force-topic", h.force_topic, "feedback force to the haptic driver")->capture_default_str();
  app.add_option("--force-msg", force_msg, "omni (" + wire.omni + ") or wrench (" + wire.wrench + ")")
      ->check(CLI::IsMember({"omni", "wrench"}))
      ->capture_default_str();
  app.add_option("--wrench-frame", h.wrench_frame, "WrenchStamped frame_id (default: the stylus pose's)");
  addMappingOptions(app, mapping, h.mapping);
}

/// --sim-pose-topic, --sim-pose-rate, --markers-topic, --markers-rate, --frame-id, --robot-frame: what the lab's
/// tools see, into either transport's visualizer options.
template <class VisualizerOptions>
void addVisualizerOptions(CLI::App& app, VisualizerOptions& vis, const WireNames& wire) {
  app.add_option("--sim-pose-topic", vis.sim_pose_topic,
                 "a simulated plant's pose, published as PoseStamped for the lab's tooling (never the motion-capture "
                 "topic unless given); empty: none")
      ->capture_default_str();
  app.add_option("--sim-pose-rate", vis.sim_pose_rate_hz, "its rate (Hz)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--markers-topic", vis.markers_topic,
                 wire.viewer + " markers (" + wire.markers +
                     "): obstacles, path, goals, forces, detection radius, robot; empty: none")
      ->capture_default_str();
  app.add_option("--markers-rate", vis.rate_hz, "markers and TF rate (Hz), off the force loop")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--frame-id", vis.frame_id, "the world (motion-capture) frame of the markers and the TF")
      ->capture_default_str();
  app.add_option("--robot-frame", vis.robot_frame, "the robot's TF frame (empty: no TF)")->capture_default_str();
}

/// The centre and axes into `map` (`capture`: the centre is the first stylus pose), then the mapping's rules;
/// throws std::invalid_argument naming the option or listing the broken rules.
inline void parseMapping(const MappingCli& m, rt::HapticMapping& map, bool& capture) {
  capture = m.center == "capture";
  if (!capture) {
    const auto v = rt::parseVec3(m.center);
    if (!v) throw std::invalid_argument("--stylus-center '" + m.center + "' is not X,Y,Z (metres) or 'capture'");
    map.center = *v;
  }
  map.forward = rt::parseAxis(m.forward_axis);
  map.left = rt::parseAxis(m.left_axis);
  std::string all;
  for (const auto& p : map.problems()) all += "\n  " + p;
  if (!all.empty()) throw std::invalid_argument("stylus mapping:" + all);
}

/// Parses the command line: 0 for --help, kExitBadInput for a usage error, -1 to go on.
inline int parseHardwareCli(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;  // every usage error is bad input, as for conav
  }
  return -1;
}

/// The mains' common end: `load` the inputs and make the run folder `out` (kExitBadInput on bad input, named
/// by `program`), wait until the wire is `ready` (kExitNoData when it is not), run the transport's threads at
/// SCHED_FIFO N − 1 (they start with the wire and inherit it; the force loop runs at N) and `run`.
template <class Load, class Ready, class Run>
int runHardwareMain(const char* program, const std::string& out, int rt_priority, Load load, Ready ready, Run run) {
  try {
    load();
    io::prepareOutputDir(out);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitBadInput;
  }
  if (!ready()) return kExitNoData;
  if (rt_priority > 1) rt::setRealtimePriority(rt_priority - 1);
  try {
    return run();
  } catch (const io::OutputError& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", program, e.what());
    return 1;
  }
}

}  // namespace conav::app
