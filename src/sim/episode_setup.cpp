#include "conav/sim/episode_setup.hpp"

#include <algorithm>
#include <stdexcept>

#include "conav/core/kinematic_plant.hpp"
#include "conav/core/nh_rrt_star.hpp"
#include "conav/core/pilot.hpp"
#include "conav/sim/script_operator.hpp"
#ifdef CONAV_WITH_MUJOCO
#include "conav/sim/mujoco_plant.hpp"
#include "conav/sim/stylus_operator.hpp"
#endif

namespace conav::sim {

std::unique_ptr<core::Plant> makePlant(const EpisodeSpec& spec) {
  switch (spec.plant) {
    case io::PlantKind::Kinematic:
      return std::make_unique<core::KinematicPlant>(spec.params.robot.radius, spec.scenario.obstacles,
                                                    spec.scenario.motions);
    case io::PlantKind::Mujoco:
#ifdef CONAV_WITH_MUJOCO
      return std::make_unique<MujocoPlant>(spec.scenario, spec.params.robot, physicsStep(spec.params));
#endif
      break;
  }
  io::unknownName("plant", io::name(spec.plant), plantNames());
}

std::unique_ptr<core::Operator> makeOperator(const EpisodeSpec& spec) {
  switch (spec.op) {
    case io::OperatorKind::Pilot: return std::make_unique<core::ReasonableHumanOperator>(spec.params.pilot);
    case io::OperatorKind::Script:
      return std::make_unique<ScriptOperator>(spec.script.empty() ? builtinScript(spec.params.robot)
                                                                   : loadScript(spec.script, spec.params.robot));
    case io::OperatorKind::Stylus:
#ifdef CONAV_WITH_MUJOCO
      return std::make_unique<StylusOperator>(spec.params.stylus, spec.params.pilot, spec.params.sim.dt, spec.seed,
                                              modelsDir(), spec.scenario.obstacles,
                                              spec.scenario.motions);
#endif
      break;
  }
  io::unknownName("operator", io::name(spec.op), operatorNames());
}

std::unique_ptr<core::LocalPlanner> makePlanner(const EpisodeSpec& spec) {
  switch (spec.planner) {
    case io::PlannerKind::NhRrt: return std::make_unique<core::NhRrtStarPlanner>(core::PlannerSetup::from(spec.params));
    case io::PlannerKind::RsRrt: return std::make_unique<core::ReedsSheppRrtStarPlanner>(core::PlannerSetup::from(spec.params));
    case io::PlannerKind::Direct: return std::make_unique<core::DirectRolloutPlanner>(core::PlannerSetup::from(spec.params));
  }
  io::unknownName("planner", io::name(spec.planner), plannerNames());
}

EpisodeSummary runEpisode(const EpisodeSpec& spec, const std::vector<EpisodeObserver*>& observers) {
  auto plant = makePlant(spec);
  auto op = makeOperator(spec);
  auto planner = makePlanner(spec);
  EpisodeOptions opt;
  opt.seed = spec.seed;
  opt.condition = spec.condition;
  EpisodeRunner runner(spec.params, *plant, *op, *planner, spec.scenario, opt);
  for (auto* o : observers) runner.addObserver(o);
  return runner.run();
}

}  // namespace conav::sim
