// conav: validate configs, run episodes (and later batches, renders, benchmarks).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "conav/config/params_yaml.hpp"
#include "conav/core/kinematic_plant.hpp"
#include "conav/core/local_planner.hpp"
#include "conav/core/nh_rrt_star.hpp"
#include "conav/core/pilot.hpp"
#include "conav/sim/episode.hpp"
#include "conav/sim/logs.hpp"
#include "conav/sim/scenario.hpp"

namespace fs = std::filesystem;
using namespace conav;

namespace {

constexpr int kExitBadInput = 2;

int cmdValidate(const std::string& config_path) {
  try {
    const core::Params p = config::loadParams(config_path);
    std::printf("%s: valid (k = %g, lambda_a = %g, lambda_sf_obs = %g, dt = %g s, Prop. 3 bound = %.4f m, "
                "Lemma 1 bound |f| <= %.4f)\n",
                config_path.c_str(), p.guidance.k, p.guidance.lambda_a, p.planner.lambda_sf_obs, p.sim.dt,
                core::proposition3Bound(p.guidance.lambda_a, p.guidance.k, p.pilot.speed),
                core::totalForceBound(p.guidance));
    return 0;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
}

struct RunArgs {
  std::string config, scenario, plant = "kinematic", op = "pilot", out, planner = "nh-rrt",
                                condition = "proposed";
  std::int64_t seed = -1;
};

core::GuidanceMode modeOf(const std::string& c) {
  if (c == "collision-only") return core::GuidanceMode::CollisionOnly;
  if (c == "none") return core::GuidanceMode::None;
  return core::GuidanceMode::Proposed;
}

int cmdRun(const RunArgs& a) {
  core::Params params;
  sim::Scenario scenario;
  try {
    params = config::loadParams(a.config);
    if (!a.scenario.empty()) {
      scenario = sim::loadScenario(a.scenario, params);
    } else {
      scenario = sim::randomScenario(static_cast<std::uint64_t>(a.seed), params);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
  const auto seed = static_cast<std::uint64_t>(a.seed >= 0 ? a.seed : 1);
  try {
    sim::prepareOutputDir(a.out);
    core::KinematicPlant plant(params.robot.radius, scenario.obstacles);
    core::ReasonableHumanOperator op(params.pilot);
    std::unique_ptr<core::LocalPlanner> planner;
    if (a.planner == "direct") planner = std::make_unique<core::DirectRolloutPlanner>(params);
    else if (a.planner == "rs-rrt") planner = std::make_unique<core::ReedsSheppRrtStarPlanner>(params);
    else planner = std::make_unique<core::NhRrtStarPlanner>(params);
    sim::EpisodeOptions opt;
    opt.seed = seed;
    opt.mode = modeOf(a.condition);
    opt.condition = a.condition;
    sim::EpisodeRunner runner(params, plant, op, *planner, scenario, opt);
    sim::CsvLogWriter log(fs::path(a.out) / "log.csv");
    runner.addObserver(&log);
    sim::writeFileAtomic(fs::path(a.out) / "scenario.yaml", sim::dumpScenario(scenario));
    const sim::EpisodeSummary s = runner.run();
    sim::writeFileAtomic(fs::path(a.out) / "summary.json", sim::summaryJson(s));
    std::printf("%s: %s after %.2f s (%lld steps, %d plans, %d failed), min obstacle distance %.3f m, "
                "final goal distance %.3f m, max |f| %.3f; wrote %s/{log.csv,summary.json,scenario.yaml}\n",
                scenario.source.c_str(), sim::toString(s.outcome), s.duration_s, static_cast<long long>(s.steps),
                s.plans, s.plan_failures, s.min_obstacle_distance, s.final_goal_distance, s.max_force,
                a.out.c_str());
    return 0;
  } catch (const sim::OutputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitBadInput;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"conav: haptic-guided co-navigation testbed (Reactive and Safe Co-Navigation with Haptic "
               "Guidance, IROS 2023)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "conav 0.1.0");

  std::string validate_config;
  auto* validate = app.add_subcommand("validate", "Check a parameter file against every rule; exit 2 if invalid");
  validate->add_option("--config", validate_config, "parameter file (YAML)")->required();

  RunArgs run_args;
  auto* run = app.add_subcommand("run", "Run one episode and write log.csv, summary.json and scenario.yaml");
  run->add_option("--config", run_args.config, "parameter file (YAML), e.g. configs/paper.yaml")->required();
  run->add_option("--scenario", run_args.scenario, "scenario file (YAML)");
  run->add_option("--seed", run_args.seed,
                  "seeds the planner (default 1); without --scenario also draws a random scenario by the paper's "
                  "protocol (Section VI-A). A scenario file plus the seed of a run replays it exactly")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--plant", run_args.plant, "what is driven")
      ->check(CLI::IsMember({"kinematic"}))
      ->capture_default_str();
  run->add_option("--operator", run_args.op, "who steers")->check(CLI::IsMember({"pilot"}))->capture_default_str();
  run->add_option("--condition", run_args.condition, "which forces are fed back")
      ->check(CLI::IsMember({"proposed", "collision-only", "none"}))
      ->capture_default_str();
  run->add_option("--planner", run_args.planner,
                  "local planner: nh-rrt (the paper's NH-RRT*), rs-rrt (OMPL RRT* on Reeds-Shepp, baseline; "
                  "wall-clock budget, so not deterministic), direct (one control-law rollout)")
      ->check(CLI::IsMember({"nh-rrt", "rs-rrt", "direct"}))
      ->capture_default_str();
  run->add_option("--out", run_args.out, "output directory (created if missing)")->required();

  CLI11_PARSE(app, argc, argv);
  if (validate->parsed()) return cmdValidate(validate_config);
  if (run->parsed()) {
    if (run_args.scenario.empty() && run_args.seed < 0) {
      std::fprintf(stderr, "conav run: give a scenario, --scenario FILE or --seed N\n");
      return kExitBadInput;
    }
    return cmdRun(run_args);
  }
  return 0;
}
