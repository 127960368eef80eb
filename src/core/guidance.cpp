#include "conav/core/guidance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace conav::core {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();
}  // namespace

GuidanceController::GuidanceController(const Params& params, GuidanceMode mode, std::size_t max_path_points,
                                       std::size_t max_obstacles)
    : params_(params), mode_(mode), braking_deceleration_(kInfinity) {
  path_.reserve(max_path_points);
  active_.reserve(max_obstacles);
}

void GuidanceController::setBrakingDeceleration(double a) {
  if (!(a > 0.0))
    throw std::invalid_argument("braking deceleration " + std::to_string(a) +
                                " m/s^2: must be > 0 (+inf for a plant that stops at once)");
  braking_deceleration_ = a;
}

void GuidanceController::reset() {
  path_.clear();
  active_.clear();
  out_ = GuidanceOutput{};
}

bool GuidanceController::mayTakeNewPath(const Pose2& pose, const PoseRate& velocity, Span<Circle> active,
                                        double end_tolerance) const {
  if (path_.empty() || !pose.isFinite() || !velocity.isFinite() || !(end_tolerance < kInfinity)) return true;
  const Vec2 p = pose.position();
  const PathProjection proj = projectOntoPath(path_, p);
  if (!proj.valid) return true;
  const double current = remainingLength(path_, proj);
  if (current <= 1e-9) return true;  // exhausted: update swaps in any new path
  const GoalPrediction q_g = extendGoal(pose, velocity, params_.tAhead(), active, params_.planner.lambda_sf_obs,
                                        params_.planner.goal_extension_step, params_.planner.max_t_ahead);
  if ((path_.back().position() - q_g.goal.position()).norm() > params_.guidance.path_irrelevance) return true;
  // A new path runs from q_r to within end_tolerance of q_g, so it is at least
  // this long; update takes it only if it is no longer than P's remainder.
  const double shortest = (q_g.goal.position() - p).norm() - end_tolerance;
  return !(current < shortest - 1e-9);
}

const GuidanceOutput& GuidanceController::update(const GuidanceInput& in) {
  const GuidanceParams& g = params_.guidance;
  out_.path_swapped = false;
  out_.input_valid = in.pose.isFinite() && in.velocity.isFinite();
  if (!out_.input_valid) {
    // A non-finite pose gives no force at all rather than a NaN force.
    out_.fc = out_.fo = out_.f = {};
    out_.fc_world = out_.fo_world = out_.f_world = Vec2::Zero();
    out_.lambda_o = out_.lambda_c = out_.lambda_p = kInfinity;
    out_.fc_obstacle = -1;
    return out_;
  }
  const Vec2 p = in.pose.position();

  // Line 5–6: active obstacles, q_g.
  out_.active_obstacles = selectActive(p, in.obstacles, g.detection_radius, active_);
  out_.goal = extendGoal(in.pose, in.velocity, params_.tAhead(), active_, params_.planner.lambda_sf_obs,
                         params_.planner.goal_extension_step, params_.planner.max_t_ahead);

  // Lines 1–4: swap to P_new when it is no longer than P (ties go to the
  // fresher path) or P is irrelevant: its end is far from q_g, or the robot
  // has run past its end (an exhausted path would pull the robot back to a
  // point behind it; with a stopped pilot that is a deadlock, since q_g = q_r).
  PathProjection proj = projectOntoPath(path_, p);
  const bool exhausted = proj.valid && remainingLength(path_, proj) <= 1e-9;
  if (in.new_path != nullptr && !in.new_path->empty()) {
    bool swap = !proj.valid || exhausted;
    if (!swap) {
      const double current = remainingLength(path_, proj);
      const double candidate = remainingLength(*in.new_path, projectOntoPath(*in.new_path, p));
      const bool irrelevant = (path_.back().position() - out_.goal.goal.position()).norm() > g.path_irrelevance;
      swap = candidate <= current || irrelevant;
    }
    if (swap) {
      path_.assign(Span<Pose2>(in.new_path->poses()));
      out_.path_swapped = true;
      proj = projectOntoPath(path_, p);
    }
  } else if (exhausted) {
    path_.clear();  // no allocation: keeps capacity
    proj = PathProjection{};
  }

  // Line 6: λ_o, λ_p; the obstacle f_c acts against (setBrakingDeceleration).
  NearestObstacle against;
  against.distance = kInfinity;  // no active obstacle: no f_c
  if (braking_deceleration_ < kInfinity) {
    // One pass for both: λ_o (nearestObstacle's arithmetic) and the smallest λ_c.
    const Vec2 velocity(in.velocity.xdot, in.velocity.ydot);
    const double two_a = 2.0 * braking_deceleration_;
    out_.lambda_o = kInfinity;
    for (std::size_t i = 0; i < active_.size(); ++i) {
      const Vec2 d = p - active_[i].center;
      const double centre_distance = d.norm();
      const double edge = centre_distance - active_[i].radius;
      out_.lambda_o = std::min(out_.lambda_o, edge);
      const Vec2 away = centre_distance > 1e-12 ? Vec2(d / centre_distance) : Vec2(1.0, 0.0);
      const double v_n = std::max(0.0, -velocity.dot(away));
      const double stop_at = edge - v_n * v_n / two_a;
      if (i == 0 || stop_at < against.distance) {
        against.index = static_cast<int>(i);
        against.distance = stop_at;
        against.away = away;
      }
    }
  } else {
    against = nearestObstacle(p, active_);  // the paper's f_c: the nearest obstacle, λ_c = λ_o
    out_.lambda_o = against.distance;
  }
  out_.lambda_c = against.distance;
  out_.fc_obstacle = against.index;
  out_.has_path = proj.valid;
  out_.lambda_p = proj.valid ? proj.distance : kInfinity;
  out_.path_remaining = remainingLength(path_, proj);

  // Lines 7–8: f = k(f_o + f_c).
  const bool use_fc = mode_ != GuidanceMode::None;
  const bool use_fo = mode_ == GuidanceMode::Proposed;
  out_.fc_world = use_fc && against.index >= 0 ? Vec2(g.k * collisionForce(against.away, against.distance, g.lambda_a))
                                               : Vec2::Zero();
  out_.fo_world = use_fo && proj.valid ? Vec2(g.k * obstacleForce(proj.toward, proj.distance, g)) : Vec2::Zero();
  out_.f_world = out_.fc_world + out_.fo_world;
  out_.fc = worldToCommand(out_.fc_world, in.pose.theta, g.angular_gain);
  out_.fo = worldToCommand(out_.fo_world, in.pose.theta, g.angular_gain);
  out_.f = {out_.fc.v + out_.fo.v, out_.fc.w + out_.fo.w};
  return out_;
}

}  // namespace conav::core
