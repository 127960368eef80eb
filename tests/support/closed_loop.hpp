// The guidance → operator → plant cycle built from core parts only, for the core tests that need whole
// episodes (core cannot use sim::EpisodeStep): Algorithm 1 on the periodic deterministic schedule, Algorithm 2,
// the operator fed f, the plant, ended as the episode step ends an episode. tests/sim/test_episode_step.cpp
// checks that the step drives the same episode.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "conav/core/guidance.hpp"
#include "conav/core/local_planner.hpp"
#include "conav/core/obstacles.hpp"
#include "conav/core/operator.hpp"
#include "conav/core/plant.hpp"
#include "conav/core/random.hpp"

namespace conav::test {

struct LoopResult {
  bool reached = false, collided = false;
  double min_lambda = std::numeric_limits<double>::infinity();  ///< closest approach of the robot centre to an edge
  std::int64_t steps = 0;                                       ///< ticks the plant was stepped
};

/// From `start` to `goal` among `obstacles`: every sim.replan_period, plan i of `planner` from q_r to the active
/// obstacles (guidance.detection_radius) with planner.iterations, seeded mixSeed(seed ^ mixSeed(i)); every sim.dt,
/// Algorithm 2 with the newest path found, the operator given f, the plant given its command. Ends on contact,
/// within pilot.stop_distance of the goal, when the operator is done or after sim.timeout.
inline LoopResult closedLoop(const core::Params& params, core::Plant& plant, core::Operator& op,
                             core::LocalPlanner& planner, const core::Pose2& start, const core::Pose2& goal,
                             const std::vector<core::Circle>& obstacles, std::uint64_t seed) {
  core::GuidanceController guidance(params, core::GuidanceMode::Proposed);
  guidance.setBrakingDeceleration(plant.brakingDeceleration());
  plant.reset(start);
  op.reset(start, goal);
  const double dt = params.sim.dt;
  const auto replan_every = std::max<std::int64_t>(1, std::llround(params.sim.replan_period / dt));
  const auto max_steps = static_cast<std::int64_t>(std::ceil(params.sim.timeout / dt));
  std::vector<core::Circle> active;
  LoopResult out;
  core::PlanResult plan;
  for (;; ++out.steps) {
    const core::PlantState& s = plant.state();
    out.min_lambda = std::min(out.min_lambda, core::nearestObstacle(s.pose.position(), obstacles).distance);
    if (s.collided) {
      out.collided = true;
      break;
    }
    if ((s.pose.position() - goal.position()).norm() <= params.pilot.stop_distance) {
      out.reached = true;
      break;
    }
    if (op.finished() || out.steps >= max_steps) break;
    const core::Path* fresh = nullptr;
    if (out.steps % replan_every == 0) {
      core::selectActive(s.pose.position(), obstacles, params.guidance.detection_radius, active);
      core::PlanBudget budget;
      budget.iterations = params.planner.iterations;
      budget.seed = core::mixSeed(seed ^ core::mixSeed(static_cast<std::uint64_t>(out.steps / replan_every)));
      plan = planner.plan({s.pose, s.velocity, active}, budget);
      if (plan.found()) fresh = &plan.path;
    }
    const core::GuidanceOutput& g = guidance.update({s.pose, s.velocity, obstacles, fresh});
    plant.step(op.act({s.t, dt, s.pose, s.velocity, g.f}).command, dt);
  }
  return out;
}

}  // namespace conav::test
