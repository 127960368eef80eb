// The LocalPlanner seam: Algorithm 1. From q_r, q̇_r and the active obstacles,
// a drivable path to the predicted (and, if needed, extended) goal, or "no
// path". Two schedules share the code: deterministic (iteration budget, seed)
// and real time (wall-clock budget, own thread; see realtime_planner.hpp).
#pragma once

#include <cstdint>
#include <string>

#include "conav/core/goal_prediction.hpp"
#include "conav/core/params.hpp"
#include "conav/core/path.hpp"

namespace conav::core {

struct PlanRequest {
  Pose2 pose;               ///< q_r
  PoseRate velocity;        ///< q̇_r
  Span<Circle> obstacles;   ///< active obstacles
};

/// Stop at whichever comes first. The deterministic schedule sets only
/// `iterations` (seconds = +inf); the real-time one sets `seconds`.
struct PlanBudget {
  int iterations = 1000;
  double seconds = 1e300;
  std::uint64_t seed = 1;
};

enum class PlanStatus {
  Found,             ///< path in `path`
  NoPath,            ///< the goal cannot be reached within the budget (Prop. 3 fallback: f_c alone)
  GoalBlocked,       ///< q_g still inside an obstacle after extension to max_t_ahead
  StartInCollision,  ///< q_r already within λ_sf_obs of an obstacle edge
  InvalidInput,      ///< non-finite pose or velocity
};

const char* toString(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::NoPath;
  Path path;                     ///< dense poses along control-law rollouts, q_r first
  GoalPrediction goal;           ///< q_g used
  SearchArea area;               ///< search box used
  int iterations = 0;            ///< iterations spent
  double first_solution_s = -1;  ///< wall time to the first solution (−1: none)
  double total_s = 0.0;          ///< wall time of the call
  bool found() const { return status == PlanStatus::Found; }
};

class LocalPlanner {
 public:
  virtual ~LocalPlanner() = default;
  virtual PlanResult plan(const PlanRequest& request, const PlanBudget& budget) = 0;
  virtual const char* name() const = 0;
};

/// Algorithm 1 lines 1–7 shared by all planners: validates the request,
/// predicts and extends q_g, computes the search area. Returns false (and sets
/// `result.status`) when planning cannot start.
bool preparePlan(const Params& params, const PlanRequest& request, PlanResult& result);

/// The simplest drivable path: one control-law rollout from q_r to q_g,
/// "no path" if it meets an inflated obstacle. The README's stand-in and the
/// NH-RRT*'s first try.
class DirectRolloutPlanner final : public LocalPlanner {
 public:
  explicit DirectRolloutPlanner(const Params& params) : params_(params) {}
  PlanResult plan(const PlanRequest& request, const PlanBudget& budget) override;
  const char* name() const override { return "direct"; }

 private:
  Params params_;
};

}  // namespace conav::core
