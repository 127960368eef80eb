// The episode runner: fixed physics step, a force update every step, the
// planner on its deterministic schedule, termination on goal, collision or
// timeout, a per-step record for observers (log writer, renderer, viewer),
// and a summary. Observers watch; they never drive.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "conav/core/guidance.hpp"
#include "conav/core/local_planner.hpp"
#include "conav/core/operator.hpp"
#include "conav/core/plant.hpp"
#include "conav/core/supervisor.hpp"
#include "conav/io/episode_record.hpp"
#include "conav/io/scenario.hpp"

namespace conav::sim {

// The episode's records and its observers' interface are file-format data (conav::io); the step's code
// names them as its own.
using io::EpisodeObserver;
using io::EpisodeSummary;
using io::mixSeed;
using io::Outcome;
using io::percentile;
using io::Scenario;
using io::setOutcome;
using io::StepRecord;
using io::toString;

/// The row of one force-loop step from what the step computed (λ_o over all
/// obstacles, not only the active ones). The episode runner and the live
/// viewer both fill their rows with it, so both write the same log.
StepRecord makeStepRecord(std::int64_t step, const core::PlantState& state, const core::OperatorOutput& op,
                          const core::GuidanceOutput& guidance, double lambda_o);
/// The same with the command as the supervisory speed limit passed it on.
StepRecord makeStepRecord(std::int64_t step, const core::PlantState& state, const core::OperatorOutput& op,
                          const core::GuidanceOutput& guidance, double lambda_o, const core::SupervisedCommand& sent);

/// The deadlock detector: the longest time the robot stays within `radius` of
/// the spot where it arrived (a new spot starts once it is farther than that).
class StandstillTracker {
 public:
  explicit StandstillTracker(double radius = 0.05) : radius_(radius) {}
  void reset() {
    started_ = false;
    longest_ = 0.0;
  }
  void add(double t, const core::Vec2& position);
  double longest() const { return longest_; }

 private:
  double radius_;
  bool started_ = false;
  core::Vec2 anchor_ = core::Vec2::Zero();
  double since_ = 0.0, longest_ = 0.0;
};

/// Algorithm 1 on the deterministic schedule (conav run, and the viewer's
/// deterministic mode): a plan every sim.replan_period, plan i seeded by
/// (episode seed, tick i) and given planner.iterations. With
/// `skip_discarded`, a tick whose path Algorithm 2 would discard anyway
/// (GuidanceController::mayTakeNewPath) does not call the planner; since the
/// seed follows the tick, not the number of plans, every later plan is the
/// one it would have been, and the episode is the same step for step (for a
/// planner that follows its seed and iterations: not OMPL's Reeds-Shepp RRT*,
/// which has a wall-clock budget and OMPL's own random generator).
///
/// With sim.replan: event a tick plans only when a trigger holds: no plan yet,
/// Algorithm 2 holds no path, or the last plan it could have taken found none;
/// the active obstacle set differs from the last
/// plan's; q_g − q_r (eq. 4's look-ahead, which steady motion leaves alone and
/// a turn or a new speed moves) has moved more than sim.replan_goal_shift; the
/// length of P still ahead is less than half of |q_g − q_r| (P ends short of
/// where the person now heads); or
/// sim.replan_max_period has passed. The triggers' state advances whether or
/// not the plan is then skipped as discarded, so skipping still changes nothing.
class DeterministicPlanSchedule {
 public:
  DeterministicPlanSchedule(const core::Params& params, std::uint64_t seed, bool skip_discarded = true);

  /// At force-loop step `step`, before `guidance` updates: the plan of this
  /// tick, or nullptr (no tick, or a skipped one). A caller that does not ask
  /// on every step (latency.force_rate, a plan in flight) gets the tick it
  /// missed on the next step it asks. The result lives until the next call
  /// that plans.
  const core::PlanResult* plan(std::int64_t step, const core::PlantState& state, core::Span<core::Circle> all,
                               const core::GuidanceController& guidance, core::LocalPlanner& planner);

 private:
  std::int64_t every_;
  std::int64_t next_ = 0, last_step_ = -1;
  double detection_radius_;
  int iterations_;
  std::uint64_t seed_;
  bool skip_discarded_;
  bool warm_start_;  ///< planner.warm_start: hand the guidance's path P to the planner
  // sim.replan: event.
  bool event_;
  double dt_, t_ahead_, max_period_, goal_shift_;
  bool triggered_before_ = false;
  bool retry_ = false;  ///< the last plan that could have been taken found no path
  std::int64_t last_trigger_step_ = 0;
  core::Vec2 last_ahead_ = core::Vec2::Zero();
  std::vector<core::Circle> last_active_;
  std::vector<core::Circle> active_;
  core::PlanResult result_;
};

struct EpisodeOptions {
  std::uint64_t seed = 1;  ///< seeds every plan of the deterministic schedule
  core::GuidanceMode condition = core::GuidanceMode::Proposed;  ///< the guidance's forces (summary's "condition")
  /// DeterministicPlanSchedule's `skip_discarded`: the episode is the same
  /// either way; only `plans`, `plan_failures` and plans.csv's rows shrink.
  bool skip_discarded_plans = true;
};

class EpisodeRunner {
 public:
  EpisodeRunner(const core::Params& params, core::Plant& plant, core::Operator& op, core::LocalPlanner& planner,
                Scenario scenario, EpisodeOptions options = {});
  void addObserver(EpisodeObserver* observer) { observers_.push_back(observer); }
  EpisodeSummary run();

 private:
  core::Params params_;
  core::Plant& plant_;
  core::Operator& operator_;
  core::LocalPlanner& planner_;
  Scenario scenario_;
  EpisodeOptions options_;
  std::vector<EpisodeObserver*> observers_;
};

}  // namespace conav::sim
