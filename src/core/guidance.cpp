#include "conav/core/guidance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace conav::core {

namespace {
constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// Whether the polyline `path` crosses the segment between the centres a and b (the way between two discs):
/// two segments cross where each one's ends lie on opposite sides of the other's line (orientation tests).
bool pathPassesBetween(const Path& path, const Vec2& a, const Vec2& b) {
  const auto side = [](const Vec2& o, const Vec2& d, const Vec2& q) {
    const Vec2 e = q - o;
    return d.x() * e.y() - d.y() * e.x();
  };
  const Vec2 ab = b - a;
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Vec2 p = path[k - 1].position(), q = path[k].position(), pq = q - p;
    if (side(a, ab, p) * side(a, ab, q) <= 0.0 && side(p, pq, a) * side(p, pq, b) <= 0.0) return true;
  }
  return false;
}
}  // namespace

bool usesPath(GuidanceMode mode) { return mode == GuidanceMode::Proposed || mode == GuidanceMode::Blend; }
bool filtersCommand(GuidanceMode mode) { return mode == GuidanceMode::CbfFilter; }

GuidanceController::GuidanceController(const Params& params, GuidanceMode mode, std::size_t max_path_points,
                                       std::size_t max_obstacles)
    : params_(params), mode_(mode), braking_deceleration_(kInfinity) {
  path_.reserve(max_path_points);
  pending_.reserve(max_path_points);
  active_.reserve(max_obstacles);
  arc_.reserve(max_obstacles);
  features_.reserve(4 * max_obstacles);  // arcs and bridges: a disc rarely has more than three close neighbours
  rows_.reserve(max_obstacles);
}

void GuidanceController::setBrakingDeceleration(double a) {
  if (!(a > 0.0))
    throw std::invalid_argument("braking deceleration " + std::to_string(a) +
                                " m/s^2: must be > 0 (+inf for a plant that stops at once)");
  braking_deceleration_ = a;
}

void GuidanceController::reset() {
  path_.clear();
  pending_.clear();
  active_.clear();
  out_ = GuidanceOutput{};
}

Vec2 GuidanceController::collisionForceDirection(const Pose2& pose, const PoseRate& velocity,
                                                 const NearestObstacle& nearest) {
  const GuidanceParams& g = params_.guidance;
  const bool stopping = g.fc_reference == FcReference::StoppingPoint;
  const bool merge = g.fc_merge_gap > 0.0 || g.fc_merge_channel > 0.0;
  const bool ahead = g.fc_point == FcPoint::Lookahead;
  const bool tangential = g.fc_tangential > 0.0;
  if (!stopping && !merge && !ahead && !tangential && g.fc_combine == FcCombine::Single) {
    // The paper: eq. 6 on the nearest obstacle, λ_c = λ_o.
    out_.lambda_c = nearest.distance;
    out_.fc_obstacle = nearest.index;
    return nearest.index >= 0 ? collisionForce(nearest.away, nearest.distance, g.lambda_a) : Vec2(Vec2::Zero());
  }
  // The point f_c measures from, and its velocity: the centre, or l = 1/angular_gain ahead of it (P = p + l h,
  // Ṗ = ṗ + l θ̇ n), the point the force mapping moves holonomically.
  const double l = ahead ? 1.0 / g.angular_gain : 0.0;
  const Vec2 p = pose.position() + l * pose.heading();
  const Vec2 v = Vec2(velocity.xdot, velocity.ydot) + l * velocity.thetadot * pose.leftNormal();
  const double lead = stopping ? g.fc_lead_time : 0.0;
  const double two_a = stopping ? 2.0 * braking_deceleration_ : kInfinity;
  const std::size_t n = active_.size();

  // The edge features f_c sees: each obstacle's arc, and with fc_merge_gap the bridge across every gap narrower
  // than it (the two discs then act as their convex hull: the robot cannot pass between them, and f_c pushes out
  // of the gap along the hull's normal instead of toward the other disc). A merged disc's arc counts once, and
  // only where no bridge of its hulls is nearer (there the bridge stands for it).
  features_.clear();
  arc_.assign(n, 1);  // 1: the arc counts, 0: a bridge stands for it
  if (merge) {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        const double gap = edgeGap(active_[i], active_[j]);
        if (!(gap < g.fc_merge_gap) &&
            !(gap < g.fc_merge_channel && !pathPassesBetween(path_, active_[i].center, active_[j].center)))
          continue;
        const HullPoint h = hullNearest(p, active_[i], active_[j]);
        if (h.part == HullPoint::Bridge) {
          arc_[i] = arc_[j] = 0;
          const int index = static_cast<int>(distanceToEdge(p, active_[i]) <= distanceToEdge(p, active_[j]) ? i : j);
          features_.push_back({index, h.distance, h.away});
        } else if (h.part == HullPoint::ArcA) {
          arc_[j] = 0;  // b's arc lies inside this hull on the side facing the point
        } else {
          arc_[i] = 0;
        }
      }
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!arc_[i]) continue;
    const Vec2 d = p - active_[i].center;
    const double centre_distance = d.norm();
    features_.push_back({static_cast<int>(i), centre_distance - active_[i].radius,
                         centre_distance > 1e-12 ? Vec2(d / centre_distance) : Vec2(1.0, 0.0)});
  }

  // λ_c of each: λ less what the robot covers, approaching at v_n, in the lead time and while braking.
  // With fc_tangential γ, u_c turns toward the side the robot heads past the obstacle, (u_c + γ' t)/√(1 + γ'²)
  // with t ⊥ u_c and t·h ≥ 0 (the robot's left when heading straight at it), by γ' = γ(1 − |q̇_r|/v_max): at a
  // standstill in front of an obstacle (the Proposition 3 equilibrium) the pilot's push is turned aside
  // instead of held, and the robot slides around it; at speed f_c stays radial.
  const Vec2 h = pose.heading(), left = pose.leftNormal();
  const double speed = std::hypot(velocity.xdot, velocity.ydot);
  const double gamma = tangential ? g.fc_tangential * std::max(0.0, 1.0 - speed / params_.robot.v_max) : 0.0;
  const double tangent_scale = 1.0 / std::sqrt(1.0 + gamma * gamma);
  NearestObstacle best;
  best.distance = kInfinity;
  Vec2 sum = Vec2::Zero();
  for (NearestObstacle& f : features_) {
    if (stopping) {
      const double v_n = std::max(0.0, -v.dot(f.away));
      f.distance -= v_n * lead + v_n * v_n / two_a;
    }
    if (gamma > 0.0) {
      Vec2 t(-f.away.y(), f.away.x());
      const double along = t.dot(h);
      if (along < 0.0 || (along == 0.0 && t.dot(left) < 0.0)) t = -t;
      f.away = (f.away + gamma * t) * tangent_scale;
    }
    if (best.index < 0 || f.distance < best.distance) best = f;
    if (g.fc_combine == FcCombine::Sum) sum += collisionForce(f.away, f.distance, g.lambda_a);
  }
  out_.lambda_c = best.distance;
  out_.fc_obstacle = best.index;
  if (best.index < 0) return Vec2::Zero();
  if (g.fc_combine == FcCombine::Single) return collisionForce(best.away, best.distance, g.lambda_a);
  if (g.fc_sum_floor == FcSumFloor::Nearest) {
    // In a channel the far wall's push cancels part of the near wall's, and Proposition 3's balance against
    // the pilot fails; the floor restores eq. 6 of the nearest edge along its own direction.
    const double own = collisionForceMagnitude(best.distance, g.lambda_a), along = sum.dot(best.away);
    if (along < own) sum += (own - along) * best.away;
  }
  // Clipped to eq. 6's largest magnitude, e^{λ_a} − 1: Lemma 1's bound holds for the sum too.
  const double limit = forceComponentBound(g.lambda_a), norm = sum.norm();
  return norm > limit ? Vec2(sum * (limit / norm)) : sum;
}

bool GuidanceController::mayTakeNewPath(const Pose2& pose, const PoseRate& velocity, Span<Circle> active,
                                        double end_tolerance) const {
  if (path_.empty() || !pose.isFinite() || !velocity.isFinite() || !(end_tolerance < kInfinity)) return true;
  if (params_.guidance.new_path_offer == NewPathOffer::UntilTaken) return true;  // declined now, taken later maybe
  const Vec2 p = pose.position();
  const PathProjection proj = projectOntoPath(path_, p);
  if (!proj.valid) return true;
  const double current = remainingLength(path_, proj);
  if (current <= 1e-9) return true;  // exhausted: update swaps in any new path
  const GoalPrediction q_g = extendGoal(pose, velocity, params_.tAhead(), active, params_.planner.goalExtensionInflation(),
                                        params_.planner.goal_extension_step, params_.planner.max_t_ahead);
  if ((path_.back().position() - q_g.goal.position()).norm() > params_.guidance.path_irrelevance) return true;
  // A new path runs from q_r to within end_tolerance of q_g, so it is at least
  // this long; update takes it only if it is no longer than P's remainder
  // (path_comparison: remaining), or shorter than the whole of P (total).
  const double shortest = (q_g.goal.position() - p).norm() - end_tolerance;
  const double bar = params_.guidance.path_comparison == PathComparison::Total ? path_.length() : current;
  return !(bar < shortest - 1e-9);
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
  out_.goal = extendGoal(in.pose, in.velocity, params_.tAhead(), active_, params_.planner.goalExtensionInflation(),
                         params_.planner.goal_extension_step, params_.planner.max_t_ahead);

  // Lines 1–4: swap to P_new when it is shorter than P or P is irrelevant: its end is far from q_g, or the
  // robot has run past its end (an exhausted path would pull the robot back to a point behind it; with a
  // stopped pilot that is a deadlock, since q_g = q_r). guidance.path_comparison: total compares the whole
  // paths, length(P_new) < length(P) (the paper); remaining compares what is left ahead of the robot, ties
  // to the fresher path. guidance.new_path_offer: until_taken keeps P_new ("the most recent path") for the
  // next ticks until it is taken or a newer plan supersedes it (the paper); once drops it when declined.
  PathProjection proj = projectOntoPath(path_, p);
  const bool exhausted = proj.valid && remainingLength(path_, proj) <= 1e-9;
  const Path* offered = in.new_path != nullptr && !in.new_path->empty() ? in.new_path : nullptr;
  if (g.new_path_offer == NewPathOffer::UntilTaken) {
    if (offered != nullptr) pending_.assign(Span<Pose2>(offered->poses()));
    offered = pending_.empty() ? nullptr : &pending_;
  }
  if (offered != nullptr) {
    bool swap = !proj.valid || exhausted;
    if (!swap) {
      const bool irrelevant = (path_.back().position() - out_.goal.goal.position()).norm() > g.path_irrelevance;
      if (g.path_comparison == PathComparison::Total) {
        swap = offered->length() < path_.length() || irrelevant;
      } else {
        const double current = remainingLength(path_, proj);
        const double candidate = remainingLength(*offered, projectOntoPath(*offered, p));
        swap = candidate <= current || irrelevant;
      }
    }
    if (swap) {
      path_.assign(Span<Pose2>(offered->poses()));
      pending_.clear();
      out_.path_swapped = true;
      proj = projectOntoPath(path_, p);
    }
  } else if (exhausted) {
    path_.clear();  // no allocation: keeps capacity
    proj = PathProjection{};
  }

  // Line 6: λ_o, λ_p; f_c's direction and the distance it acts on (collisionForceDirection).
  const NearestObstacle nearest = nearestObstacle(p, active_);
  out_.lambda_o = nearest.distance;
  const Vec2 fc_unit = collisionForceDirection(in.pose, in.velocity, nearest);
  out_.has_path = proj.valid;
  out_.lambda_p = proj.valid ? proj.distance : kInfinity;
  out_.path_remaining = remainingLength(path_, proj);

  if (mode_ >= GuidanceMode::Cbf) {
    assistanceForce(in, proj);
    return out_;
  }

  // Lines 7–8: f = k(f_o + f_c).
  const bool use_fc = mode_ != GuidanceMode::None;
  const bool use_fo = mode_ == GuidanceMode::Proposed;
  out_.fc_world = use_fc ? Vec2(g.k * fc_unit) : Vec2(Vec2::Zero());
  out_.fo_world = use_fo && proj.valid ? Vec2(g.k * obstacleForce(proj.toward, proj.distance, g)) : Vec2::Zero();
  out_.f_world = out_.fc_world + out_.fo_world;
  out_.fc = worldToCommand(out_.fc_world, in.pose.theta, g.angular_gain);
  out_.fo = worldToCommand(out_.fo_world, in.pose.theta, g.angular_gain);
  out_.f = {out_.fc.v + out_.fo.v, out_.fc.w + out_.fo.w};
  return out_;
}

void GuidanceController::assistanceForce(const GuidanceInput& in, const PathProjection& proj) {
  const AssistParams& a = params_.assist;
  const double theta = in.pose.theta, gain = params_.guidance.angular_gain;
  out_.fc = out_.fo = {};
  switch (mode_) {
    case GuidanceMode::Cbf:
    case GuidanceMode::CbfFilter: {
      // F = K_F (u* − u_h), in the obstacle slot f_c.
      cbfConstraints(in.pose, active_, params_.robot.radius, a, rows_);
      out_.fc = cbfForce(in.user, solveCbfQp(in.user, rows_).u, a.cbf_k_f);
      break;
    }
    case GuidanceMode::RiskField:
      out_.fc = worldToCommand(riskFieldForce(in.pose.position(), Vec2(in.velocity.xdot, in.velocity.ydot), active_,
                                              params_.robot.radius, a),
                               theta, gain);
      break;
    case GuidanceMode::Blend: {
      // F = K (u − u_h), in the path slot f_o.
      const BlendCommand b = blendCommand(in.pose, in.user, path_, proj, params_);
      out_.fo = {a.blend_k * (b.u.v - in.user.v), a.blend_k * (b.u.w - in.user.w)};
      break;
    }
    default: break;
  }
  out_.f = {out_.fc.v + out_.fo.v, out_.fc.w + out_.fo.w};
  out_.fc_world = commandToWorld(out_.fc, theta, gain);
  out_.fo_world = commandToWorld(out_.fo, theta, gain);
  out_.f_world = out_.fc_world + out_.fo_world;
}

Twist GuidanceController::safeCommand(const Twist& command, const Pose2& pose) {
  if (!command.isFinite() || !pose.isFinite()) return command;
  cbfConstraints(pose, active_, params_.robot.radius, params_.assist, rows_);
  return solveCbfQp(command, rows_).u;
}

}  // namespace conav::core
