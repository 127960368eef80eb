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
#include "conav/sim/scenario.hpp"

namespace conav::sim {

/// One force-loop tick, as logged (one row of log.csv).
struct StepRecord {
  std::int64_t step = 0;
  double t = 0.0;
  core::Pose2 pose;
  core::Twist user;      ///< q̇_u
  core::Twist command;   ///< what reached the plant
  core::ForceCommand fc, fo, f;
  double lambda_o = 0.0;    ///< nearest obstacle edge over all obstacles (+inf: none)
  double lambda_p = 0.0;
  double clearance = 0.0;   ///< plant-reported robot geometry clearance
  double lambda_c = 0.0;    ///< the distance f_c acted on: λ_o of its obstacle less the stopping distance (+inf: none)
  core::Pose2 goal;         ///< q_g
  double path_length = 0.0; ///< length(P) ahead of the robot, 0 without a path
  bool has_path = false;
  bool supervised = false;  ///< the supervisory speed limit changed the command (SpeedSupervisor)
  bool force_updated = true;  ///< latency.force_rate: Algorithm 2 ran on this step (false: f held)
  core::Pose2 sensed;       ///< the pose the guidance saw (latency.pose_*: measured; else the true pose)
};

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

/// Error: the trial threw (a batch records it as a row with its message and goes on).
enum class Outcome { ReachedGoal, Collided, Timeout, OperatorStopped, Error };
const char* toString(Outcome outcome);

struct EpisodeSummary {
  Outcome outcome = Outcome::Timeout;
  bool reached_goal = false;
  bool collided = false;
  double min_obstacle_distance = 0.0;  ///< min λ_o, robot centre to nearest edge (m)
  double min_clearance = 0.0;          ///< closest robot geometry to any obstacle (m)
  double final_goal_distance = 0.0;
  double duration_s = 0.0;             ///< simulated time
  double wall_s = 0.0;                 ///< wall-clock time of the run
  std::int64_t steps = 0;
  int plans = 0;
  int plan_failures = 0;
  double max_force = 0.0;              ///< max |f|
  double longest_standstill_s = 0.0;   ///< longest time the robot stayed within 5 cm of one spot (StandstillTracker)
  std::int64_t supervised_steps = 0;   ///< steps whose command the supervisory speed limit changed
  std::vector<double> plan_times_s;    ///< wall time of every plan call
  std::uint64_t seed = 0;
  std::string plant, operator_name, planner, condition, scenario;
  std::string protocol;  ///< Scenario::protocol: the random protocol that drew the scene, empty for a file
};

/// Sets `summary`'s outcome and the flags that follow from it (reached_goal, collided).
void setOutcome(EpisodeSummary& summary, Outcome outcome);

class EpisodeObserver {
 public:
  virtual ~EpisodeObserver() = default;
  virtual void onStart(const Scenario& /*scenario*/, const core::Params& /*params*/) {}
  virtual void onPlan(const core::PlanResult& /*result*/, double /*t*/) {}
  virtual void onStep(const StepRecord& /*record*/, const core::GuidanceController& /*guidance*/) {}
  virtual void onEnd(const EpisodeSummary& /*summary*/) {}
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
  core::GuidanceMode mode = core::GuidanceMode::Proposed;
  std::string condition = "proposed";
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

/// Median and percentile of a sample (nearest-rank); 0 for an empty sample.
double percentile(std::vector<double> values, double p);

}  // namespace conav::sim
