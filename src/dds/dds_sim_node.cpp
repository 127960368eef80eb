#include "conav/dds/dds_sim_node.hpp"

#include <CLI/CLI.hpp>

#include <string>

#include "conav/core/log.hpp"
#include "conav/rt/timing.hpp"

namespace fs = std::filesystem;

namespace conav::dds {

int runSimNode(int argc, char** argv, const char* node_name, const std::string& what, SimNodeBody& body) {
  rt::installLabSignals();
  CLI::App app{what + ", on ROS 2's wire (Cyclone DDS)"};
  std::string config, scenario_file;
  fs::path out;
  long domain_id = 0;
  int rt_priority = 0;
  app.add_option("--config", config, "parameter file")->required();
  app.add_option("--scenario", scenario_file, "scenario file")->required();
  app.add_option("--out", out, "directory of the node's records")->required();
  app.add_option("--domain-id", domain_id, "DDS domain (ROS_DOMAIN_ID), 0-232")->capture_default_str();
  body.addOptions(app);
  app.add_option("--rt-priority", rt_priority, "SCHED_FIFO priority of every thread of this node (0: normal)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  rt::LabNodeInputs in;
  try {
    checkDomainId(domain_id);
    body.check();
    in = rt::loadLabNodeInputs(config, scenario_file, out);
  } catch (const std::exception& e) {
    log::error(node_name, e.what());
    return 2;
  }
  // Before the participant: Cyclone's threads inherit it.
  if (rt_priority > 0) {
    const std::string why = rt::setRealtimePriority(rt_priority);
    if (!why.empty()) log::warning(node_name, "no SCHED_FIFO (" + why + ")");
  }
  {
    Participant participant(static_cast<std::uint32_t>(domain_id), node_name);
    body.start(participant, in.params, in.scenario);
    rt::runUntilStopped(body.period(), [&](const FaultRequests& f) { body.tick(f); });
    body.stop();
  }
  body.writeFiles(out);
  return 0;
}

}  // namespace conav::dds
