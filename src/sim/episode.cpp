#include "conav/sim/episode.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include "conav/core/obstacles.hpp"
#include "conav/io/episode_spec.hpp"
#include "conav/sim/episode_step.hpp"
#include "conav/sim/latency.hpp"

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

DeterministicPlanSchedule::DeterministicPlanSchedule(const core::Params& params, std::uint64_t seed,
                                                     bool skip_discarded)
    : every_(std::max<std::int64_t>(1, std::llround(params.sim.replan_period / params.sim.dt))),
      detection_radius_(params.guidance.detection_radius),
      iterations_(params.planner.iterations),
      seed_(seed),
      skip_discarded_(skip_discarded),
      warm_start_(params.planner.warm_start == core::Switch::On),
      event_(params.sim.replan == core::ReplanMode::Event),
      dt_(params.sim.dt),
      t_ahead_(params.tAhead()),
      max_period_(params.sim.replan_max_period),
      goal_shift_(params.sim.replan_goal_shift) {}

const core::PlanResult* DeterministicPlanSchedule::plan(std::int64_t step, const core::PlantState& s,
                                                        core::Span<core::Circle> all,
                                                        const core::GuidanceController& guidance,
                                                        core::LocalPlanner& planner) {
  if (step <= last_step_) {  // a new episode
    next_ = 0;
    triggered_before_ = false;
    retry_ = false;
  }
  last_step_ = step;
  if (step < next_) return nullptr;
  const auto tick = static_cast<std::uint64_t>(step / every_);
  next_ = (step / every_ + 1) * every_;
  core::selectActive(s.pose.position(), all, detection_radius_, active_);
  if (event_) {
    // q_g relative to q_r (eq. 4's look-ahead): steady motion leaves it alone, a turn or a new speed moves it.
    const core::Vec2 ahead = core::predictGoal(s.pose, s.velocity, t_ahead_).position() - s.pose.position();
    const core::Path& path = guidance.path();
    const double remaining =
        path.empty() ? 0.0 : core::remainingLength(path, core::projectOntoPath(path, s.pose.position()));
    auto same = [](const core::Circle& a, const core::Circle& b) {
      return a.center == b.center && a.radius == b.radius;
    };
    const bool same_obstacles = active_.size() == last_active_.size() &&
                                std::equal(active_.begin(), active_.end(), last_active_.begin(), same);
    const bool due = !triggered_before_ || retry_ || path.empty() || !same_obstacles ||
                     (ahead - last_ahead_).norm() > goal_shift_ || remaining < 0.5 * ahead.norm() ||
                     static_cast<double>(step - last_trigger_step_) * dt_ >= max_period_ - 0.5 * dt_;
    if (!due) return nullptr;
    triggered_before_ = true;
    last_trigger_step_ = step;
    last_ahead_ = ahead;
    last_active_ = active_;
  }
  const bool take = !(skip_discarded_ || event_) ||
                    guidance.mayTakeNewPath(s.pose, s.velocity, active_, planner.pathEndTolerance());
  retry_ = false;
  if (skip_discarded_ && !take) return nullptr;
  core::PlanBudget budget;
  budget.iterations = iterations_;
  budget.seed = mixSeed(seed_ ^ mixSeed(tick));
  core::PlanRequest request{s.pose, s.velocity, active_};
  if (warm_start_) request.warm_start = guidance.path().poses();  // P, as Algorithm 2 holds it now
  result_ = planner.plan(request, budget);
  // Event: a plan Algorithm 2 could have taken found nothing: try again on the next tick. Plans whose path would
  // be discarded do not count, so skipping them still changes nothing.
  retry_ = event_ && take && !result_.found();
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
  StepLimits limits;
  limits.max_steps = static_cast<std::int64_t>(std::ceil(params_.sim.timeout / dt));
  EpisodeStep step(params_, plant_, operator_, scenario_, options_.condition, limits);
  const std::unique_ptr<PlanSource> plans =
      deterministicPlans(params_, planner_, options_.seed, options_.skip_discarded_plans);

  EpisodeSummary identity;
  identity.seed = options_.seed;
  identity.plant = plant_.name();
  identity.operator_name = operator_.name();
  identity.planner = planner_.name();
  identity.condition = io::name(options_.condition);
  identity.scenario = scenario_.source;
  identity.protocol = scenario_.protocol;
  step.reset(identity);
  for (auto* o : observers_) o->onStart(scenario_, params_);
  for (auto* o : observers_) step.addObserver(o);  // the step tells them of every tick

  StepInput in;
  in.dt = dt;
  in.obstacles = core::Span<core::Circle>(scenario_.obstacles);
  for (;;) {
    in.t = plant_.state().t;
    if (!step.tick(in, plans.get())) break;
  }
  const EpisodeSummary sum =
      step.finish(plant_.state().t, std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count());
  for (auto* o : observers_) o->onEnd(sum);
  return sum;
}

}  // namespace conav::sim
