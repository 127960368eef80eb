// What the simulated lab's two nodes (conav_ros_sim_robot, conav_ros_sim_stylus) share: ROS set-up without
// roscpp's SIGINT handler, fault injection by signal (SIGUSR1 toggles the node's stream, SIGUSR2 asks for one
// NaN), the --config/--scenario/--out/--rt-priority options, SCHED_FIFO before the first NodeHandle, and the
// fixed-rate loop on the steady clock until SIGINT or SIGTERM.
#pragma once

#include <filesystem>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>

#include "conav/core/params.hpp"
#include "conav/sim/scenario.hpp"

namespace CLI {
class App;
}

namespace conav::ros {

/// The faults asked for by signal since the last poll.
struct FaultRequests {
  bool toggle_pause = false;  ///< SIGUSR1: turn the node's stream off, or back on
  bool inject_nan = false;    ///< SIGUSR2: the next message carries a NaN
};

class SimNode {
 public:
  /// ros::init as `node_name` (taking the ROS arguments out of argv) and the signal handlers. `program` names
  /// the node in its messages ("conav_ros_sim_robot: ...").
  SimNode(int& argc, char** argv, const char* node_name, std::string program);

  /// Adds --config, --scenario and --out with the node's own help texts.
  void addFileOptions(CLI::App& app, const char* config_help, const char* scenario_help, const char* out_help);
  /// Adds --rt-priority (the last option) and parses; the exit code when the program ends here (--help, a
  /// usage error), else nothing.
  std::optional<int> parse(CLI::App& app, int argc, char** argv);
  /// SCHED_FIFO when asked for (before the first NodeHandle, so that roscpp's threads inherit it), then the
  /// config, the scenario, the node's own `checks` (which throw on bad input) and the output folder; false
  /// after saying why when one of them is bad.
  bool load(const std::function<void()>& checks = {});

  const core::Params& params() const { return params_; }
  const sim::Scenario& scenario() const { return scenario_; }
  const std::filesystem::path& out() const { return out_; }

  /// Calls `tick` every `period_s` seconds (absolute deadlines, no drift) until SIGINT or SIGTERM.
  void loop(double period_s, const std::function<void()>& tick) const;
  /// The faults asked for since the last call.
  FaultRequests pollFaults();

  /// Seconds on the steady clock (CLOCK_MONOTONIC), the time base of the nodes' records.
  static double now();

 private:
  std::string program_, argv0_;
  std::string config_, scenario_file_;
  std::filesystem::path out_;
  int rt_priority_ = 0;
  core::Params params_;
  sim::Scenario scenario_;
  int pauses_seen_ = 0, nans_seen_ = 0;
};

/// Writes `file`: the header line, then what `rows` writes, with 17 significant digits.
void writeCsv(const std::filesystem::path& file, const char* header, const std::function<void(std::ostream&)>& rows);

}  // namespace conav::ros
