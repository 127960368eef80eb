#include "conav/sim/episode_step.hpp"

#include <algorithm>
#include <limits>
#include <optional>

#include "conav/core/obstacles.hpp"
#include "conav/sim/latency.hpp"

namespace conav::sim {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace

EpisodeStep::EpisodeStep(const core::Params& params, core::Plant& plant, core::Operator& op, const Scenario& scenario,
                         core::GuidanceMode mode, StepLimits limits)
    : params_(params), plant_(plant), op_(&op), scenario_(scenario), mode_(mode), limits_(limits),
      supervisor_(params) {
  if (params_.latency.poseModel()) sensor_ = std::make_unique<PoseSensor>(params_.latency, params_.sim.dt);
  if (params_.latency.commandModel()) link_ = std::make_unique<CommandLink>(params_.latency, params_.sim.dt);
  force_rate_ = params_.latency.force_rate;
  movers_ = io::hasMovers(scenario_);
  if (movers_ && params_.latency.poseModel())
    obstacle_sensor_ = std::make_unique<ObstacleSensor>(params_.latency, params_.sim.dt, scenario_.obstacles, scenario_.motions);
  setMode(mode);
}

EpisodeStep::~EpisodeStep() = default;

void EpisodeStep::setMode(core::GuidanceMode mode) {
  mode_ = mode;
  guidance_ = std::make_unique<core::GuidanceController>(params_, mode_);
  guidance_->setBrakingDeceleration(plant_.brakingDeceleration());
}

void EpisodeStep::reset(const EpisodeSummary& identity) {
  plant_.reset(scenario_.start);
  op_->reset(scenario_.start, scenario_.goal);
  goal_ = scenario_.goal;
  next_switch_ = 0;
  guidance_->reset();
  standstill_.reset();
  summary_ = identity;
  summary_.outcome = Outcome::Timeout;
  summary_.reached_goal = summary_.collided = false;
  summary_.min_obstacle_distance = summary_.min_clearance = kInfinity;
  summary_.final_goal_distance = summary_.max_force = summary_.longest_standstill_s = 0.0;
  summary_.plans = summary_.plan_failures = 0;
  summary_.supervised_steps = 0;
  summary_.plan_times_s.clear();
  record_ = StepRecord{};
  out_ = core::GuidanceOutput{};
  out_.lambda_o = out_.lambda_c = out_.lambda_p = kInfinity;  // nothing measured yet
  plan_ = nullptr;
  sensed_ = plant_.state();
  correction_ = {};
  metrics_.reset(io::MetricsContext::from(params_, scenario_));
  if (sensor_) sensor_->reset(plant_.state(), identity.seed);
  if (obstacle_sensor_) obstacle_sensor_->reset(identity.seed);
  obstacles_now_.clear();
  if (link_) link_->reset();
  step_ = 0;
  ended_ = false;
}

void EpisodeStep::end(Outcome outcome) {
  ended_ = true;
  setOutcome(summary_, outcome);
}

EpisodeSummary EpisodeStep::finish(double duration_s, double wall_s, Outcome if_running) const {
  EpisodeSummary s = summary_;
  if (!ended_) setOutcome(s, if_running);
  s.duration_s = duration_s;
  s.wall_s = wall_s;
  s.steps = step_;
  s.metrics = metrics_.result(s.reached_goal, duration_s);
  return s;
}

void EpisodeStep::removeObserver(EpisodeObserver* observer) {
  observers_.erase(std::remove(observers_.begin(), observers_.end(), observer), observers_.end());
}

void EpisodeStep::idle(const StepInput& in) {
  const core::PlantState& s = plant_.state();
  op_->act({in.t, in.dt, s.pose, s.velocity, {}});
  plant_.step({}, in.dt);
}

std::size_t EpisodeStep::switchesDue(double t, const core::Vec2& p) const {
  std::size_t next = next_switch_;
  for (; next < scenario_.switches.size(); ++next) {
    const io::GoalSwitch& g = scenario_.switches[next];
    const core::Pose2& before = next == 0 ? scenario_.goal : scenario_.switches[next - 1].goal;
    if (g.timed() ? t < g.at : (p - before.position()).norm() > g.within) break;
  }
  return next;
}

std::optional<Outcome> EpisodeStep::ending(const StepInput& in) const {
  if (ended_) return summary_.outcome;
  const core::PlantState& s = plant_.state();
  if (s.collided) return Outcome::Collided;
  // The episode ends at the final goal; an operator that stopped at an earlier one waits for its switch.
  const bool last_goal = switchesDue(in.t, s.pose.position()) == scenario_.switches.size();
  // paper: the pilot stops 0.25 from the goal
  if (last_goal && (s.pose.position() - scenario_.finalGoal().position()).norm() <= params_.pilot.stop_distance)
    return Outcome::ReachedGoal;
  if (last_goal && op_->finished()) return Outcome::OperatorStopped;
  if (step_ >= limits_.max_steps || in.t >= limits_.timeout_s || (!in.hold && !s.pose.isFinite())) return Outcome::Timeout;
  return std::nullopt;
}

void EpisodeStep::notify(double t) const {
  if (plan_ != nullptr)
    for (auto* o : observers_) o->onPlan(*plan_, t);
  for (auto* o : observers_) o->onStep(record_, *guidance_);
}

namespace {

/// A held step's record: the person's intent and the robot's pose, no force, no command, nothing supervised.
void recordHeld(StepRecord& r, std::int64_t step, double t, const core::PlantState& s, const core::OperatorOutput& u,
                double lambda_all, const core::Pose2& sensed) {
  r.step = step;
  r.t = t;
  r.pose = s.pose;
  r.user = u.user;
  r.command = {};
  r.fc = r.fo = r.f = {};
  r.lambda_o = lambda_all;
  r.clearance = s.clearance;
  r.lambda_c = kInfinity;  // no f_c acts
  r.supervised = false;
  r.force_updated = true;
  r.sensed = sensed;
  r.op_command = u.command;
  r.exec = {};
  r.correction = r.felt = {};
}

/// A plan handed over on this step (none: nullptr) counted in the summary, found or not, with its time; its
/// path when it found one.
const core::Path* countPlan(const core::PlanResult* plan, EpisodeSummary& summary) {
  if (plan == nullptr) return nullptr;
  ++summary.plans;
  summary.plan_times_s.push_back(plan->total_s);
  if (!plan->found()) {
    ++summary.plan_failures;
    return nullptr;
  }
  return &plan->path;
}

}  // namespace

bool EpisodeStep::tick(const StepInput& in, PlanSource* plans) {
  plan_ = nullptr;
  if (ended_) return false;
  const core::PlantState& s = plant_.state();

  // The person changes their mind (the scenario's goals:): the operator re-aims, the metrics measure against it.
  for (const std::size_t due = switchesDue(in.t, s.pose.position()); next_switch_ < due; ++next_switch_) {
    goal_ = scenario_.switches[next_switch_].goal;
    op_->setGoal(goal_);
    metrics_.switchGoal(in.t, goal_.position());
  }

  // The summary's running figures, and termination in this order.
  standstill_.add(s.t, s.pose.position());
  summary_.longest_standstill_s = standstill_.longest();
  // Movers: where they are at the plant's time (the plant's contact uses the same positions).
  core::Span<core::Circle> all = in.obstacles;
  if (movers_) {
    core::obstaclesAt(scenario_.obstacles, scenario_.motions, s.t, obstacles_now_);
    all = obstacles_now_;
  }
  const double lambda_all = core::nearestObstacle(s.pose.position(), all).distance;
  summary_.min_obstacle_distance = std::min(summary_.min_obstacle_distance, lambda_all);
  summary_.min_clearance = std::min(summary_.min_clearance, s.clearance);
  summary_.final_goal_distance = (s.pose.position() - scenario_.finalGoal().position()).norm();
  if (const std::optional<Outcome> o = ending(in)) {
    end(*o);
    return false;
  }

  // What the guidance, the planner and the supervisor see; the operator sees the robot itself.
  sensed_ = sensor_ ? sensor_->sense(step_, s) : s;
  const core::PlantState& g = sensed_;
  // The obstacles as the guidance and the planner see them: movers through the motion capture (latency.pose_*).
  const core::Span<core::Circle> seen = obstacle_sensor_ ? core::Span<core::Circle>(obstacle_sensor_->sense(step_, all)) : all;

  if (in.hold) {
    // The watchdog holds the robot: zero force to the hand, zero velocity to the plant.
    const core::OperatorOutput u = op_->act({in.t, in.dt, s.pose, s.velocity, {}});
    recordHeld(record_, step_, in.t, s, u, lambda_all, g.pose);
    correction_ = {};
    metrics_.add(record_);
    if (link_) link_->deliver(step_, {});
    plant_.step({}, in.dt);
    ++step_;
    notify(in.t);
    return true;
  }

  // The force loop at latency.force_rate: Algorithm 2 and the plan hand-over run on its steps only, the
  // force is held (zero-order hold) in between.
  const bool update = RateGate(force_rate_, params_.sim.dt).due(step_);

  // Algorithm 1 on the runner's schedule; the guidance never waits for a plan.
  const core::Path* new_path = nullptr;
  if (update && core::usesPath(mode_) && plans != nullptr) {
    plan_ = plans->take(step_, g, seen, *guidance_);
    new_path = countPlan(plan_, summary_);
  }

  // Algorithm 2, the operator (eq. 9), the supervisory speed limit (off unless configured), the plant.
  // The literature's laws read u_h, the person's intent; the operator acts after the force, so it is the last tick's.
  if (update) out_ = guidance_->update({g.pose, g.velocity, seen, new_path, record_.user});
  else out_.path_swapped = false;
  // supervisor.feedback: felt adds the last tick's correction to f: the hand feels what the supervisor did.
  const core::ForceCommand felt{out_.f.v + correction_.v, out_.f.w + correction_.w};
  const core::OperatorOutput u = op_->act({in.t, in.dt, s.pose, s.velocity, felt});
  summary_.max_force = std::max(summary_.max_force, out_.f.norm());
  // cbf-filter executes the CBF's safe command in place of the person's, counted as the supervisor's acts are.
  core::SupervisedCommand sent{u.command, false};
  if (core::filtersCommand(mode_)) {
    sent.command = guidance_->safeCommand(u.command, g.pose);
    sent.acted = sent.command.v != u.command.v || sent.command.w != u.command.w;
  }
  const core::SupervisedCommand limited = supervisor_.filter(sent.command, g.pose, guidance_->activeObstacles());
  sent = {limited.command, sent.acted || limited.acted};
  summary_.supervised_steps += sent.acted ? 1 : 0;
  const core::Twist exec = sent.command;
  if (link_) sent.command = link_->deliver(step_, sent.command);
  record_ = makeStepRecord(step_, s, u, out_, lambda_all, sent);
  record_.t = in.t;
  record_.force_updated = update;
  record_.sensed = g.pose;
  record_.op_command = u.command;
  record_.exec = exec;
  record_.correction = correction_;
  record_.felt = felt;
  metrics_.add(record_);
  correction_ = supervisor_.feedback(u.command, exec);
  plant_.step(sent.command, in.dt);
  ++step_;
  notify(in.t);
  return true;
}

}  // namespace conav::sim
