#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "conav/config/params_yaml.hpp"
#include "conav/sim/episode_setup.hpp"
#include "conav/sim/logs.hpp"
#include "conav/sim/scenario.hpp"

namespace fs = std::filesystem;

namespace conav::app {

void addEpisodeOptions(CLI::App* sub, EpisodeArgs& a, bool with_scenario) {
  sub->add_option("--config", a.config, "parameter file (YAML), e.g. configs/paper.yaml")->required();
  if (with_scenario) sub->add_option("--scenario", a.scenario, "scenario file (YAML)");
  sub->add_option("--seed", a.seed,
                  "seeds the planner (default 1); without --scenario also draws a random scenario by the paper's "
                  "protocol (Section VI-A). A scenario file plus the seed of a run replays it exactly")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--plant", a.plant, "what is driven: kinematic (eq. 8, the paper's model), mujoco (Jetbot physics)")->check(CLI::IsMember(sim::plantNames()))->capture_default_str();
  sub->add_option("--operator", a.op, "who steers: pilot (eq. 9 virtual pilot), stylus (the pilot's hand on the MuJoCo stylus)")
      ->check(CLI::IsMember(sim::operatorNames()))
      ->capture_default_str();
  sub->add_option("--condition", a.condition,
                  "which forces are fed back: proposed (f_c + f_o, the paper), collision-only (f_c), none")
      ->check(CLI::IsMember(sim::conditionNames()))
      ->capture_default_str();
  sub->add_option("--planner", a.planner,
                  "local planner: nh-rrt (the paper's NH-RRT*), rs-rrt (OMPL RRT* on Reeds-Shepp, baseline; "
                  "wall-clock budget, so not deterministic), direct (one control-law rollout)")
      ->check(CLI::IsMember(sim::plannerNames()))
      ->capture_default_str();
}

sim::EpisodeSpec loadEpisodeSpec(const EpisodeArgs& a) {
  if (a.scenario.empty() && a.seed < 0)
    throw std::runtime_error("give a scenario: --scenario FILE, or --seed N for a random one");
  sim::EpisodeSpec spec;
  try {
    spec.params = config::loadParams(a.config);
    spec.scenario = a.scenario.empty() ? sim::randomScenario(static_cast<std::uint64_t>(a.seed), spec.params)
                                       : sim::loadScenario(a.scenario, spec.params);
  } catch (const std::exception& e) {
    throw std::runtime_error(e.what());
  }
  spec.plant = a.plant;
  spec.op = a.op;
  spec.planner = a.planner;
  spec.condition = a.condition;
  spec.seed = static_cast<std::uint64_t>(a.seed >= 0 ? a.seed : 1);
  return spec;
}

namespace {

int runOne(const EpisodeArgs& args, const std::string& out) {
  sim::EpisodeSpec spec;
  try {
    spec = loadEpisodeSpec(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "conav run: %s\n", e.what());
    return kExitBadInput;
  }
  try {
    sim::prepareOutputDir(out);
    sim::CsvLogWriter log(fs::path(out) / "log.csv");
    sim::writeFileAtomic(fs::path(out) / "scenario.yaml", sim::dumpScenario(spec.scenario));
    const sim::EpisodeSummary s = sim::runEpisode(spec, {&log});
    sim::writeFileAtomic(fs::path(out) / "summary.json", sim::summaryJson(s));
    std::printf("%s: %s after %.2f s (%lld steps, %d plans, %d failed), min obstacle distance %.3f m, "
                "final goal distance %.3f m, max |f| %.3f; wrote %s/{log.csv,summary.json,scenario.yaml}\n",
                spec.scenario.source.c_str(), sim::toString(s.outcome), s.duration_s,
                static_cast<long long>(s.steps), s.plans, s.plan_failures, s.min_obstacle_distance,
                s.final_goal_distance, s.max_force, out.c_str());
    return 0;
  } catch (const sim::OutputError& e) {
    std::fprintf(stderr, "conav run: %s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace

void addRunCommand(CLI::App& app, Registry& registry) {
  auto args = std::make_shared<EpisodeArgs>();
  auto out = std::make_shared<std::string>();
  auto* sub = app.add_subcommand("run", "Run one episode and write log.csv, summary.json and scenario.yaml");
  addEpisodeOptions(sub, *args);
  sub->add_option("--out", *out, "output directory (created if missing)")->required();
  registry.add(sub, [args, out]() { return runOne(*args, *out); });
}

}  // namespace conav::app
