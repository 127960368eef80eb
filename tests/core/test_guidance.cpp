#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>
#include <vector>

#include "conav/core/guidance.hpp"

using namespace conav::core;

// Counts heap allocations made while `g_counting` is set.
static std::atomic<long> g_allocations{0};
static std::atomic<bool> g_counting{false};
void* operator new(std::size_t n) {
  if (g_counting) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

Params stoppingPoint(double lead = 0.0) {
  Params p;
  p.guidance.fc_reference = FcReference::StoppingPoint;
  p.guidance.fc_lead_time = lead;
  return p;
}

Path straightPath(double x0, double x1, double y, int n) {
  std::vector<Pose2> poses;
  for (int i = 0; i < n; ++i) poses.push_back({x0 + (x1 - x0) * i / (n - 1), y, 0.0});
  return Path(poses);
}

}  // namespace

TEST(Guidance, FirstPathIsTaken) {
  GuidanceController c(Params{});
  const Path p = straightPath(0, 1, 0.2, 20);
  const GuidanceOutput& out = c.update({{0, 0, 0}, {1, 0, 0}, {}, &p});
  EXPECT_TRUE(out.path_swapped);
  EXPECT_TRUE(out.has_path);
  EXPECT_NEAR(out.lambda_p, 0.2, 1e-12);
  // f_o alone, toward the path (+y): f = k·(e^{α(0.2 − 0.05)} − 1), α = 0.4/0.25; robot faces +x → f_ω > 0.
  const double expected = 3.0 * (std::exp(1.6 * 0.15) - 1.0);
  EXPECT_NEAR(out.f.w, expected, 1e-12);
  EXPECT_NEAR(out.f.v, 0.0, 1e-12);
  EXPECT_FALSE(std::isfinite(out.lambda_o));
}

TEST(Guidance, KeepsShorterRelevantPath) {
  GuidanceController c(Params{});
  const Path current = straightPath(0, 1, 0, 20);  // ends at q_g = (1, 0)
  c.update({{0, 0, 0}, {1, 0, 0}, {}, &current});
  const Path longer = straightPath(0, 1.3, 0, 20);  // ends 0.3 from q_g: still relevant-looking
  const GuidanceOutput& out = c.update({{0, 0, 0}, {1, 0, 0}, {}, &longer});
  EXPECT_FALSE(out.path_swapped);
  EXPECT_NEAR(c.path().length(), 1.0, 1e-12);
}

TEST(Guidance, SwapsToShorterPath) {
  GuidanceController c(Params{});
  const Path current = straightPath(0, 1.3, 0, 20);
  c.update({{0, 0, 0}, {1, 0, 0}, {}, &current});
  const Path shorter = straightPath(0, 1.0, 0, 20);
  EXPECT_TRUE(c.update({{0, 0, 0}, {1, 0, 0}, {}, &shorter}).path_swapped);
  EXPECT_NEAR(c.path().length(), 1.0, 1e-12);
}

TEST(Guidance, SwapsAwayFromIrrelevantPath) {
  Params params;
  params.guidance.path_irrelevance = 0.5;
  GuidanceController c(params);
  const Path old_path = straightPath(0, 0.4, 0, 10);  // ends 0.6 m short of q_g = (1, 0): irrelevant
  c.update({{0, 0, 0}, {1, 0, 0}, {}, &old_path});
  const Path longer = straightPath(0, 1.0, 0, 30);
  EXPECT_TRUE(c.update({{0, 0, 0}, {1, 0, 0}, {}, &longer}).path_swapped);
  EXPECT_NEAR(c.path().length(), 1.0, 1e-12);
}

TEST(Guidance, CollisionForcePushesAwayFromNearestObstacle) {
  GuidanceController c(Params{}, GuidanceMode::CollisionOnly);
  const std::vector<Circle> obstacles{{Vec2(0.5, 0.0), 0.3}, {Vec2(-3.0, 0.0), 0.3}};
  const GuidanceOutput& out = c.update({{0, 0, 0}, {0, 0, 0}, obstacles, nullptr});
  EXPECT_EQ(out.active_obstacles, 1u);  // the far one is beyond d = 1.5
  EXPECT_NEAR(out.lambda_o, 0.2, 1e-12);
  EXPECT_NEAR(out.f.v, -3.0 * (std::exp(0.2) - 1.0), 1e-12);  // facing it: pushed back
  EXPECT_NEAR(out.f.w, 0.0, 1e-12);
}

TEST(Guidance, WithoutABrakingLimitFcIsThePapersNearestObstacleForce) {
  // The default (+inf, eq. 8's plant) ignores q̇_r: the nearest obstacle, f_c(λ_o).
  GuidanceController c(Params{}, GuidanceMode::CollisionOnly);
  EXPECT_FALSE(std::isfinite(c.brakingDeceleration()));
  const std::vector<Circle> obstacles{{Vec2(0.0, 0.5), 0.3}, {Vec2(0.55, 0.0), 0.3}};  // λ 0.2 beside, 0.25 ahead
  const GuidanceOutput& out = c.update({{0, 0, 0}, {1, 0, 0}, obstacles, nullptr});
  EXPECT_EQ(out.fc_obstacle, 0);
  EXPECT_NEAR(out.lambda_c, 0.2, 1e-12);
  EXPECT_NEAR(out.fc_world.y(), -3.0 * (std::exp(0.2) - 1.0), 1e-12);  // pushed away from the one beside
  EXPECT_NEAR(out.fc_world.x(), 0.0, 1e-12);
}

TEST(Guidance, StoppingPointActsFromWhereTheRobotWouldStop) {
  // Driving at 1 m/s at the obstacle 0.25 ahead with a = 2.5: it would stop
  // 0.25 − 1/(2·2.5) = 0.05 from it, closer than the 0.2 of the one beside
  // (approached at 0). f_c acts against the one ahead with λ_c = 0.05.
  GuidanceController c(stoppingPoint(), GuidanceMode::CollisionOnly);
  c.setBrakingDeceleration(2.5);
  const std::vector<Circle> obstacles{{Vec2(0.0, 0.5), 0.3}, {Vec2(0.55, 0.0), 0.3}};
  const GuidanceOutput& out = c.update({{0, 0, 0}, {1, 0, 0}, obstacles, nullptr});
  EXPECT_NEAR(out.lambda_o, 0.2, 1e-12);  // λ_o itself is still the nearest edge
  EXPECT_EQ(out.fc_obstacle, 1);
  EXPECT_NEAR(out.lambda_c, 0.05, 1e-12);
  EXPECT_NEAR(out.fc.v, -3.0 * (std::exp(0.4 - 0.05) - 1.0), 1e-12);
  EXPECT_NEAR(out.fc.w, 0.0, 1e-12);

  // At a standstill, or driving away, nothing is subtracted: Proposition 3's equilibrium is the paper's.
  for (const PoseRate& rate : {PoseRate{0, 0, 0}, PoseRate{-1, 0, 0}}) {
    const GuidanceOutput& still = c.update({{0, 0, 0}, rate, obstacles, nullptr});
    EXPECT_EQ(still.fc_obstacle, 0);
    EXPECT_NEAR(still.lambda_c, 0.2, 1e-12);
    EXPECT_NEAR(still.fc_world.y(), -3.0 * (std::exp(0.2) - 1.0), 1e-12);
  }

  // Only the approach component counts: 1 m/s at 60 degrees off the line of centres approaches at 0.5 m/s.
  const std::vector<Circle> ahead{{Vec2(0.55, 0.0), 0.3}};
  const GuidanceOutput& oblique = c.update({{0, 0, 0}, {0.5, std::sqrt(0.75), 0}, ahead, nullptr});
  EXPECT_NEAR(oblique.lambda_c, 0.25 - 0.25 / 5.0, 1e-12);

  // Not a deceleration: refused, the setting kept.
  for (const double bad : {0.0, -1.0, std::nan("")}) EXPECT_THROW(c.setBrakingDeceleration(bad), std::invalid_argument);
  EXPECT_DOUBLE_EQ(c.brakingDeceleration(), 2.5);

  // Past the point of no return (λ_c < 0) f_c saturates at f_c(0), as for λ_o < 0.
  const GuidanceOutput& late = c.update({{0.2, 0, 0}, {1, 0, 0}, ahead, nullptr});
  EXPECT_LT(late.lambda_c, 0.0);
  EXPECT_NEAR(late.fc.v, -3.0 * (std::exp(0.4) - 1.0), 1e-12);
}

TEST(Guidance, NearestIgnoresTheBrakingLimit) {
  // guidance.fc_reference: nearest is eq. 6 on the nearest obstacle whatever the plant reports.
  GuidanceController c(Params{}, GuidanceMode::CollisionOnly);
  c.setBrakingDeceleration(2.5);
  const std::vector<Circle> obstacles{{Vec2(0.0, 0.5), 0.3}, {Vec2(0.55, 0.0), 0.3}};
  const GuidanceOutput& out = c.update({{0, 0, 0}, {1, 0, 0}, obstacles, nullptr});
  EXPECT_EQ(out.fc_obstacle, 0);
  EXPECT_NEAR(out.lambda_c, 0.2, 1e-12);
}

TEST(Guidance, LeadTimeAddsTheDistanceCoveredWhileThePersonReacts) {
  // λ_c = λ_o − v_n t_lead − v_n²/2a: 0.25 − 0.2·1 − 1/5 < 0 ahead; on eq. 8's plant (a = ∞) 0.25 − 0.2.
  GuidanceController kinematic(stoppingPoint(0.2), GuidanceMode::CollisionOnly);
  const std::vector<Circle> ahead{{Vec2(0.55, 0.0), 0.3}};
  EXPECT_NEAR(kinematic.update({{0, 0, 0}, {1, 0, 0}, ahead, nullptr}).lambda_c, 0.05, 1e-12);
  GuidanceController braking(stoppingPoint(0.2), GuidanceMode::CollisionOnly);
  braking.setBrakingDeceleration(2.5);
  EXPECT_NEAR(braking.update({{0, 0, 0}, {1, 0, 0}, ahead, nullptr}).lambda_c, 0.25 - 0.2 - 0.2, 1e-12);
  // Standing still: the paper's λ_o.
  EXPECT_NEAR(braking.update({{0, 0, 0}, {0, 0, 0}, ahead, nullptr}).lambda_c, 0.25, 1e-12);
}

TEST(Guidance, MergedGapPushesStraightOutOfIt) {
  // Heading into a 0.16 m gap (narrower than the robot) between two discs, 0.15 m short of its mouth. The
  // paper's f_c pushes from the nearer disc, sideways into the other; the merged hull pushes straight back.
  const std::vector<Circle> pair{{Vec2(0.3, 0.38), 0.3}, {Vec2(0.3, -0.385), 0.3}};
  GuidanceController paper(Params{}, GuidanceMode::CollisionOnly);
  const GuidanceOutput& p = paper.update({{0, 0, 0}, {1, 0, 0}, pair, nullptr});
  EXPECT_GT(std::abs(p.fc_world.y()), 0.5 * std::abs(p.fc_world.x()));
  Params merged;
  merged.guidance.fc_merge_gap = 0.25;
  GuidanceController hull(merged, GuidanceMode::CollisionOnly);
  const GuidanceOutput& h = hull.update({{0, 0, 0}, {1, 0, 0}, pair, nullptr});
  EXPECT_LT(h.fc_world.x(), 0.0);
  EXPECT_LT(std::abs(h.fc_world.y()), 0.02 * std::abs(h.fc_world.x()));
  EXPECT_LT(h.lambda_c, p.lambda_c);  // the bridge is nearer than either disc
  // A gap wider than fc_merge_gap stays open.
  const std::vector<Circle> wide{{Vec2(0.3, 0.5), 0.3}, {Vec2(0.3, -0.5), 0.3}};
  EXPECT_NEAR(hull.update({{0, 0, 0}, {1, 0, 0}, wide, nullptr}).lambda_c,
              paper.update({{0, 0, 0}, {1, 0, 0}, wide, nullptr}).lambda_c, 1e-12);
}

TEST(Guidance, SumPushesOutOfAConcaveCorner) {
  // Two obstacles either side of the heading, equally near: one at a time, f_c turns the robot toward the
  // other; the sum's sideways parts cancel and it pushes straight back.
  const std::vector<Circle> corner{{Vec2(0.35, 0.3), 0.2}, {Vec2(0.35, -0.3), 0.2}};
  Params single;
  GuidanceController one(single, GuidanceMode::CollisionOnly);
  const GuidanceOutput& a = one.update({{0, 0, 0}, {1, 0, 0}, corner, nullptr});
  EXPECT_GT(std::abs(a.fc_world.y()), 0.1);
  Params sum;
  sum.guidance.fc_combine = FcCombine::Sum;
  GuidanceController both(sum, GuidanceMode::CollisionOnly);
  const GuidanceOutput& b = both.update({{0, 0, 0}, {1, 0, 0}, corner, nullptr});
  EXPECT_NEAR(b.fc_world.y(), 0.0, 1e-12);
  EXPECT_NEAR(b.fc_world.x(), 2.0 * a.fc_world.x(), 1e-12);
  // The sum is clipped to eq. 6's largest magnitude: a ring of obstacles cannot exceed Lemma 1's share.
  std::vector<Circle> ring;
  for (int i = 0; i < 6; ++i) ring.push_back({Vec2(0.3 * std::cos(i), 0.3 * std::sin(i) + 0.05), 0.2});
  EXPECT_LE(both.update({{0, 0, 0}, {0, 0, 0}, ring, nullptr}).fc_world.norm(),
            sum.guidance.k * (std::exp(sum.guidance.lambda_a) - 1.0) + 1e-12);
}

TEST(Guidance, LookaheadMeasuresFromThePointTheMappingMovesHolonomically) {
  // angular gain 4: f_c measures from 0.25 m ahead of the axle.
  Params ahead;
  ahead.guidance.angular_gain = 4.0;
  ahead.guidance.fc_point = FcPoint::Lookahead;
  GuidanceController c(ahead, GuidanceMode::CollisionOnly);
  const std::vector<Circle> wall{{Vec2(1.0, 0.0), 0.3}};
  const GuidanceOutput& facing = c.update({{0, 0, 0}, {0, 0, 0}, wall, nullptr});
  EXPECT_NEAR(facing.lambda_o, 0.7, 1e-12);  // λ_o stays the centre's
  EXPECT_NEAR(facing.lambda_c, 0.45, 1e-12);
  EXPECT_NEAR(c.update({{0, 0, kPi}, {0, 0, 0}, wall, nullptr}).lambda_c, 0.95, 1e-12);  // facing away
}

TEST(Guidance, TangentialShareTurnsAStalledRobotAside) {
  // Stalled in front of an obstacle, heading straight at its centre: the paper's f_c is radial and cannot
  // turn the robot; with fc_tangential it has a sideways part, toward the left by convention, and none at v_max.
  Params tangent;
  tangent.guidance.fc_tangential = 0.1;
  GuidanceController c(tangent, GuidanceMode::CollisionOnly);
  const std::vector<Circle> wall{{Vec2(1.3, 0.0), 1.0}};
  const GuidanceOutput& stalled = c.update({{0, 0, 0}, {0, 0, 0}, wall, nullptr});
  EXPECT_NEAR(stalled.fc_world.y() / stalled.fc_world.x(), -0.1, 1e-12);  // pushed back (−x) and to +y
  EXPECT_GT(stalled.fc.w, 0.0);
  EXPECT_NEAR(stalled.fc_world.norm(), 3.0 * (std::exp(0.1) - 1.0), 1e-12);  // same magnitude: Lemma 1 holds
  // Heading past it to the right (θ < 0), the sideways part points right.
  EXPECT_LT(c.update({{0, 0, -0.3}, {0, 0, 0}, wall, nullptr}).fc_world.y(), 0.0);
  const GuidanceOutput& moving = c.update({{0, 0, 0}, {1, 0, 0}, wall, nullptr});
  EXPECT_NEAR(moving.fc_world.y(), 0.0, 1e-12);
}

namespace {

// The defaults with every f_c departure on: the stopping point with `lead_time`, a 0.4 m merge gap, the sum, the
// look-ahead point and a `tangential` share.
Params everyDeparture(double lead_time, double tangential) {
  Params p;
  p.guidance.fc_reference = FcReference::StoppingPoint;
  p.guidance.fc_lead_time = lead_time;
  p.guidance.fc_merge_gap = 0.4;
  p.guidance.fc_combine = FcCombine::Sum;
  p.guidance.fc_point = FcPoint::Lookahead;
  p.guidance.fc_tangential = tangential;
  return p;
}

}  // namespace

// Lemma 1 with every f_c departure at once: |f| ≤ 2k(e^{λ_a} − 1) in the world frame.
TEST(Guidance, LemmaOneHoldsForEveryDeparture) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Params p = everyDeparture(0.3, 0.2);
  p.guidance.angular_gain = 12.0;
  GuidanceController c(p);
  c.setBrakingDeceleration(2.5);
  const double bound = totalForceBound(p.guidance);
  double worst = 0.0;
  for (int i = 0; i < 5000; ++i) {
    std::vector<Circle> obstacles;
    for (int k = 0; k < 6; ++k) obstacles.push_back({Vec2(0.8 * u(rng), 0.8 * u(rng)), 0.1 + 0.2 * (u(rng) + 1)});
    const Path path = straightPath(0, 1, 0.5 * u(rng), 10);
    const GuidanceOutput& out =
        c.update({{0.3 * u(rng), 0.3 * u(rng), kPi * u(rng)}, {u(rng), u(rng), 3 * u(rng)}, obstacles, &path});
    EXPECT_LE(out.f_world.norm(), bound * (1 + 1e-12));
    worst = std::max(worst, out.f_world.norm() / bound);
  }
  EXPECT_GT(worst, 0.8);
}

TEST(Guidance, MayTakeNewPathOnlyWhenAlgorithm2CouldSwap) {
  // Defaults: t_ahead = v_max / a_max = 1 s, so at 1 m/s along +x q_g = (1, 0);
  // a new path from the origin that ends within tol = 0.05 of q_g is at least 0.95 long.
  const double tol = Params{}.planner.goal_tolerance;
  GuidanceController c(Params{});
  const PoseRate ahead{1, 0, 0};
  EXPECT_TRUE(c.mayTakeNewPath({0, 0, 0}, ahead, {}, tol));  // no P yet

  const Path relevant_short = straightPath(0, 0.8, 0, 20);  // 0.8 left, ends 0.2 from q_g: relevant
  c.update({{0, 0, 0}, ahead, {}, &relevant_short});
  EXPECT_FALSE(c.mayTakeNewPath({0, 0, 0}, ahead, {}, tol));
  // What the next update does with a new path, as short as such a path can be: it keeps P.
  const Path best_possible = straightPath(0, 0.95, 0, 20);
  EXPECT_FALSE(c.update({{0, 0, 0}, ahead, {}, &best_possible}).path_swapped);
  // A planner that may end a path 0.25 short of q_g (0.75 < 0.8), or one that does not say: plan.
  EXPECT_TRUE(c.mayTakeNewPath({0, 0, 0}, ahead, {}, 0.25));
  EXPECT_TRUE(c.mayTakeNewPath({0, 0, 0}, ahead, {}, std::numeric_limits<double>::infinity()));

  // Slower: q_g moves in to 0.6 m, a new path could be shorter than P's 0.8.
  EXPECT_TRUE(c.mayTakeNewPath({0, 0, 0}, {0.6, 0, 0}, {}, tol));
  // Past P's end: exhausted.
  EXPECT_TRUE(c.mayTakeNewPath({0.9, 0, 0}, ahead, {}, tol));
  // Heading elsewhere: q_g = (0, 1) is 1.28 m from P's end, P is irrelevant.
  EXPECT_TRUE(c.mayTakeNewPath({0, 0, kPi / 2}, {0, 1, 0}, {}, tol));

  GuidanceController d(Params{});
  const Path reaches = straightPath(0, 1.0, 0, 20);  // 1.0 left: a 0.95 path would be shorter
  d.update({{0, 0, 0}, ahead, {}, &reaches});
  EXPECT_TRUE(d.mayTakeNewPath({0, 0, 0}, ahead, {}, tol));
  EXPECT_TRUE(d.update({{0, 0, 0}, ahead, {}, &best_possible}).path_swapped);
}

// guidance.path_comparison: total is the paper's line 1, length(P_new) < length(P): a robot far along P
// takes a detour shorter than the whole of P though longer than what is left of P; remaining keeps P.
TEST(Guidance, TotalComparisonIsThePapersLengthOfPAgainstLengthOfPNew) {
  const Path p = straightPath(0, 1.3, 0, 27);  // 1.3 long
  const Pose2 far_along{0.9, 0, 0};           // 0.4 of P left
  const PoseRate slow{0.4, 0, 0};             // q_g = (1.3, 0): P stays relevant
  std::vector<Pose2> detour;                  // from q_r to P's end, 1.0 long: > 0.4, < 1.3
  for (int i = 0; i <= 20; ++i) {
    const double s = i / 20.0, y = 0.4 * std::sin(kPi * s);
    detour.push_back({0.9 + 0.4 * s, y, 0.0});
  }
  const Path longer_than_left(detour);
  ASSERT_GT(longer_than_left.length(), 0.4);
  ASSERT_LT(longer_than_left.length(), 1.3);

  GuidanceController remaining(Params{});
  remaining.update({{0, 0, 0}, {1, 0, 0}, {}, &p});
  EXPECT_FALSE(remaining.update({far_along, slow, {}, &longer_than_left}).path_swapped);
  EXPECT_NEAR(remaining.path().length(), 1.3, 1e-12);

  Params paper;
  paper.guidance.path_comparison = PathComparison::Total;
  GuidanceController total(paper);
  total.update({{0, 0, 0}, {1, 0, 0}, {}, &p});
  EXPECT_TRUE(total.mayTakeNewPath(far_along, slow, {}, paper.planner.goal_tolerance));
  EXPECT_TRUE(total.update({far_along, slow, {}, &longer_than_left}).path_swapped);
  EXPECT_NEAR(total.path().length(), longer_than_left.length(), 1e-12);
  // Equal total lengths keep P: the paper's comparison is strict.
  const Path same = straightPath(0.9, 0.9 + longer_than_left.length(), 0, 27);
  EXPECT_FALSE(total.update({far_along, slow, {}, &same}).path_swapped);
}

// guidance.new_path_offer: until_taken keeps a declined P_new as "the most recent path" and swaps it in on
// a later tick when P becomes irrelevant, with no new plan offered on that tick; once forgets it.
TEST(Guidance, UntilTakenSwapsInADeclinedPathOneTickLater) {
  const Path p = straightPath(0, 1.0, 0, 20);  // ends at q_g = (1, 0)
  std::vector<Pose2> diagonal;                // toward (0.75, 0.75), 1.2 long: declined while P is relevant
  for (int i = 0; i <= 20; ++i) diagonal.push_back({0.6 * i / 20.0, 0.6 * i / 20.0 + 0.1 * std::sin(kPi * i / 20.0), kPi / 4});
  for (int i = 1; i <= 5; ++i) diagonal.push_back({0.6 + 0.15 * i / 5.0, 0.6 + 0.15 * i / 5.0, kPi / 4});
  const Path declined(diagonal);
  ASSERT_GT(declined.length(), 1.0);
  const Pose2 turned{0, 0, kPi / 4};
  const PoseRate toward{std::sqrt(0.5) * 1.06, std::sqrt(0.5) * 1.06, 0};  // q_g near the diagonal's end: P irrelevant

  for (const NewPathOffer offer : {NewPathOffer::Once, NewPathOffer::UntilTaken}) {
    Params params;
    params.guidance.new_path_offer = offer;
    GuidanceController c(params);
    c.update({{0, 0, 0}, {1, 0, 0}, {}, &p});
    EXPECT_FALSE(c.update({{0, 0, 0}, {1, 0, 0}, {}, &declined}).path_swapped);
    EXPECT_NEAR(c.path().length(), 1.0, 1e-12);
    const GuidanceOutput& later = c.update({turned, toward, {}, nullptr});  // no plan on this tick
    if (offer == NewPathOffer::UntilTaken) {
      EXPECT_TRUE(later.path_swapped);
      EXPECT_NEAR(c.path().length(), declined.length(), 1e-12);
      EXPECT_TRUE(c.pendingPath().empty());  // taken: nothing left to offer
      EXPECT_FALSE(c.update({turned, toward, {}, nullptr}).path_swapped);
    } else {
      EXPECT_FALSE(later.path_swapped);
      EXPECT_NEAR(c.path().length(), 1.0, 1e-12);
    }
  }
}

// A newer P_new supersedes the one held: the paper's "most recent path".
TEST(Guidance, UntilTakenHoldsTheMostRecentPath) {
  Params params;
  params.guidance.new_path_offer = NewPathOffer::UntilTaken;
  GuidanceController c(params);
  const Path p = straightPath(0, 1.0, 0, 20);
  c.update({{0, 0, 0}, {1, 0, 0}, {}, &p});
  const Path first = straightPath(0, 1.4, 0.05, 20), second = straightPath(0, 1.2, 0.05, 20);
  EXPECT_FALSE(c.update({{0, 0, 0}, {1, 0, 0}, {}, &first}).path_swapped);
  EXPECT_NEAR(c.pendingPath().length(), 1.4, 1e-12);
  EXPECT_FALSE(c.update({{0, 0, 0}, {1, 0, 0}, {}, &second}).path_swapped);
  EXPECT_NEAR(c.pendingPath().length(), 1.2, 1e-12);
  EXPECT_TRUE(c.mayTakeNewPath({0, 0, 0}, {1, 0, 0}, {}, params.planner.goal_tolerance));  // plan on: P_new may be taken later
  c.reset();
  EXPECT_TRUE(c.pendingPath().empty());
}

TEST(Guidance, ModesSwitchComponents) {
  const Path p = straightPath(0, 1, 0.2, 20);
  const std::vector<Circle> obstacles{{Vec2(0.5, -0.4), 0.2}};
  GuidanceController none(Params{}, GuidanceMode::None), only_c(Params{}, GuidanceMode::CollisionOnly),
      both(Params{}, GuidanceMode::Proposed);
  const GuidanceInput in{{0.4, 0, 0}, {1, 0, 0}, obstacles, &p};
  EXPECT_DOUBLE_EQ(none.update(in).f.norm(), 0.0);
  const GuidanceOutput oc = only_c.update(in);
  EXPECT_GT(oc.fc.norm(), 0.0);
  EXPECT_DOUBLE_EQ(oc.fo.norm(), 0.0);
  const GuidanceOutput ob = both.update(in);
  EXPECT_GT(ob.fo.norm(), 0.0);
  EXPECT_NEAR(ob.f.v, ob.fc.v + ob.fo.v, 1e-15);
}

TEST(Guidance, NonFinitePoseGivesZeroForce) {
  GuidanceController c(Params{});
  const std::vector<Circle> obstacles{{Vec2(0.5, 0.0), 0.3}};
  const GuidanceOutput& out = c.update({{NAN, 0, 0}, {0, 0, 0}, obstacles, nullptr});
  EXPECT_FALSE(out.input_valid);
  EXPECT_DOUBLE_EQ(out.f.v, 0.0);
  EXPECT_DOUBLE_EQ(out.f.w, 0.0);
}

TEST(Guidance, UpdateDoesNotAllocate) {
  const Params departures = everyDeparture(0.2, 0.1);  // every f_c departure on: the same promise
  for (const Params& params : {Params{}, departures}) {
    GuidanceController c(params);
    std::vector<Circle> obstacles;
    for (int i = 0; i < 10; ++i) obstacles.push_back({Vec2(0.8 * std::cos(i), 0.8 * std::sin(i)), 0.1});
    const Path p1 = straightPath(0, 2, 0.1, 200), p2 = straightPath(0, 1.5, -0.1, 300);
    c.update({{0, 0, 0}, {1, 0, 0}, obstacles, &p1});  // warm up
    g_allocations = 0;
    g_counting = true;
    for (int i = 0; i < 1000; ++i) {
      const Path* offered = (i % 10 == 0) ? (i % 20 == 0 ? &p1 : &p2) : nullptr;
      c.update({{0.001 * i, 0.0, 0.01 * i}, {1, 0, 0.1}, obstacles, offered});
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0);
  }
}

// A channel: the robot 0.1 m from one wall's edge and 0.3 m from the other's, λ_a = 0.4. The plain sum is
// (e^{0.3} − 1) − (e^{0.1} − 1) toward the far wall's side; with fc_sum_floor: nearest it is the near wall's
// eq. 6 alone, e^{0.3} − 1, along its normal. Lemma 1 still holds with the floor (the sum's clip comes after).
TEST(Guidance, TheSumFloorKeepsTheNearWallsPushInAChannel) {
  Params p;
  p.guidance.fc_combine = FcCombine::Sum;
  const std::vector<Circle> channel{{Vec2(0.0, -0.4), 0.3}, {Vec2(0.0, 0.6), 0.3}};
  GuidanceController plain(p);
  const GuidanceOutput& a = plain.update({{0, 0, 0}, {0, 0, 0}, channel, nullptr});
  EXPECT_NEAR(a.fc_world.y(), p.guidance.k * (std::exp(0.3) - std::exp(0.1)), 1e-12);
  EXPECT_NEAR(a.fc_world.x(), 0.0, 1e-12);
  p.guidance.fc_sum_floor = FcSumFloor::Nearest;
  GuidanceController floor(p);
  const GuidanceOutput& b = floor.update({{0, 0, 0}, {0, 0, 0}, channel, nullptr});
  EXPECT_NEAR(b.fc_world.y(), p.guidance.k * (std::exp(0.3) - 1.0), 1e-12);
  EXPECT_NEAR(b.fc_world.x(), 0.0, 1e-12);
  // Away from the far wall's band (λ = 0.5 > λ_a) the floor changes nothing.
  const std::vector<Circle> one{{Vec2(0.0, -0.4), 0.3}, {Vec2(0.0, 0.8), 0.3}};
  EXPECT_NEAR(floor.update({{0, 0, 0}, {0, 0, 0}, one, nullptr}).fc_world.y(),
              plain.update({{0, 0, 0}, {0, 0, 0}, one, nullptr}).fc_world.y(), 1e-15);
}

// fc_merge_channel: a 0.4 m channel between two 0.3 m discs, the robot 0.05 m right of its axis. With a path
// through it (along y = 0, across the centres' segment) f_c is the plain sum across the channel, along y; with
// no path, or one that passes elsewhere, the channel is closed: the hull's bridge (the line x = 0.3, equal
// radii) is the one edge, and f_c pushes out along +x alone.
TEST(Guidance, ANarrowChannelIsClosedUnlessThePathLeadsThroughIt) {
  Params p;
  p.guidance.fc_combine = FcCombine::Sum;
  p.guidance.fc_merge_channel = 0.45;
  const std::vector<Circle> channel{{Vec2(0.0, -0.4), 0.3}, {Vec2(0.0, 0.6), 0.3}};
  const GuidanceInput at{{0.05, 0, 0}, {0, 0, 0}, channel, nullptr};
  const Path through = straightPath(-1.0, 1.0, 0.0, 41), beside = straightPath(-1.0, 1.0, 1.5, 41);
  GuidanceController open(p);
  open.update({at.pose, at.velocity, channel, &through});
  const GuidanceOutput& a = open.update(at);
  const double d_low = std::hypot(0.05, 0.4) - 0.3, d_high = std::hypot(0.05, 0.6) - 0.3;
  EXPECT_NEAR(a.fc_world.y(), p.guidance.k * ((std::exp(0.4 - d_low) - 1.0) * 0.4 / std::hypot(0.05, 0.4) -
                                              (std::exp(0.4 - d_high) - 1.0) * 0.6 / std::hypot(0.05, 0.6)),
              1e-12);
  for (const Path* path : {static_cast<const Path*>(nullptr), &beside}) {
    GuidanceController closed(p);
    if (path != nullptr) closed.update({at.pose, at.velocity, channel, path});
    const GuidanceOutput& b = closed.update(at);
    EXPECT_GT(b.fc_world.x(), 0.0) << (path ? "a path beside it" : "no path");
    EXPECT_NEAR(b.fc_world.y(), 0.0, 1e-12) << (path ? "a path beside it" : "no path");
  }
  p.guidance.fc_merge_channel = 0.35;  // narrower than the gap: open whatever the path
  GuidanceController narrow(p);
  EXPECT_NEAR(narrow.update(at).fc_world.y(), a.fc_world.y(), 1e-15);
}
