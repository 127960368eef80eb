#include "conav/sim/episode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "conav/core/obstacles.hpp"

namespace conav::sim {

StepRecord makeStepRecord(std::int64_t step, const core::PlantState& s, const core::OperatorOutput& u,
                          const core::GuidanceOutput& g, double lambda_o) {
  StepRecord rec;
  rec.step = step;
  rec.t = s.t;
  rec.pose = s.pose;
  rec.user = u.user;
  rec.command = u.command;
  rec.fc = g.fc;
  rec.fo = g.fo;
  rec.f = g.f;
  rec.lambda_o = lambda_o;
  rec.lambda_p = g.lambda_p;
  rec.clearance = s.clearance;
  rec.lambda_c = g.lambda_c;
  rec.goal = g.goal.goal;
  rec.path_length = g.path_remaining;
  rec.has_path = g.has_path;
  return rec;
}

StepRecord makeStepRecord(std::int64_t step, const core::PlantState& s, const core::OperatorOutput& u,
                          const core::GuidanceOutput& g, double lambda_o, const core::SupervisedCommand& sent) {
  StepRecord rec = makeStepRecord(step, s, u, g, lambda_o);
  rec.command = sent.command;
  rec.supervised = sent.acted;
  return rec;
}

void StandstillTracker::add(double t, const core::Vec2& p) {
  if (!started_ || !((p - anchor_).norm() <= radius_)) {
    started_ = true;
    anchor_ = p;
    since_ = t;
  }
  longest_ = std::max(longest_, t - since_);
}

const char* toString(Outcome o) {
  switch (o) {
    case Outcome::ReachedGoal: return "reached_goal";
    case Outcome::Collided: return "collided";
    case Outcome::Timeout: return "timeout";
    case Outcome::OperatorStopped: return "operator_stopped";
  }
  return "unknown";
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double rank = std::ceil(p / 100.0 * static_cast<double>(v.size()));
  const std::size_t i = rank < 1.0 ? 0 : std::min(v.size() - 1, static_cast<std::size_t>(rank) - 1);
  return v[i];
}

DeterministicPlanSchedule::DeterministicPlanSchedule(const core::Params& params, std::uint64_t seed,
                                                     bool skip_discarded)
    : every_(std::max<std::int64_t>(1, std::llround(params.sim.replan_period / params.sim.dt))),
      detection_radius_(params.guidance.detection_radius),
      iterations_(params.planner.iterations),
      seed_(seed),
      skip_discarded_(skip_discarded) {}

const core::PlanResult* DeterministicPlanSchedule::plan(std::int64_t step, const core::PlantState& s,
                                                        core::Span<core::Circle> all,
                                                        const core::GuidanceController& guidance,
                                                        core::LocalPlanner& planner) {
  if (step % every_ != 0) return nullptr;
  const auto tick = static_cast<std::uint64_t>(step / every_);
  core::selectActive(s.pose.position(), all, detection_radius_, active_);
  if (skip_discarded_ && !guidance.mayTakeNewPath(s.pose, s.velocity, active_, planner.pathEndTolerance()))
    return nullptr;
  core::PlanBudget budget;
  budget.iterations = iterations_;
  budget.seed = mixSeed(seed_ ^ mixSeed(tick));
  result_ = planner.plan({s.pose, s.velocity, active_}, budget);
  return &result_;
}

EpisodeRunner::EpisodeRunner(const core::Params& params, core::Plant& plant, core::Operator& op,
                             core::LocalPlanner& planner, Scenario scenario, EpisodeOptions options)
    : params_(params),
      plant_(plant),
      operator_(op),
      planner_(planner),
      scenario_(std::move(scenario)),
      options_(std::move(options)) {}

EpisodeSummary EpisodeRunner::run() {
  const auto wall0 = std::chrono::steady_clock::now();
  const double dt = params_.sim.dt;
  const auto max_steps = static_cast<std::int64_t>(std::ceil(params_.sim.timeout / dt));
  const double goal_radius = params_.pilot.stop_distance;  // paper: the pilot stops 0.25 from the goal

  core::GuidanceController guidance(params_, options_.mode);
  guidance.setBrakingDeceleration(plant_.brakingDeceleration());
  DeterministicPlanSchedule schedule(params_, options_.seed, options_.skip_discarded_plans);
  const core::SpeedSupervisor supervisor(params_);
  const core::Span<core::Circle> all(scenario_.obstacles);

  plant_.reset(scenario_.start);
  operator_.reset(scenario_.start, scenario_.goal);
  for (auto* o : observers_) o->onStart(scenario_, params_);

  EpisodeSummary sum;
  sum.seed = options_.seed;
  sum.plant = plant_.name();
  sum.operator_name = operator_.name();
  sum.planner = planner_.name();
  sum.condition = options_.condition;
  sum.scenario = scenario_.source;
  sum.protocol = scenario_.protocol;
  sum.min_obstacle_distance = std::numeric_limits<double>::infinity();
  sum.min_clearance = std::numeric_limits<double>::infinity();

  StepRecord rec;
  StandstillTracker standstill;
  std::int64_t step = 0;
  for (;; ++step) {
    const core::PlantState& s = plant_.state();
    standstill.add(s.t, s.pose.position());
    const double lambda_all = core::nearestObstacle(s.pose.position(), all).distance;
    sum.min_obstacle_distance = std::min(sum.min_obstacle_distance, lambda_all);
    sum.min_clearance = std::min(sum.min_clearance, s.clearance);
    const double goal_distance = (s.pose.position() - scenario_.goal.position()).norm();
    sum.final_goal_distance = goal_distance;
    if (s.collided) {
      sum.outcome = Outcome::Collided;
      break;
    }
    if (goal_distance <= goal_radius) {
      sum.outcome = Outcome::ReachedGoal;
      break;
    }
    if (operator_.finished()) {
      sum.outcome = Outcome::OperatorStopped;
      break;
    }
    if (step >= max_steps || !s.pose.isFinite()) {
      sum.outcome = Outcome::Timeout;
      break;
    }

    // Algorithm 1 on the deterministic schedule; guidance never waits longer than one plan.
    const core::Path* new_path = nullptr;
    const core::PlanResult* plan =
        options_.mode == core::GuidanceMode::Proposed ? schedule.plan(step, s, all, guidance, planner_) : nullptr;
    if (plan != nullptr) {
      ++sum.plans;
      sum.plan_times_s.push_back(plan->total_s);
      if (!plan->found()) ++sum.plan_failures;
      else new_path = &plan->path;
      for (auto* o : observers_) o->onPlan(*plan, s.t);
    }

    const core::GuidanceOutput& g = guidance.update({s.pose, s.velocity, all, new_path});
    const core::OperatorOutput u = operator_.act({s.t, dt, s.pose, s.velocity, g.f});
    sum.max_force = std::max(sum.max_force, g.f.norm());

    // The supervisory speed limit (off unless configured) sees the obstacles the guidance sees.
    const core::SupervisedCommand sent = supervisor.filter(u.command, s.pose, guidance.activeObstacles());
    sum.supervised_steps += sent.acted ? 1 : 0;

    rec = makeStepRecord(step, s, u, g, lambda_all, sent);
    for (auto* o : observers_) o->onStep(rec, guidance);

    plant_.step(sent.command, dt);
  }
  const core::PlantState& s = plant_.state();
  sum.reached_goal = sum.outcome == Outcome::ReachedGoal;
  sum.collided = sum.outcome == Outcome::Collided;
  sum.duration_s = s.t;
  sum.steps = step;
  sum.longest_standstill_s = standstill.longest();
  sum.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  for (auto* o : observers_) o->onEnd(sum);
  return sum;
}

}  // namespace conav::sim
