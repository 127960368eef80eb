#include "conav/ros/sim_node.hpp"

#include <CLI/CLI.hpp>
#include <ros/ros.h>

#include <signal.h>

#include <atomic>
#include <chrono>
#include <fstream>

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

}  // namespace

SimNode::SimNode(int& argc, char** argv, const char* node_name, std::string program)
    : program_(std::move(program)), argv0_(argv[0]) {
  ::ros::init(argc, argv, node_name, ::ros::init_options::NoSigintHandler);
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGUSR1, SIGUSR2}) sigaction(s, &sa, nullptr);
}

void SimNode::addFileOptions(CLI::App& app, const char* config_help, const char* scenario_help,
                             const char* out_help) {
  app.add_option("--config", config_, config_help)->required();
  app.add_option("--scenario", scenario_file_, scenario_help)->required();
  app.add_option("--out", out_, out_help)->required();
}

std::optional<int> SimNode::parse(CLI::App& app, int argc, char** argv) {
  app.add_option("--rt-priority", rt_priority_, "SCHED_FIFO priority of every thread of this node (0: normal)")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return std::nullopt;
}

bool SimNode::load(const std::function<void()>& checks) {
  if (rt_priority_ > 0) {
    const std::string why = rt::setRealtimePriority(rt_priority_);
    if (!why.empty()) log::warning(argv0_, "no SCHED_FIFO (" + why + ")");
  }
  try {
    params_ = config::loadParams(config_);
    scenario_ = sim::loadScenario(scenario_file_, params_);
    if (checks) checks();
    fs::create_directories(out_);
  } catch (const std::exception& e) {
    log::error(program_, e.what());
    return false;
  }
  return true;
}

void SimNode::loop(double period_s, const std::function<void()>& tick) const {
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
  auto deadline = Clock::now();
  while (!g_stop.load()) {
    deadline += period;
    rt::sleepUntil(deadline);
    tick();
  }
}

FaultRequests SimNode::pollFaults() {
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

double SimNode::now() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

void writeCsv(const fs::path& file, const char* header, const std::function<void(std::ostream&)>& rows) {
  std::ofstream f(file);
  f << header << '\n';
  f.precision(17);
  rows(f);
}

}  // namespace conav::ros
