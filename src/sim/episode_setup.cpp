#include "conav/sim/episode_setup.hpp"

#include <algorithm>
#include <stdexcept>

#include "conav/core/kinematic_plant.hpp"
#include "conav/core/nh_rrt_star.hpp"
#include "conav/core/pilot.hpp"
#ifdef CONAV_WITH_MUJOCO
#include "conav/sim/mujoco_plant.hpp"
#include "conav/sim/stylus_operator.hpp"
#endif

namespace conav::sim {

std::unique_ptr<core::Plant> makePlant(const EpisodeSpec& spec) {
  if (spec.plant == "kinematic")
    return std::make_unique<core::KinematicPlant>(spec.params.robot.radius, spec.scenario.obstacles);
#ifdef CONAV_WITH_MUJOCO
  if (spec.plant == "mujoco") return std::make_unique<MujocoPlant>(spec.scenario, spec.params);
#endif
  io::unknownName("plant", spec.plant, plantNames());
}

std::unique_ptr<core::Operator> makeOperator(const EpisodeSpec& spec) {
  if (spec.op == "pilot") return std::make_unique<core::ReasonableHumanOperator>(spec.params.pilot);
#ifdef CONAV_WITH_MUJOCO
  if (spec.op == "stylus") return std::make_unique<StylusOperator>(spec.params, spec.seed);
#endif
  io::unknownName("operator", spec.op, operatorNames());
}

std::unique_ptr<core::LocalPlanner> makePlanner(const EpisodeSpec& spec) {
  if (spec.planner == "nh-rrt") return std::make_unique<core::NhRrtStarPlanner>(spec.params);
  if (spec.planner == "rs-rrt") return std::make_unique<core::ReedsSheppRrtStarPlanner>(spec.params);
  if (spec.planner == "direct") return std::make_unique<core::DirectRolloutPlanner>(spec.params);
  io::unknownName("planner", spec.planner, plannerNames());
}

EpisodeSummary runEpisode(const EpisodeSpec& spec, const std::vector<EpisodeObserver*>& observers) {
  auto plant = makePlant(spec);
  auto op = makeOperator(spec);
  auto planner = makePlanner(spec);
  EpisodeOptions opt;
  opt.seed = spec.seed;
  opt.mode = parseCondition(spec.condition);
  opt.condition = spec.condition;
  EpisodeRunner runner(spec.params, *plant, *op, *planner, spec.scenario, opt);
  for (auto* o : observers) runner.addObserver(o);
  return runner.run();
}

}  // namespace conav::sim
