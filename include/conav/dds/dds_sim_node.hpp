// What the simulated lab's two DDS participants (conav_ros2_sim_robot,
// conav_ros2_sim_stylus) share, as ros::runSimNode does for ROS 1: fault
// injection by signal (SIGUSR1 toggles the node's stream, SIGUSR2 asks for one
// NaN), the --config/--scenario/--out/--domain-id/--rt-priority options,
// SCHED_FIFO before the participant (Cyclone's threads inherit it), and the
// fixed-rate loop on the steady clock until SIGINT or SIGTERM.
#pragma once

#include <filesystem>
#include <string>

#include "conav/core/params.hpp"
#include "conav/dds/dds_entities.hpp"
#include "conav/io/scenario.hpp"
#include "conav/rt/loopback_lab.hpp"

namespace CLI {
class App;
}

namespace conav::dds {

using rt::FaultRequests;

class SimNodeBody {
 public:
  virtual ~SimNodeBody() = default;
  virtual void addOptions(CLI::App& app) = 0;
  /// Checks of the node's own options (topic names included); throw std::invalid_argument on bad input.
  virtual void check() {}
  virtual void start(Participant& participant, const core::Params& params, const io::Scenario& scenario) = 0;
  virtual double period() const = 0;
  virtual void tick(const FaultRequests& faults) = 0;
  /// After SIGINT or SIGTERM, with the readers gone: the node's records.
  virtual void stop() = 0;
  virtual void writeFiles(const std::filesystem::path& out) = 0;
};

/// Runs `body` as the DDS participant `node_name` ("/conav_sim_robot"), its --help headed by `what` ("PROGRAM: what
/// it simulates") and the wire it is on; the exit code (2 on bad input).
int runSimNode(int argc, char** argv, const char* node_name, const std::string& what, SimNodeBody& body);

/// Seconds on the steady clock (CLOCK_MONOTONIC), the time base of the nodes' records.
inline double steadyNow() { return rt::clockSeconds(core::steadyClock()); }

}  // namespace conav::dds
