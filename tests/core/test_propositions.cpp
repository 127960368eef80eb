// The paper's guarantees, checked in the kinematic plant (eq. 8–9).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "conav/core/guidance.hpp"
#include "conav/core/kinematic_plant.hpp"
#include "conav/core/obstacles.hpp"

using namespace conav::core;

namespace {

// Drives q̇_tot = [v_u, 0] + f with the given guidance and returns min λ_o.
double closestApproach(const Params& params, const Pose2& start, double v_u, double seconds) {
  const std::vector<Circle> obstacles{{Vec2(0.0, 0.0), 0.5}};
  KinematicPlant plant(params.robot.radius, obstacles);
  GuidanceController guidance(params, GuidanceMode::CollisionOnly);
  plant.reset(start);
  double min_lambda = INFINITY;
  const double dt = params.sim.dt;
  for (int i = 0; i < static_cast<int>(seconds / dt); ++i) {
    const PlantState& s = plant.state();
    const GuidanceOutput& g = guidance.update({s.pose, s.velocity, obstacles, nullptr});
    min_lambda = std::min(min_lambda, nearestObstacle(s.pose.position(), obstacles).distance);
    plant.step({v_u + g.f.v, g.f.w}, dt);  // eq. 9 with a pilot driving straight
  }
  return min_lambda;
}

}  // namespace

// Proposition 3: with f_c alone and a pilot driving straight at an obstacle from
// many headings and speeds, λ_o never goes below λ_a − ln((v_u + k)/k).
// "Straight at" is the proposition's own assumption: f_c opposes the velocity
// (its proof takes v_r = v_u − k‖f_c‖). The bearing, speed and gain vary.
TEST(Proposition3, ClosestApproachRespectsBound) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (double k : {2.5, 3.0, 5.0}) {
    Params params;
    params.guidance.k = k;
    for (int trial = 0; trial < 120; ++trial) {
      const double v_u = 0.2 + 1.0 * u(rng);  // k > v_u/(e^0.4 − 1) holds for all of these
      ASSERT_GT(k, proposition3MinGain(params.guidance.lambda_a, v_u));
      const double bearing = 2 * kPi * u(rng);
      const double start_gap = 0.45 + 0.5 * u(rng);  // outside λ_a, approaching
      const double offset = 0.0;                       // aimed at the centre
      const Pose2 start{(0.5 + start_gap) * std::cos(bearing), (0.5 + start_gap) * std::sin(bearing),
                        wrapAngle(bearing + kPi + offset)};
      const double bound = proposition3Bound(params.guidance.lambda_a, k, v_u);
      const double closest = closestApproach(params, start, v_u, 4.0);
      EXPECT_GE(closest, bound - 1e-6) << "k " << k << " v_u " << v_u << " offset " << offset;
    }
  }
}

// Outside the proposition's assumption the bound does not hold: approaching
// obliquely, the unit mapping f_v = F·h only opposes the velocity by
// |f_c| cos δ, so the robot creeps closer while f_ω = F·n turns it away. This
// pins that behaviour down: an oblique straight-driving pilot at v_u = 1,
// k = 3 undercuts the bound.
TEST(Proposition3, ObliqueApproachUndercutsTheBound) {
  Params params;
  const double bound = proposition3Bound(0.4, 3.0, 1.0);
  double worst = INFINITY;
  for (double offset : {0.1, 0.2, 0.3, 0.5}) worst = std::min(worst, closestApproach(params, {1.0, 0.0, kPi + offset}, 1.0, 5.0));
  EXPECT_LT(worst, bound - 0.02);
  EXPECT_GT(worst, 0.0);  // but it stays out of the obstacle itself
}

// Head-on, the robot stops exactly where eq. 18 says: the bound is tight.
TEST(Proposition3, HeadOnApproachStopsAtTheBound) {
  Params params;
  for (double v_u : {0.5, 1.0}) {
    const double bound = proposition3Bound(0.4, 3.0, v_u);
    const double closest = closestApproach(params, {1.5, 0.0, kPi}, v_u, 10.0);
    EXPECT_NEAR(closest, bound, 2e-3) << "v_u " << v_u;
  }
  // Paper's numbers: λ_a = 0.4, k = 3, v_u = 1 → 0.4 − ln(4/3) = 0.11232...
  EXPECT_NEAR(proposition3Bound(0.4, 3.0, 1.0), 0.4 - std::log(4.0 / 3.0), 1e-15);
  EXPECT_NEAR(proposition3Bound(0.4, 3.0, 1.0), 0.112318, 1e-6);
}

namespace {

struct TrackResult {
  std::vector<double> lambda_p;
  std::vector<double> cos_delta;  // robot heading vs. direction to the nearest path point
};

// f = k f_o only (no obstacles), pilot driving straight at v_u = 1, path along the x axis.
TrackResult track(const Params& params, const Pose2& start, double seconds) {
  std::vector<Pose2> poses;
  for (int i = 0; i <= 3000; ++i) poses.push_back({-5.0 + 0.01 * i, 0.0, 0.0});
  const Path path(poses);
  KinematicPlant plant(params.robot.radius, {});
  GuidanceController guidance(params, GuidanceMode::Proposed);
  plant.reset(start);
  TrackResult r;
  const double dt = params.sim.dt;
  for (int i = 0; i < static_cast<int>(seconds / dt); ++i) {
    const PlantState& s = plant.state();
    const GuidanceOutput& g = guidance.update({s.pose, s.velocity, {}, i == 0 ? &path : nullptr});
    const PathProjection pr = projectOntoPath(path, s.pose.position());
    r.lambda_p.push_back(pr.distance);
    r.cos_delta.push_back(pr.toward.dot(s.pose.heading()));
    plant.step({1.0 + g.f.v, g.f.w}, dt);
  }
  return r;
}

}  // namespace

// Proposition 2, case 1: oriented toward the path (δ ∈ (−π/2, π/2)) with
// λ_p ∈ [C_min, C_act], the tracking error decreases.
TEST(Proposition2, TrackingErrorDecreasesWhenFacingThePath) {
  Params params;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const GuidanceParams& g = params.guidance;
  int samples = 0;
  for (int trial = 0; trial < 100; ++trial) {
    const double y0 = g.c_min + 0.01 + (g.c_act - g.c_min - 0.02) * u(rng);
    const double heading = -kPi / 2 + (u(rng) - 0.5) * 2.8;  // toward the path (−y), within ±80°
    const TrackResult r = track(params, {0.0, y0, heading}, 1.0);
    for (std::size_t i = 1; i < r.lambda_p.size(); ++i) {
      if (r.cos_delta[i - 1] > 0.05 && r.lambda_p[i - 1] >= g.c_min && r.lambda_p[i - 1] <= g.c_act) {
        EXPECT_LT(r.lambda_p[i], r.lambda_p[i - 1]) << "trial " << trial << " step " << i;
        ++samples;
      }
    }
  }
  EXPECT_GT(samples, 10000);
}

// Proposition 2, case 2 (eq. 14): driving straight away from the path, the
// error stops growing at (1/α) ln((1 + k)/k) + C_min and no farther.
TEST(Proposition2, FacingAwayTheErrorIsBoundedByEq14) {
  Params params;
  const GuidanceParams& g = params.guidance;
  const double alpha = g.lambda_a / (g.c_max - g.c_min);
  const double eq14 = std::log((1.0 + g.k) / g.k) / alpha + g.c_min;
  EXPECT_LT(eq14, g.c_max);  // with the paper's k the bound lies inside the exponential range
  for (double y0 : {g.c_min + 0.01, 0.5 * (g.c_min + eq14), eq14 - 0.01}) {
    const TrackResult r = track(params, {0.0, y0, kPi / 2}, 3.0);
    double max_lambda = 0.0;
    for (double l : r.lambda_p) max_lambda = std::max(max_lambda, l);
    EXPECT_LE(max_lambda, eq14 + 1e-6) << "y0 " << y0;
    EXPECT_NEAR(r.lambda_p.back(), eq14, 5e-3) << "y0 " << y0;
  }
  // Starting beyond eq. 14 (but within C_max) the error decreases from the start.
  const TrackResult r = track(params, {0.0, g.c_max - 0.01, kPi / 2}, 1.0);
  EXPECT_LT(r.lambda_p[100], r.lambda_p[0]);
  EXPECT_LT(r.lambda_p.back(), r.lambda_p[100]);
}
