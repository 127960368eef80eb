#include "conav/ros/sim_node.hpp"

#include <CLI/CLI.hpp>

#include <signal.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <string>

#include "conav/config/params_yaml.hpp"
#include "conav/core/log.hpp"
#include "conav/rt/timing.hpp"

namespace fs = std::filesystem;
using conav::rt::Clock;

namespace conav::ros {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_toggle_pause{0};
std::atomic<int> g_inject_nan{0};

extern "C" void onSignal(int sig) {
  if (sig == SIGUSR1) g_toggle_pause.fetch_add(1);
  else if (sig == SIGUSR2) g_inject_nan.fetch_add(1);
  else g_stop.store(true);
}

void installSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGUSR1, SIGUSR2}) sigaction(s, &sa, nullptr);
}

/// The faults asked for since the last call (several signals between two ticks count once).
class FaultPoll {
 public:
  FaultRequests poll() {
    FaultRequests f;
    const int toggles = g_toggle_pause.load();
    if (toggles != pauses_seen_) {
      pauses_seen_ = toggles;
      f.toggle_pause = true;
    }
    const int nans = g_inject_nan.load();
    if (nans != nans_seen_) {
      nans_seen_ = nans;
      f.inject_nan = true;
    }
    return f;
  }

 private:
  int pauses_seen_ = 0, nans_seen_ = 0;
};

/// Calls `body.tick` every period (absolute deadlines, no drift) until SIGINT or SIGTERM.
void loop(SimNodeBody& body) {
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(body.period()));
  FaultPoll faults;
  auto deadline = Clock::now();
  while (!g_stop.load()) {
    deadline += period;
    rt::sleepUntil(deadline);
    body.tick(faults.poll());
  }
}

}  // namespace

int runSimNode(int argc, char** argv, const SimNodeInfo& info, SimNodeBody& body) {
  ::ros::init(argc, argv, info.node_name, ::ros::init_options::NoSigintHandler);
  installSignalHandlers();
  CLI::App app{info.description};
  std::string config, scenario_file;
  fs::path out;
  int rt_priority = 0;
  app.add_option("--config", config, info.config_help)->required();
  app.add_option("--scenario", scenario_file, info.scenario_help)->required();
  app.add_option("--out", out, info.out_help)->required();
  body.addOptions(app);
  app.add_option("--rt-priority", rt_priority, "SCHED_FIFO priority of every thread of this node (0: normal)")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  // Before the first NodeHandle: roscpp's threads inherit it.
  if (rt_priority > 0) {
    const std::string why = rt::setRealtimePriority(rt_priority);
    if (!why.empty()) log::warning(argv[0], "no SCHED_FIFO (" + why + ")");
  }
  core::Params params;
  io::Scenario scenario;
  try {
    params = config::loadParams(config);
    scenario = io::loadScenario(scenario_file, params);
    body.check();
    fs::create_directories(out);
  } catch (const std::exception& e) {
    log::error(info.program, e.what());
    return 2;
  }

  ::ros::NodeHandle nh;
  body.start(nh, params, scenario);
  ::ros::AsyncSpinner spinner(1);
  spinner.start();
  loop(body);
  spinner.stop();
  body.writeFiles(out);
  ::ros::shutdown();
  return 0;
}

double steadyNow() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

void writeCsv(const fs::path& file, const char* header, const std::function<void(std::ostream&)>& rows) {
  std::ofstream f(file);
  f << header << '\n';
  f.precision(17);
  rows(f);
}

}  // namespace conav::ros
