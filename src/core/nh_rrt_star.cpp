#include "conav/core/nh_rrt_star.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include "conav/core/obstacles.hpp"
#include "conav/core/random.hpp"

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace conav::core {

using Clock = std::chrono::steady_clock;

namespace {

double seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

Pose2 toPose(const ob::State* s) {
  const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  return {se2->getX(), se2->getY(), se2->getYaw()};
}

void fromPose(const Pose2& p, ob::State* s) {
  auto* se2 = s->as<ob::SE2StateSpace::StateType>();
  se2->setXY(p.x, p.y);
  se2->setYaw(p.theta);
}

/// poseDistance (eq. 5, control_law.cpp) term for term, inline: the neighbour
/// scans' hot loop. The same expression, so the same doubles
/// (identical trees on the bench problems); a single-ulp difference under
/// another compiler's contraction would still be eq. 5, deterministically.
/// `Trig` (fast_trig.hpp) gives its inverse tangents and hypotenuse.
template <class Trig>
inline double eq5Distance(const Pose2& from, const Pose2& to, const ControlLawGains& g) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double los = Trig::atan2(dy, dx);
  const double r = Trig::hypot(dx, dy);
  const double phi = wrapAngle(to.theta - los), delta = wrapAngle(from.theta - los);
  return std::sqrt(r * r + g.k_phi * g.k_phi * phi * phi) + g.k_delta * std::abs(delta - Trig::atan(-g.k_phi * phi));
}

/// eq5Distance with libm's functions or fast_trig.hpp's (planner.fast_trig).
inline double eq5Distance(const Pose2& from, const Pose2& to, const ControlLawGains& g, bool fast) {
  return fast ? eq5Distance<FastTrig>(from, to, g) : eq5Distance<LibmTrig>(from, to, g);
}

/// How far eq5Estimate may be from eq5Distance<LibmTrig> and still decide a comparison (m; eq. 5 mixes metres and
/// radians): far above the estimate's error (a few ulp of the line of sight, times at most the gains' 100·101).
constexpr double kEq5Slack = 1e-9;

/// eq5Distance<LibmTrig> to within kEq5Slack, from fast_trig.hpp's inverse tangents (several times cheaper than
/// libm's): for deciding comparisons without libm, and libm's value where the estimate is too close to call.
/// NaN (no estimate: every comparison false) where the two could differ by more: a wrapped φ or δ within 1e-9
/// of ±π (there the two lines of sight may wrap to opposite ends), d = 0 (atan2(0, 0)), a gain above 100 or not
/// finite.
CONAV_FAST_INLINE double eq5Estimate(const Pose2& from, const Pose2& to, const ControlLawGains& g) {
  const double dx = to.x - from.x, dy = to.y - from.y;
  const double los = fastAtan2(dy, dx);
  const double phi = wrapAngle(to.theta - los), delta = wrapAngle(from.theta - los);
  constexpr double edge = kPi - 1e-9;
  if (!(std::abs(phi) < edge && std::abs(delta) < edge && g.k_phi <= 100.0 && g.k_delta <= 100.0 &&
        g.k_phi >= 0.0 && g.k_delta >= 0.0))
    return std::numeric_limits<double>::quiet_NaN();
  return std::sqrt(dx * dx + dy * dy + g.k_phi * g.k_phi * phi * phi) +
         g.k_delta * std::abs(delta - fastAtan(-g.k_phi * phi));
}

/// eq5Distance(from, to, g, fast) > limit, the exact comparison, with libm's eq. 5 computed only where
/// eq5Estimate is within kEq5Slack of the limit (with `fast`, the fast functions are eq. 5 itself).
inline bool eq5Exceeds(const Pose2& from, const Pose2& to, const ControlLawGains& g, bool fast, double limit) {
  if (!fast) {
    const double est = eq5Estimate(from, to, g);
    if (est > limit + kEq5Slack) return true;
    if (est < limit - kEq5Slack) return false;
  }
  return eq5Distance(from, to, g, fast) > limit;
}

/// Squared lower bound on eq. 5, Dist(from → to), from (dx, dy) = p_to − p_from, the target heading (hx, hy) and
/// the heading gap; the derivation is in nh_rrt_star.hpp, above NhRrtStar::lb_t_.
inline double eq5LowerBound2(double dx, double dy, double hx, double hy, double gap, double kphi2, double t_ratio,
                             double c, bool quadrature) {
  const double e2 = dx * dx + dy * dy;
  const double u = hx * dx + hy * dy, w = hx * dy - hy * dx;
  // At d = 0 eq. 5 measures φ from atan2(0, 0) = 0: no floor on |φ| (and h·d = 0 says nothing).
  const double t_lb2 = !(e2 > 1e-300) ? 0.0 : u <= 0.0 ? 0.25 * kPi * kPi : w * w / e2;
  double b2;
  if (quadrature) {
    const double ts = gap * t_ratio;
    b2 = e2 + kphi2 * std::max(t_lb2, ts * ts);
  } else {
    const double a = c * gap;
    b2 = std::max(e2 + kphi2 * t_lb2, a * a);
  }
  return b2 * (1.0 - 1e-9);
}

/// A tighter eq5LowerBound2 for the quadrature case (kφ ≤ kδ(1 + kφ)), free of
/// branches so that nearestTo's pass over the tree vectorises: the floor on
/// t = |φ| is asin|sin φ| ≥ s + s³/6 (s = |h × d|/e) when h·d > 0, and
/// acos(h·d/e) = π/2 + asin(|h·d|/e) ≥ π/2 + |h·d|/e otherwise. `z` is
/// |θ_to − θ_from| for headings in [−π, π] (the gap is min(z, 2π − z)).
inline double eq5NearestBound2(double dx, double dy, double hx, double hy, double z, double kphi2, double t_ratio) {
  constexpr double half_pi = 0.5 * kPi;
  const double ts = std::max(0.0, std::min(z, 2.0 * kPi - z)) * t_ratio;
  const double e2 = dx * dx + dy * dy;
  const double u = hx * dx + hy * dy, w = hx * dy - hy * dx;
  const double inv_e = 1.0 / std::sqrt(std::max(e2, 1e-300));
  const double s = std::abs(w) * inv_e;
  const double ahead = s * (1.0 + s * s * (1.0 / 6.0)), behind = half_pi + std::abs(u) * inv_e;
  const double t_lb = !(e2 > 1e-300) ? 0.0 : u <= 0.0 ? behind : ahead;  // d = 0: see eq5LowerBound2
  return (e2 + kphi2 * std::max(t_lb * t_lb, ts * ts)) * (1.0 - 1e-9);
}

/// The constants of eq5LowerBound2 for a set of gains.
struct Eq5Bound {
  double kphi2 = 0.0, t_ratio = 0.0, c = 0.0;
  bool quadrature = false;
};

Eq5Bound eq5Bound(const ControlLawGains& g) {
  Eq5Bound b;
  if (!(g.k_phi >= 0.0) || !(g.k_delta >= 0.0) || !std::isfinite(g.k_phi) || !std::isfinite(g.k_delta))
    return b;  // odd gains: prune by the Euclidean distance only
  b.quadrature = g.k_phi <= g.k_delta * (1.0 + g.k_phi);
  b.t_ratio = 1.0 / (1.0 + g.k_phi);
  b.kphi2 = g.k_phi * g.k_phi;
  b.c = std::min(g.k_delta, g.k_phi / (1.0 + g.k_phi));
  return b;
}

/// |wrap(a − b)| for headings in [−π, π], without a remainder.
double headingGap(double a, double b) {
  const double z = std::abs(a - b);
  if (z > 2.0 * kPi) return std::abs(wrapAngle(a - b));  // not wrapped: never the case for tree poses
  return z > kPi ? 2.0 * kPi - z : z;
}

/// State validity for the planners: inside the search box and outside every
/// obstacle grown for planning (λ_sf_obs, or "must not get closer" for one the
/// robot is already inside the band of; see PlanningObstacles).
class InflatedCircleChecker final : public ob::StateValidityChecker {
 public:
  InflatedCircleChecker(const ob::SpaceInformationPtr& si, PlanningObstacles obstacles)
      : ob::StateValidityChecker(si), obstacles_(std::move(obstacles)) {}
  bool isValid(const ob::State* s) const override {
    const Pose2 p = toPose(s);
    return si_->satisfiesBounds(s) && !obstacles_.blocked(p.position());
  }
  double clearance(const ob::State* s) const override { return obstacles_.clearance(toPose(s).position()); }
  const PlanningObstacles& obstacles() const { return obstacles_; }
  PlanningObstacles& obstacles() { return obstacles_; }  ///< rebuilt for each plan (NhRrtStarPlanner::Impl)

 private:
  PlanningObstacles obstacles_;
};

/// Goal region: position within `pos_tol` of q_g and heading within `heading_tol`.
class PoseGoalRegion final : public ob::GoalSampleableRegion {
 public:
  PoseGoalRegion(const ob::SpaceInformationPtr& si, const Pose2& goal, double pos_tol, double heading_tol)
      : ob::GoalSampleableRegion(si), goal_(goal), pos_tol_(pos_tol), heading_tol_(heading_tol) {
    setThreshold(1.0);
  }
  /// Normalised so that ≤ 1 means inside the region.
  double distanceGoal(const ob::State* s) const override {
    const Pose2 p = toPose(s);
    const double dp = (p.position() - goal_.position()).norm() / pos_tol_;
    const double dh = std::abs(wrapAngle(p.theta - goal_.theta)) / heading_tol_;
    return std::max(dp, dh);
  }
  void sampleGoal(ob::State* s) const override { fromPose(goal_, s); }
  unsigned int maxSampleCount() const override { return 1; }

 private:
  Pose2 goal_;
  double pos_tol_, heading_tol_;
};

}  // namespace

// ---------------------------------------------------------------------------
/// Trees up to this size list their near sets by one pass over the tree (withinRadius), larger ones by the grid:
/// the paper protocol's plans query trees of about 100 nodes on average, where the grid's cells and sort cost
/// more than the pass.
constexpr std::size_t kLinearNearMax = 1024;

NhRrtStar::NhRrtStar(const ob::SpaceInformationPtr& si) : ob::Planner(si, "NhRrtStar") {
  specs_.approximateSolutions = false;
  specs_.optimizingPaths = true;
  specs_.directed = true;
  specs_.canReportIntermediateSolutions = false;
  // Introspectable like OMPL's own planners (PlannerParams).
  params_.declareParam<double>(
      "goal_bias", [this](double v) { settings_.goal_bias = v; }, [this] { return settings_.goal_bias; });
  params_.declareParam<double>(
      "near_radius", [this](double v) { settings_.near_radius = v; }, [this] { return settings_.near_radius; });
  params_.declareParam<double>(
      "max_edge_length", [this](double v) { settings_.rollout.max_length = v; },
      [this] { return settings_.rollout.max_length; });
  params_.declareParam<int>(
      "max_iterations", [this](int v) { settings_.max_iterations = v; }, [this] { return settings_.max_iterations; });
}

void NhRrtStar::clear() {
  Planner::clear();
  resetSearch();
}

CONAV_FAST_INLINE bool NhRrtStar::inBounds(const Pose2& pose) const {
  // SE2StateSpace::satisfiesBounds, inlined: x, y within the bounds up to one epsilon, yaw in [−π, π].
  constexpr double eps = std::numeric_limits<double>::epsilon();
  if (pose.x - eps > bx_hi_ || pose.x + eps < bx_lo_ || pose.y - eps > by_hi_ || pose.y + eps < by_lo_) return false;
  return pose.theta <= kPi && pose.theta >= -kPi;
}

bool NhRrtStar::poseValid(const Pose2& pose) const {
  if (obstacles_ != nullptr) return inBounds(pose) && !obstacles_->blocked(pose.position());  // our own checker
  fromPose(pose, scratch_);
  return si_->isValid(scratch_);  // any other checker: through OMPL
}

void NhRrtStar::setLowerBoundGains(const ControlLawGains& gains) {
  const Eq5Bound lb = eq5Bound(gains);
  lb_quadrature_ = lb.quadrature;
  lb_t_ = lb.t_ratio;
  lb_kphi2_ = lb.kphi2;
  lb_c_ = lb.c;
}

double NhRrtStar::distanceEstimate(const Pose2& from, const Pose2& to, const ControlLawGains& gains) {
  return eq5Estimate(from, to, gains);
}

double NhRrtStar::distanceLowerBoundSquared(const Pose2& from, const Pose2& to, const ControlLawGains& gains) {
  const Eq5Bound lb = eq5Bound(gains);
  return eq5LowerBound2(to.x - from.x, to.y - from.y, std::cos(to.theta), std::sin(to.theta),
                        headingGap(to.theta, from.theta), lb.kphi2, lb.t_ratio, lb.c, lb.quadrature);
}

// ---------------------------------------------------------------------------
double NhRrtStar::nearestBoundSquared(const Pose2& from, const Pose2& to, const ControlLawGains& gains) {
  const Eq5Bound lb = eq5Bound(gains);
  if (!lb.quadrature) return distanceLowerBoundSquared(from, to, gains);
  return eq5NearestBound2(to.x - from.x, to.y - from.y, std::cos(to.theta), std::sin(to.theta),
                          std::abs(to.theta - from.theta), lb.kphi2, lb.t_ratio);
}

void NhRrtStar::NodeGrid::reset(double xmin, double ymin, double xmax, double ymax, double cell_size) {
  x0 = xmin;
  y0 = ymin;
  cell = cell_size;
  nx = std::max(1, static_cast<int>(std::ceil((xmax - xmin) / cell)));
  ny = std::max(1, static_cast<int>(std::ceil((ymax - ymin) / cell)));
  head.assign(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), -1);
  next.clear();
}

int NhRrtStar::NodeGrid::cellX(double x) const {
  const double c = std::floor((x - x0) / cell);
  return c < 0.0 ? 0 : c >= nx ? nx - 1 : static_cast<int>(c);
}

int NhRrtStar::NodeGrid::cellY(double y) const {
  const double c = std::floor((y - y0) / cell);
  return c < 0.0 ? 0 : c >= ny ? ny - 1 : static_cast<int>(c);
}

void NhRrtStar::NodeGrid::insert(int id, const Pose2& pose) {
  const std::size_t c = static_cast<std::size_t>(cellY(pose.y)) * static_cast<std::size_t>(nx) +
                        static_cast<std::size_t>(cellX(pose.x));
  if (next.size() <= static_cast<std::size_t>(id)) next.resize(static_cast<std::size_t>(id) + 1, -1);
  next[static_cast<std::size_t>(id)] = head[c];
  head[c] = id;
}

int NhRrtStar::addNode(const Node& node) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(node);
  keys_.push_back({node.pose.x, node.pose.y, node.pose.theta, std::cos(node.pose.theta), std::sin(node.pose.theta)});
  node_x_.push_back(node.pose.x);
  node_y_.push_back(node.pose.y);
  node_theta_.push_back(node.pose.theta);
  grid_.insert(id, node.pose);
  return id;
}

namespace {

/// The bound pass below in two versions, one for AVX2 (four doubles per instruction; without FMA, so the same
/// roundings) and the baseline x86-64 one (two), chosen once at load time by the CPU (GCC's function
/// multiversioning). Either way the bounds only prune: the node found is the same. Not under ThreadSanitizer:
/// the version's resolver runs at load time, before TSan's runtime is up, and the program crashes.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__) && !defined(__SANITIZE_THREAD__)
#define CONAV_VECTOR_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define CONAV_VECTOR_CLONES
#endif

/// eq5NearestBound2 of every node to `sample` into `b` (eq5LowerBound2 for gains where that bound does not hold).
CONAV_VECTOR_CLONES void nearestBounds(const double* px, const double* py, const double* pt, std::size_t n,
                                       const Pose2& sample, const Eq5Bound& lb, double* b) {
  const double sx = sample.x, sy = sample.y, st = sample.theta;
  const double hx = std::cos(st), hy = std::sin(st);
  if (lb.quadrature) {
    for (std::size_t i = 0; i < n; ++i)
      b[i] = eq5NearestBound2(sx - px[i], sy - py[i], hx, hy, std::abs(st - pt[i]), lb.kphi2, lb.t_ratio);
  } else {
    for (std::size_t i = 0; i < n; ++i) {
      const double z = std::abs(st - pt[i]);  // headingGap for headings in [−π, π]
      b[i] = eq5LowerBound2(sx - px[i], sy - py[i], hx, hy, std::max(0.0, std::min(z, 2.0 * kPi - z)), lb.kphi2,
                            lb.t_ratio, lb.c, false);
    }
  }
}

/// nearestTo over poses given by coordinate arrays (argmin of eq. 5, Dist(node
/// → sample), ties to the lowest index). Eq. 5's heading terms keep the
/// nearest distance large next to the search box, so a spatial cut-off would
/// see most of the tree anyway; instead one branch-free pass bounds every node
/// (eq5NearestBound2), the node with the smallest bound is measured first, and
/// a second pass measures only the nodes whose bound does not exceed the best
/// distance so far (each ruled out by eq5Estimate where it can be). Only libm's
/// distances decide, so the answer is the linear scan's, bit for bit.
int nearestByBounds(const double* px, const double* py, const double* pt, std::size_t n, const Pose2& sample,
                    const ControlLawGains& gains, const Eq5Bound& lb, std::vector<double>& bound2, bool fast) {
  if (n == 0) return -1;
  bound2.resize(n);
  double* b = bound2.data();
  nearestBounds(px, py, pt, n, sample, lb, b);
  std::size_t first = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (b[i] < b[first]) first = i;
  int nearest = static_cast<int>(first);
  double best = eq5Distance({px[first], py[first], pt[first]}, sample, gains, fast);
  for (std::size_t i = 0; i < n; ++i) {
    if (i == first || b[i] > best * best) continue;
    const Pose2 node{px[i], py[i], pt[i]};
    // Farther than the best by more than the estimate's error: not the nearest, and not a tie.
    if (!fast && eq5Estimate(node, sample, gains) > best + kEq5Slack) continue;
    const double d = eq5Distance(node, sample, gains, fast);
    const int id = static_cast<int>(i);
    if (d < best || (d == best && id < nearest)) {
      best = d;
      nearest = id;
    }
  }
  return nearest;
}

}  // namespace

int NhRrtStar::nearestTo(const Pose2& sample) const {
  Eq5Bound lb;
  lb.kphi2 = lb_kphi2_;
  lb.t_ratio = lb_t_;
  lb.c = lb_c_;
  lb.quadrature = lb_quadrature_;
  return nearestByBounds(node_x_.data(), node_y_.data(), node_theta_.data(), node_x_.size(), sample, settings_.gains,
                         lb, bound2_, settings_.fast_trig);
}

int NhRrtStar::nearestNode(const std::vector<Pose2>& nodes, const Pose2& sample, const ControlLawGains& gains) {
  std::vector<double> x, y, theta, scratch;
  for (const Pose2& p : nodes) {
    x.push_back(p.x);
    y.push_back(p.y);
    theta.push_back(p.theta);
  }
  return nearestByBounds(x.data(), y.data(), theta.data(), nodes.size(), sample, gains, eq5Bound(gains), scratch,
                         false);
}

void NhRrtStar::withinRadius(const Vec2& p, double r, std::vector<int>& out) const {
  const NodeGrid& g = grid_;
  out.clear();
  const double px = p.x(), py = p.y(), rr2 = (r + 1e-9) * (r + 1e-9);  // the callers test |p_n − p| ≤ r
  const std::size_t n = node_x_.size();
  if (n <= kLinearNearMax) {
    // A small tree: one pass over the packed positions costs less than the grid's cells and the sort, and lists
    // the same nodes in index order.
    const double* x = node_x_.data();
    const double* y = node_y_.data();
    for (std::size_t i = 0; i < n; ++i)
      if ((x[i] - px) * (x[i] - px) + (y[i] - py) * (y[i] - py) <= rr2) out.push_back(static_cast<int>(i));
    return;
  }
  const int xlo = g.cellX(p.x() - r), xhi = g.cellX(p.x() + r);
  const int ylo = g.cellY(p.y() - r), yhi = g.cellY(p.y() + r);
  for (int j = ylo; j <= yhi; ++j)
    for (int i = xlo; i <= xhi; ++i)
      for (int id = g.head[static_cast<std::size_t>(j) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(i)];
           id >= 0; id = g.next[static_cast<std::size_t>(id)])
        if (const NodeKey& q = keys_[static_cast<std::size_t>(id)];
            (q.x - px) * (q.x - px) + (q.y - py) * (q.y - py) <= rr2)
          out.push_back(id);
  std::sort(out.begin(), out.end());  // the scans below run in index order, as over the whole tree
}

bool NhRrtStar::edge(const Pose2& from, const Pose2& target, double max_length, bool must_reach,
                     RolloutResult& out) const {
  RolloutLimits lim = settings_.rollout;
  lim.max_length = max_length;
  if (obstacles_ != nullptr) {
    // Every pose of the rollout lies within its arc length of `from`: only the circles that can reach that far
    // are checked, with the same answer as all of them.
    obstacles_->nearby(from.position(), max_length + 1e-6, local_obstacles_);
    auto valid = [this](const Pose2& q) { return inBounds(q) && !local_obstacles_.blocked(q.position()); };
    out = settings_.fast_trig ? rollout<FastTrig>(from, target, settings_.gains, lim, valid)
                              : rollout<LibmTrig>(from, target, settings_.gains, lim, valid);
  } else {
    auto valid = [this](const Pose2& q) { return poseValid(q); };
    out = settings_.fast_trig ? rollout<FastTrig>(from, target, settings_.gains, lim, valid)
                              : rollout<LibmTrig>(from, target, settings_.gains, lim, valid);
  }
  if (out.blocked || out.length <= 0.0) return false;
  if (must_reach && (!out.reached || std::abs(out.heading_error) > settings_.connect_heading_tolerance)) return false;
  return true;
}

double NhRrtStar::edgeCost(const Pose2& from, const RolloutResult& ro) const {
  return settings_.edge_cost == EdgeCost::Eq5 ? eq5Distance(from, ro.end, settings_.gains, settings_.fast_trig)
                                               : ro.length;
}

bool NhRrtStar::inGoal(const Pose2& p) const {
  return (p.position() - settings_.goal.position()).norm() <= settings_.goal_position_tolerance &&
         std::abs(wrapAngle(p.theta - settings_.goal.theta)) <= settings_.goal_heading_tolerance;
}

double NhRrtStar::nearRadius() const {
  // RRT*'s shrinking ball in 3 dimensions, capped by near_radius.
  const double n = static_cast<double>(nodes_.size()) + 1.0;
  return std::min(settings_.near_radius, 2.0 * settings_.near_radius * std::cbrt(std::log(n) / n));
}

void NhRrtStar::tryConnectGoal(int id, Clock::time_point t0) {
  // Goal connection: one full control-law rollout from the new node to q_g (three target headings). It turns
  // every node that sees the goal into a solution at once; from far out, where an obstacle in between blocks
  // it, it is most of a hard plan's time (Settings::goal_connect_radius).
  const Node& from = nodes_[id];
  const double e = (from.pose.position() - settings_.goal.position()).norm();
  if (!goal_nodes_.empty() && from.cost + e >= best_cost_bound_) return;  // cannot improve
  if (id != 0 && settings_.goal_connect_radius > 0.0 && e > settings_.goal_connect_radius) return;
  const double max_len = 2.0 * e + settings_.rollout.max_length;
  // q_g's heading is only a guess (eq. 4): aim at it and at the edges of the
  // heading tolerance, since an extended goal right behind an obstacle is
  // often reachable only from the side.
  RolloutResult ro;
  Pose2 target = settings_.goal;
  bool found = false;
  for (const double dh : {0.0, -0.8, 0.8}) {
    target.theta = wrapAngle(settings_.goal.theta + dh * settings_.goal_heading_tolerance);
    if (edge(from.pose, target, max_len, false, ro) && inGoal(ro.end)) {
      found = true;
      break;
    }
  }
  if (!found) return;
  Node g;
  g.pose = ro.end;
  g.parent = id;
  g.cost = from.cost + edgeCost(from.pose, ro);
  g.edge_target = target;
  g.edge_max = max_len;
  const int gid = addNode(g);
  nodes_[id].children.push_back(gid);
  goal_nodes_.push_back(gid);
  best_cost_bound_ = std::min(best_cost_bound_, g.cost);
  best_goal_cost_ = std::min(best_goal_cost_, g.cost);
  if (first_solution_s_ < 0.0) {
    first_solution_s_ = seconds(t0);
    first_solution_iteration_ = iterations_;
  }
}

void NhRrtStar::addGoalNode(int id, Clock::time_point t0) {
  goal_nodes_.push_back(id);
  best_goal_cost_ = std::min(best_goal_cost_, nodes_[id].cost);
  if (first_solution_s_ < 0.0) {
    first_solution_s_ = seconds(t0);
    first_solution_iteration_ = iterations_;
  }
}

/// The warm start (planner.warm_start): RRT*'s extend step aimed along the path being followed instead of at
/// random samples. From q_r, a steering rollout (one edge, at most planner.max_edge_length) aims at the path's
/// pose one edge length beyond the pose nearest the tree's newest node; where it ends joins the tree as an
/// ordinary node (collision-checked pose by pose, like every edge) and tries the goal connection. The chain
/// stops at a blocked rollout, at the path's end, when it no longer advances along the path, or at a goal
/// connection. A chain that ends without a goal connection is taken out of the tree again: a dead end (the path
/// now runs into an obstacle) would otherwise draw the samples' extensions toward it. Nothing of the old path
/// is trusted: it only says where to aim.
void NhRrtStar::seedFromPath(Clock::time_point t0) {
  const Span<Pose2>& path = settings_.warm_path;
  if (path.size < 2) return;
  const double reach = settings_.rollout.max_length;
  auto nearestFrom = [&](std::size_t from, const Vec2& p) {  // nearest pose at or after `from`
    std::size_t best_i = from;
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = from; i < path.size; ++i) {
      const double d2 = (path[i].position() - p).squaredNorm();
      if (d2 < best) {
        best = d2;
        best_i = i;
      }
    }
    return best_i;
  };
  const std::size_t tree_before = nodes_.size();
  int current = 0;
  std::size_t along = nearestFrom(0, nodes_[0].pose.position());
  RolloutResult ro;
  while (along + 1 < path.size) {
    std::size_t aim = along;
    double arc = 0.0;
    while (aim + 1 < path.size && arc < reach) {
      arc += (path[aim + 1].position() - path[aim].position()).norm();
      ++aim;
    }
    const Pose2 target{path[aim].x, path[aim].y, wrapAngle(path[aim].theta)};
    if (!target.isFinite() || !edge(nodes_[current].pose, target, reach, false, ro)) break;
    Node n;
    n.pose = ro.end;
    n.parent = current;
    n.cost = nodes_[current].cost + edgeCost(nodes_[current].pose, ro);
    n.edge_target = target;
    n.edge_max = reach;
    const int id = addNode(n);
    nodes_[current].children.push_back(id);
    current = id;
    if (inGoal(n.pose)) addGoalNode(id, t0);
    else tryConnectGoal(id, t0);
    if (!goal_nodes_.empty()) break;
    const std::size_t next = nearestFrom(along, n.pose.position());
    if (next <= along) break;  // no progress along the path
    along = next;
  }
  if (goal_nodes_.empty()) truncateTree(tree_before);
}

void NhRrtStar::truncateTree(std::size_t size) {
  while (nodes_.size() > size) {
    const int id = static_cast<int>(nodes_.size()) - 1;
    const Node& n = nodes_.back();
    // Nodes leave in the reverse order they joined, so each is still the head of its grid cell.
    const std::size_t c = static_cast<std::size_t>(grid_.cellY(n.pose.y)) * static_cast<std::size_t>(grid_.nx) +
                          static_cast<std::size_t>(grid_.cellX(n.pose.x));
    grid_.head[c] = grid_.next[static_cast<std::size_t>(id)];
    if (n.parent >= 0) {
      auto& siblings = nodes_[static_cast<std::size_t>(n.parent)].children;
      siblings.erase(std::remove(siblings.begin(), siblings.end(), id), siblings.end());
    }
    nodes_.pop_back();
    keys_.pop_back();
    node_x_.pop_back();
    node_y_.pop_back();
    node_theta_.pop_back();
  }
}

void NhRrtStar::reserveTree() {
  // An iteration adds at most two nodes (x_new and a goal node): the whole budget's tree without a reallocation
  // up to 256 iterations (513 nodes, under malloc's threshold for a mapping of its own), growing from there.
  const int budget = std::min(std::max(0, settings_.max_iterations), 256);
  const std::size_t n = nodes_.size() + 2 * static_cast<std::size_t>(budget) + 1;
  nodes_.reserve(n);
  keys_.reserve(n);
  node_x_.reserve(n);
  node_y_.reserve(n);
  node_theta_.reserve(n);
  bound2_.reserve(n);
  grid_.next.reserve(n);
}

void NhRrtStar::propagateCost(int node, double delta) {
  for (int c : nodes_[node].children) {
    nodes_[c].cost += delta;
    propagateCost(c, delta);
  }
}

void NhRrtStar::resetSearch() {
  nodes_.clear();
  keys_.clear();
  node_x_.clear();
  node_y_.clear();
  node_theta_.clear();
  goal_nodes_.clear();
  dense_.clear();
  iterations_ = 0;
  proved_unreachable_ = false;
  first_solution_s_ = -1.0;
  first_solution_iteration_ = -1;
  best_cost_ = 0.0;
  best_cost_bound_ = std::numeric_limits<double>::infinity();
  best_goal_cost_ = std::numeric_limits<double>::infinity();
}

bool NhRrtStar::beginSearch(const ob::State* start_state, Clock::time_point t0) {
  resetSearch();
  const auto* bounds_space = si_->getStateSpace()->as<ob::SE2StateSpace>();
  const ob::RealVectorBounds& b = bounds_space->getBounds();
  bx_lo_ = b.low[0];
  bx_hi_ = b.high[0];
  by_lo_ = b.low[1];
  by_hi_ = b.high[1];
  const auto* ours = dynamic_cast<const InflatedCircleChecker*>(si_->getStateValidityChecker().get());
  obstacles_ = ours != nullptr ? &ours->obstacles() : nullptr;
  setLowerBoundGains(settings_.gains);
  // Cells of about a quarter of the neighbour radius: a near-set query visits ~81 cells at most.
  grid_.reset(b.low[0], b.low[1], b.high[0], b.high[1], std::max(0.05, 0.25 * settings_.near_radius));
  Node root;
  root.pose = toPose(start_state);
  addNode(root);
  if (inGoal(root.pose)) {
    goal_nodes_.push_back(0);
    best_goal_cost_ = 0.0;
    first_solution_s_ = seconds(t0);
    first_solution_iteration_ = 0;
  } else if (settings_.direct_first) {
    tryConnectGoal(0, t0);  // the direct control-law path, when it is free, is found at once
  }
  if (goal_nodes_.empty() && !settings_.warm_path.empty()) seedFromPath(t0);
  if (goal_nodes_.empty() && settings_.infeasibility_check && obstacles_ != nullptr &&
      goalUnreachable(*obstacles_, bx_lo_, by_lo_, bx_hi_, by_hi_, root.pose.position(), settings_.goal.position(),
                      settings_.goal_position_tolerance, settings_.rollout.step)) {
    proved_unreachable_ = true;
    return false;
  }
  return true;
}

Pose2 NhRrtStar::drawSample(Random& rng) const {
  // The goal with probability goal_bias (anywhere in its heading band), else uniform in the box and heading window.
  Pose2 sample;
  if (rng.uniform() < settings_.goal_bias) {
    sample = settings_.goal;
    sample.theta = wrapAngle(sample.theta + rng.uniform(-1.0, 1.0) * settings_.goal_heading_tolerance);
  } else {
    sample = {rng.uniform(bx_lo_, bx_hi_), rng.uniform(by_lo_, by_hi_),
              wrapAngle(rng.uniform(settings_.theta_min, settings_.theta_max))};
  }
  return sample;
}

void NhRrtStar::chooseParent(Node& fresh, int nearest, double r) {
  // "Near to x_new": Dist(n → x_new) ≤ r, cheapest first by a lower bound.
  const ControlLawGains& g = settings_.gains;
  const double hx = std::cos(fresh.pose.theta), hy = std::sin(fresh.pose.theta);
  candidates_.clear();
  for (const int i : near_) {
    if (i == nearest) continue;
    const Node& n = nodes_[static_cast<std::size_t>(i)];
    const double e = (n.pose.position() - fresh.pose.position()).norm();
    if (e > r || e < 1e-9) continue;
    if (eq5LowerBound2(fresh.pose.x - n.pose.x, fresh.pose.y - n.pose.y, hx, hy,
                       headingGap(fresh.pose.theta, n.pose.theta), lb_kphi2_, lb_t_, lb_c_, lb_quadrature_) > r * r)
      continue;
    if (eq5Exceeds(n.pose, fresh.pose, g, settings_.fast_trig, r)) continue;
    candidates_.emplace_back(n.cost + e, i);
  }
  std::sort(candidates_.begin(), candidates_.end());
  const double connect_max = 2.0 * r + settings_.rollout.max_length;
  RolloutResult ro;
  for (const auto& [lower_bound, i] : candidates_) {
    if (lower_bound >= fresh.cost) break;  // no later candidate can be cheaper
    if (!edge(nodes_[i].pose, fresh.pose, connect_max, true, ro)) continue;
    const double c = nodes_[i].cost + edgeCost(nodes_[i].pose, ro);
    if (c < fresh.cost) {
      fresh.cost = c;
      fresh.parent = i;
      fresh.edge_target = fresh.pose;
      fresh.edge_max = connect_max;
    }
  }
}

void NhRrtStar::rewire(int id, double r) {
  // "Near from x_new": Dist(x_new → n) ≤ r, its own rollouts (no reuse of chooseParent's checks). The same
  // nodes within r, in index order (x_new itself is not among them).
  struct {
    Pose2 pose;
    int parent;
    double cost;
  } const fresh{nodes_[static_cast<std::size_t>(id)].pose, nodes_[static_cast<std::size_t>(id)].parent,
                nodes_[static_cast<std::size_t>(id)].cost};  // x_new's, unchanged by its own rewiring
  const double connect_max = 2.0 * r + settings_.rollout.max_length;
  RolloutResult ro;
  for (const int ii : near_) {
    const auto i = static_cast<std::size_t>(ii);
    if (ii == fresh.parent || i == 0) continue;
    Node& n = nodes_[i];
    const double e = (n.pose.position() - fresh.pose.position()).norm();
    if (e > r || e < 1e-9 || fresh.cost + e >= n.cost) continue;
    const NodeKey& k = keys_[i];
    if (eq5LowerBound2(n.pose.x - fresh.pose.x, n.pose.y - fresh.pose.y, k.hx, k.hy,
                       headingGap(n.pose.theta, fresh.pose.theta), lb_kphi2_, lb_t_, lb_c_, lb_quadrature_) > r * r)
      continue;
    if (eq5Exceeds(fresh.pose, n.pose, settings_.gains, settings_.fast_trig, r)) continue;
    if (!edge(fresh.pose, n.pose, connect_max, true, ro)) continue;
    const double c = fresh.cost + edgeCost(fresh.pose, ro);
    if (c >= n.cost) continue;
    // Re-parent n under x_new unless that would close a cycle (x_new descends from n).
    bool cycle = false;
    for (int a = fresh.parent; a >= 0; a = nodes_[a].parent)
      if (a == ii) {
        cycle = true;
        break;
      }
    if (cycle) continue;
    auto& siblings = nodes_[n.parent].children;
    siblings.erase(std::find(siblings.begin(), siblings.end(), ii));
    const double delta = c - n.cost;
    n.parent = id;
    n.cost = c;
    n.edge_target = n.pose;
    n.edge_max = connect_max;
    nodes_[id].children.push_back(ii);
    propagateCost(ii, delta);
  }
}

void NhRrtStar::iterate(Random& rng, Clock::time_point t0) {
  const Pose2 sample = drawSample(rng);
  if (!poseValid(sample)) return;
  // Nearest by eq. 5 from node to sample (one bounded pass over the tree, nearestByBounds).
  const int nearest = nearestTo(sample);
  if (nearest < 0) return;
  // Steer: a control-law rollout toward the sample, at most one edge long.
  RolloutResult ro;
  if (!edge(nodes_[nearest].pose, sample, settings_.rollout.max_length, false, ro)) return;
  Node fresh;
  fresh.pose = ro.end;
  fresh.parent = nearest;
  fresh.cost = nodes_[nearest].cost + edgeCost(nodes_[nearest].pose, ro);
  fresh.edge_target = sample;
  fresh.edge_max = settings_.rollout.max_length;
  const double r = nearRadius();
  withinRadius(fresh.pose.position(), r, near_);
  chooseParent(fresh, nearest, r);
  const int id = addNode(fresh);
  nodes_[static_cast<std::size_t>(fresh.parent)].children.push_back(id);
  rewire(id, r);
  if (inGoal(nodes_[id].pose)) addGoalNode(id, t0);
  else tryConnectGoal(id, t0);
}

ob::PlannerStatus NhRrtStar::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  const auto t0 = Clock::now();
  const ob::State* start_state = pis_.nextStart();
  if (start_state == nullptr) return ob::PlannerStatus::INVALID_START;
  scratch_ = si_->allocState();
  struct FreeScratch {
    NhRrtStar* self;
    ~FreeScratch() {
      self->si_->freeState(self->scratch_);
      self->scratch_ = nullptr;
    }
  } free_scratch{this};
  if (!beginSearch(start_state, t0)) return ob::PlannerStatus::TIMEOUT;  // proved unreachable

  Random rng(settings_.seed);
  // Early stop (Settings::optimality_gap): against the straight line to q_g.
  const double straight = (nodes_[0].pose.position() - settings_.goal.position()).norm();
  const double good_enough = settings_.optimality_gap > 0.0 ? (1.0 + settings_.optimality_gap) * straight : -1.0;
  // Early stop (Settings::refine_iterations): a bounded refinement after the first solution.
  auto refined = [&] {
    return settings_.refine_iterations > 0 && first_solution_iteration_ >= 0 &&
           iterations_ - first_solution_iteration_ >= settings_.refine_iterations;
  };
  if (iterations_ < settings_.max_iterations && !(best_goal_cost_ <= good_enough)) reserveTree();
  while (iterations_ < settings_.max_iterations && !ptc && !(best_goal_cost_ <= good_enough) && !refined()) {
    ++iterations_;
    iterate(rng, t0);
  }

  if (goal_nodes_.empty()) return ob::PlannerStatus::TIMEOUT;  // "no path": never an approximate one
  int best_goal = goal_nodes_.front();
  for (int id : goal_nodes_)
    if (nodes_[id].cost < nodes_[best_goal].cost) best_goal = id;
  best_cost_ = nodes_[best_goal].cost;
  buildDensePath(best_goal);

  auto path = std::make_shared<og::PathGeometric>(si_);
  std::vector<ob::State*>& states = path->getStates();  // the path owns (and frees) the states put here
  states.reserve(dense_.size());
  for (const Pose2& p : dense_) {
    states.push_back(si_->allocState());
    fromPose(p, states.back());
  }
  pdef_->addSolutionPath(path, false, 0.0, getName());
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void NhRrtStar::buildDensePath(int goal_node) {
  std::vector<int> chain;
  for (int id = goal_node; id >= 0; id = nodes_[id].parent) chain.push_back(id);
  std::reverse(chain.begin(), chain.end());
  dense_.clear();
  dense_.push_back(nodes_[chain.front()].pose);
  for (std::size_t k = 1; k < chain.size(); ++k) {
    const Node& child = nodes_[chain[k]];
    // Re-roll the very rollout that made this edge: same start, target and limit.
    RolloutLimits lim = settings_.rollout;
    lim.max_length = child.edge_max;
    Pose2 from = nodes_[chain[k - 1]].pose;
    auto keep = [this](const Pose2& q) {
      dense_.push_back(q);
      return true;
    };
    if (settings_.fast_trig) rollout<FastTrig>(from, child.edge_target, settings_.gains, lim, keep);
    else rollout<LibmTrig>(from, child.edge_target, settings_.gains, lim, keep);
  }
}

void NhRrtStar::getPlannerData(ob::PlannerData& data) const {
  Planner::getPlannerData(data);
  ob::State* s = si_->allocState();
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    fromPose(nodes_[i].pose, s);
    if (i == 0) data.addStartVertex(ob::PlannerDataVertex(s, 0));
    else {
      ob::State* p = si_->allocState();
      fromPose(nodes_[nodes_[i].parent].pose, p);
      data.addEdge(ob::PlannerDataVertex(p, nodes_[i].parent), ob::PlannerDataVertex(s, static_cast<int>(i)));
      si_->freeState(p);
    }
  }
  si_->freeState(s);
}

// ---------------------------------------------------------------------------
namespace {

/// Builds SpaceInformation and ProblemDefinition for one local problem on `space`.
struct OmplProblem {
  ob::SpaceInformationPtr si;
  ob::ProblemDefinitionPtr pdef;
};

/// The search area as SE2 bounds on `space`.
void setSearchBounds(const ob::StateSpacePtr& space, const PlanResult& prepared) {
  // OMPL rejects empty bounds: a zero-size area (ε = 0, robot at rest) gets a sliver.
  const double pad = 1e-6;
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, prepared.area.xmin - pad);
  bounds.setHigh(0, prepared.area.xmax + pad);
  bounds.setLow(1, prepared.area.ymin - pad);
  bounds.setHigh(1, prepared.area.ymax + pad);
  space->as<ob::SE2StateSpace>()->setBounds(bounds);
}

/// The problem definition of one plan on `si`: q_r and the goal region about q_g.
ob::ProblemDefinitionPtr makeDefinition(const ob::SpaceInformationPtr& si, const PlannerSetup& setup,
                                        const PlanRequest& req, const PlanResult& prepared) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  ob::ScopedState<> start(si->getStateSpace());
  fromPose({req.pose.x, req.pose.y, wrapAngle(req.pose.theta)}, start.get());  // SE2 bounds want yaw in [−π, π]
  pdef->addStartState(start);
  pdef->setGoal(std::make_shared<PoseGoalRegion>(si, prepared.goal.goal, setup.planner.goal_tolerance,
                                                 setup.planner.goal_heading_tolerance));
  return pdef;
}

OmplProblem makeProblem(const ob::StateSpacePtr& space, const PlannerSetup& setup, const PlanRequest& req,
                        const PlanResult& prepared) {
  setSearchBounds(space, prepared);
  OmplProblem p;
  p.si = std::make_shared<ob::SpaceInformation>(space);
  PlanningObstacles grown;
  grown.build(req.pose.position(), req.obstacles, setup.planner.lambda_sf_obs, setup.nearStartRadius());
  p.si->setStateValidityChecker(std::make_shared<InflatedCircleChecker>(p.si, std::move(grown)));
  p.si->setStateValidityCheckingResolution(std::min(0.5, setup.planner.rollout_step / space->getMaximumExtent()));
  p.si->setup();
  p.pdef = makeDefinition(p.si, setup, req, prepared);
  return p;
}

ob::PlannerTerminationCondition budgetCondition(const PlanBudget& budget) {
  return budget.seconds < 1e299 ? ob::timedPlannerTerminationCondition(budget.seconds)
                                : ob::plannerNonTerminatingCondition();
}

struct QuietOmpl {
  QuietOmpl() { ompl::msg::setLogLevel(ompl::msg::LOG_WARN); }
};

}  // namespace

struct NhRrtStarPlanner::Impl {
  QuietOmpl quiet;
  ob::StateSpacePtr space = std::make_shared<ob::SE2StateSpace>();
  /// Set up once and kept: a plan changes only the space's bounds and the checker's obstacles, which the
  /// NH-RRT* reads as they are (OMPL's setup derives only the motion validator's resolution, which it never uses).
  ob::SpaceInformationPtr si;
  std::shared_ptr<InflatedCircleChecker> checker;

  OmplProblem problem(const PlannerSetup& setup, const PlanRequest& req, const PlanResult& prepared) {
    setSearchBounds(space, prepared);
    if (!si) {
      si = std::make_shared<ob::SpaceInformation>(space);
      checker = std::make_shared<InflatedCircleChecker>(si, PlanningObstacles{});
      si->setStateValidityChecker(checker);
      si->setup();
    }
    checker->obstacles().build(req.pose.position(), req.obstacles, setup.planner.lambda_sf_obs,
                               setup.nearStartRadius());
    return {si, makeDefinition(si, setup, req, prepared)};
  }
};

NhRrtStarPlanner::NhRrtStarPlanner(const PlannerSetup& setup) : setup_(setup), impl_(std::make_unique<Impl>()) {}
NhRrtStarPlanner::~NhRrtStarPlanner() = default;

PlanResult NhRrtStarPlanner::plan(const PlanRequest& req, const PlanBudget& budget) {
  const auto t0 = Clock::now();
  PlanResult res;
  if (!preparePlan(setup_, req, res)) {
    res.total_s = seconds(t0);
    return res;
  }
  const OmplProblem prob = impl_->problem(setup_, req, res);
  NhRrtStar planner(prob.si);
  NhRrtStar::Settings s;
  const PlannerParams& pp = setup_.planner;
  s.gains = setup_.control_law;
  s.rollout.step = pp.rollout_step;
  s.rollout.max_length = pp.max_edge_length;
  s.rollout.max_curvature = pp.max_curvature;
  s.rollout.law_step = pp.law_step;
  s.rollout.reach_position = 0.25 * pp.goal_tolerance;  // pathEndTolerance() depends on this quarter
  s.goal = res.goal.goal;
  s.goal_position_tolerance = pp.goal_tolerance;
  s.goal_heading_tolerance = pp.goal_heading_tolerance;
  s.goal_bias = pp.goal_bias;
  s.near_radius = pp.near_radius;
  s.theta_min = res.area.theta_min;
  s.theta_max = res.area.theta_max;
  s.max_iterations = budget.iterations;
  s.optimality_gap = pp.optimality_gap;
  s.refine_iterations = pp.refine_iterations;
  s.edge_cost = pp.edge_cost;
  s.direct_first = pp.direct_first == Switch::On;
  s.infeasibility_check = pp.infeasibility_check == Switch::On;
  if (pp.warm_start == Switch::On) s.warm_path = req.warm_start;
  s.fast_trig = pp.fast_trig == Switch::On;
  s.goal_connect_radius = pp.goal_connect_radius;
  s.seed = budget.seed;
  planner.setSettings(s);
  planner.setProblemDefinition(prob.pdef);
  planner.setup();
  const ob::PlannerStatus status = planner.solve(budgetCondition(budget));
  res.iterations = planner.iterations();
  res.first_solution_s = planner.firstSolutionSeconds();
  if (status == ob::PlannerStatus::EXACT_SOLUTION) {
    res.status = PlanStatus::Found;
    res.path.assign(Span<Pose2>(planner.densePath()));
  } else {
    res.status = planner.provedUnreachable() ? PlanStatus::Unreachable : PlanStatus::NoPath;
  }
  res.total_s = seconds(t0);
  return res;
}

PlanResult ReedsSheppRrtStarPlanner::plan(const PlanRequest& req, const PlanBudget& budget) {
  static const QuietOmpl quiet;
  const auto t0 = Clock::now();
  PlanResult res;
  if (!preparePlan(setup_, req, res)) {
    res.total_s = seconds(t0);
    return res;
  }
  auto space = std::make_shared<ob::ReedsSheppStateSpace>(1.0 / setup_.planner.max_curvature);
  const OmplProblem prob = makeProblem(space, setup_, req, res);
  auto planner = std::make_shared<og::RRTstar>(prob.si);
  planner->setRange(setup_.planner.max_edge_length);
  planner->setGoalBias(setup_.planner.goal_bias);
  planner->setProblemDefinition(prob.pdef);
  planner->setup();
  // The stock planner has no iteration budget: the deterministic schedule gets
  // the same wall-clock time the real-time one would.
  const double secs = budget.seconds < 1e299 ? budget.seconds : setup_.planner.time_budget;
  // Stock RRTstar adds its solution to the problem definition only when it
  // returns; the intermediate-solution callback reports the first one as found.
  prob.pdef->setIntermediateSolutionCallback(
      [&res, t0](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost&) {
        if (res.first_solution_s < 0.0) res.first_solution_s = seconds(t0);
      });
  const ob::PlannerTerminationCondition ptc([&] { return seconds(t0) > secs; });
  const ob::PlannerStatus status = planner->solve(ptc);
  if (status == ob::PlannerStatus::EXACT_SOLUTION) {
    auto path = prob.pdef->getSolutionPath()->as<og::PathGeometric>();
    const double len = path->length();
    path->interpolate(static_cast<unsigned>(std::max(2.0, std::ceil(len / setup_.planner.rollout_step))));
    res.status = PlanStatus::Found;
    for (std::size_t i = 0; i < path->getStateCount(); ++i) res.path.push_back(toPose(path->getState(static_cast<unsigned>(i))));
    if (res.first_solution_s < 0.0) res.first_solution_s = seconds(t0);
  } else {
    res.status = PlanStatus::NoPath;
  }
  res.total_s = seconds(t0);
  return res;
}

}  // namespace conav::core
