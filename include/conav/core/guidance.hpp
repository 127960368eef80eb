// Algorithm 2 (force feedback) as a per-cycle controller: one `update` per
// force-loop tick, no allocation inside it once the buffers are sized.
#pragma once

#include <vector>

#include "conav/core/assistance.hpp"
#include "conav/core/forces.hpp"
#include "conav/core/goal_prediction.hpp"
#include "conav/core/obstacles.hpp"
#include "conav/core/params.hpp"
#include "conav/core/path.hpp"

namespace conav::core {

/// Which force is fed back (the experiment conditions of the batch runner): the paper's f_c + f_o, f_c alone,
/// none, or one of the shared-control literature's laws (core/assistance.hpp, docs/baselines.md): CBF haptic
/// feedback (cbf), the same with the robot executing the safe command (cbf-filter), Lam et al.'s parametric
/// risk field (risk-field), Dragan & Srinivasa's policy blending toward P (blend).
enum class GuidanceMode { Proposed, CollisionOnly, None, Cbf, CbfFilter, RiskField, Blend };

/// Whether the condition follows a planned path P (Algorithm 1 runs for it): proposed and blend.
bool usesPath(GuidanceMode mode);
/// Whether the condition replaces the person's command after the operator (cbf-filter).
bool filtersCommand(GuidanceMode mode);

struct GuidanceInput {
  Pose2 pose;                      ///< q_r
  PoseRate velocity;               ///< q̇_r
  Span<Circle> obstacles;          ///< every known obstacle; the active ones are selected here
  const Path* new_path = nullptr;  ///< P_new from Algorithm 1, when one arrived since the last tick
  Twist user;                      ///< u_h: the person's intended command, for the literature's laws (the last tick's)
};

struct GuidanceOutput {
  ForceCommand fc;                 ///< k·f_c in command space
  ForceCommand fo;                 ///< k·f_o in command space
  ForceCommand f;                  ///< eq. 2: f = k(f_o + f_c)
  Vec2 fc_world = Vec2::Zero();    ///< k·f_c in the world frame (for drawing)
  Vec2 fo_world = Vec2::Zero();    ///< k·f_o in the world frame
  Vec2 f_world = Vec2::Zero();     ///< f in the world frame
  double lambda_o = 0.0;           ///< distance to the nearest active obstacle edge (+inf if none)
  double lambda_c = 0.0;           ///< the distance f_c acts on: λ_o, less the stopping distance (see setBrakingDeceleration)
  double lambda_p = 0.0;           ///< distance to P (+inf if there is no path)
  int fc_obstacle = -1;            ///< the obstacle f_c acts against (index into the active set), −1 if none
  std::size_t active_obstacles = 0;
  GoalPrediction goal;             ///< q_g (eq. 4, extended as in Algorithm 1)
  bool has_path = false;
  bool path_swapped = false;       ///< this tick replaced P by P_new
  double path_remaining = 0.0;     ///< length(P) ahead of the robot
  bool input_valid = true;         ///< false for a non-finite pose/velocity: all forces are zero
};

class GuidanceController {
 public:
  /// `max_path_points` and `max_obstacles` size the internal buffers so that
  /// `update` never allocates for paths and scenes up to those sizes.
  explicit GuidanceController(const Params& params, GuidanceMode mode = GuidanceMode::Proposed,
                              std::size_t max_path_points = 4096, std::size_t max_obstacles = 256);

  /// Algorithm 2, lines 1–8.
  const GuidanceOutput& update(const GuidanceInput& input);

  /// Whether a path planned now, from `pose` to q_g, could replace P at the next
  /// update (Algorithm 2, lines 1-4). False when P is relevant, not exhausted
  /// and shorter ahead of the robot than any path from q_r that ends within
  /// `end_tolerance` of q_g can be (|q_g − q_r| − end_tolerance;
  /// LocalPlanner::pathEndTolerance): the next update would keep P whatever
  /// the planner returned, so the deterministic schedule skips that plan.
  /// `active` as the next update selects it (selectActive, d).
  bool mayTakeNewPath(const Pose2& pose, const PoseRate& velocity, Span<Circle> active, double end_tolerance) const;

  /// How hard the plant can brake, a (m/s^2; Plant::brakingDeceleration), for
  /// guidance.fc_reference: stopping_point (see fcReference). +inf, the
  /// default, for a plant that stops at once (eq. 8). Throws
  /// std::invalid_argument unless a > 0 (NaN included).
  void setBrakingDeceleration(double a);
  double brakingDeceleration() const { return braking_deceleration_; }

  /// f_c before the gain k (eq. 6, world frame), given the nearest active
  /// obstacle; sets the output's λ_c (the distance f_c acts on) and
  /// fc_obstacle. The paper's f_c is guidance.fc_reference: nearest,
  /// fc_merge_gap: 0, fc_combine: single: u_c (e^{λ_a − λ_o} − 1) on the
  /// nearest obstacle, λ_c = λ_o. The departures, each measured in docs/:
  ///  - fc_reference: stopping_point: each obstacle approached at v_n (q̇_r
  ///    toward it) is measured from where the robot would stop,
  ///    λ_c = λ_o − v_n·t_lead − v_n²/2a, with t_lead = fc_lead_time (what it
  ///    covers while the person reacts) and a = brakingDeceleration() (while
  ///    it brakes). At a standstill λ_c = λ_o: Proposition 3's equilibrium
  ///    is the paper's.
  ///  - fc_merge_gap > 0: two active obstacles whose edges are closer than the
  ///    gap act as their convex hull (hullNearest): the bridge across the gap
  ///    is an edge of its own, and f_c pushes out of the gap along its normal.
  ///  - fc_merge_channel > fc_merge_gap: a gap narrower than it is closed too
  ///    unless P passes between the two discs (pathPassesBetween). With
  ///    fc_combine: sum, a channel of width w balances the pilot (v_u = k/3)
  ///    where e^{λ_a − λ} − e^{λ_a − (w − λ)} = v_u/k, which lies below
  ///    Proposition 3's bound λ_a − ln(1 + v_u/k) for every w < λ_a + that
  ///    bound; such a channel is kept open only where the planner leads
  ///    through it.
  ///  - fc_combine: single takes the edge with the smallest λ_c; sum adds eq. 6
  ///    along every edge's own u_c (a concave corner pushes straight out) and
  ///    clips the total to e^{λ_a} − 1.
  /// |result| ≤ e^{λ_a} − 1 in every case, so Lemma 1's bound holds.
  Vec2 collisionForceDirection(const Pose2& pose, const PoseRate& velocity, const NearestObstacle& nearest);

  /// cbf-filter: the command the robot executes, u* of the CBF-QP (solveCbfQp) for `command` among the active
  /// obstacles of the last update, seen from `pose`.
  Twist safeCommand(const Twist& command, const Pose2& pose);

  void reset();
  const Path& path() const { return path_; }
  /// The newest plan offered but not yet taken (guidance.new_path_offer: until_taken; empty otherwise).
  const Path& pendingPath() const { return pending_; }
  const std::vector<Circle>& activeObstacles() const { return active_; }
  const Params& params() const { return params_; }
  GuidanceMode mode() const { return mode_; }

 private:
  Params params_;
  GuidanceMode mode_;
  double braking_deceleration_;
  Path path_;
  Path pending_;  ///< guidance.new_path_offer: until_taken: the newest plan not yet taken
  std::vector<Circle> active_;
  std::vector<char> arc_;                 ///< collisionForceDirection: per active obstacle, whether its arc counts
  std::vector<NearestObstacle> features_; ///< collisionForceDirection: the edges f_c sees this tick
  std::vector<CbfConstraint> rows_;       ///< cbf, cbf-filter: one barrier row per active obstacle
  GuidanceOutput out_;

  /// The literature law's force for this tick (modes cbf, cbf-filter, risk-field, blend).
  void assistanceForce(const GuidanceInput& input, const PathProjection& proj);
};

}  // namespace conav::core
